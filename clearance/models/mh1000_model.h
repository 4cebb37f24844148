#pragma once
// MH1000 mini-UAV longitudinal model of seed 000: Eq. 18 scaled by physical ratios over the 16
// uncertain parameters of Tables 2-3 (formulas in docs/models/mh1000.md).

#include <map>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Dense>

#include "clearance/models/aircraft_model.h"

namespace clearance::models {

/// The seed 000 data the project uses, parsed from the embedded JSON. SI throughout (converted at
/// parse time from the tables' ft, lb, ft^2, lb ft^2).
struct Mh1000Data {
  Eigen::Matrix4d a;  ///< Eq. 18 A, states [V alpha q theta] (m/s, rad, rad/s, rad)
  Eigen::Vector4d b;  ///< Eq. 18 B, input eta_e (rad)
  std::vector<ParameterInfo> parameters;  ///< the 16 parameters in Table 2-3 order, SI
  std::map<std::string, Eigen::RowVector4d> gains;  ///< Table 4: "K1".."K5", "KPP" (u = -K x)
  /// S_RGS modal specification (Eq. 19): short-period / phugoid natural frequency (rad/s) and damping.
  double omega_sp_min = 0, omega_sp_max = 0, zeta_sp_min = 0, zeta_sp_max = 0;
  double omega_ph_min = 0, omega_ph_max = 0, zeta_ph_min = 0, zeta_ph_max = 0;
};

/// Parses MH1000 data from JSON text; throws std::invalid_argument naming the field on bad data.
Mh1000Data ParseMh1000Data(std::string_view json);
/// The parsed reference data (parsed once from the embedded JSON; immutable).
const Mh1000Data& Mh1000ReferenceData();

/// ISA troposphere density, kg/m^3, at geopotential altitude h_m (valid -610 m .. 11 km).
/// rho = 1.225 (1 - 0.0065 h / 288.15)^(g0 / (R L) - 1), g0 = 9.80665, R = 287.05287, L = 0.0065.
double IsaDensity(double h_m);

/// The MH1000 model. Parameters (SI; names carry the unit): flight_speed_mps, altitude_m, mass_kg,
/// wingspan_m, mean_aero_chord_m, wing_surface_m2, pitch_inertia_kgm2, C_X, C_Z, C_m, C_Xq, C_Zq,
/// C_mq, C_Xdelta, C_Zdelta, C_mdelta. Each Eq. 18 entry is multiplied by f(pi)/f(pi0) of its
/// physical formula f, so Linearize(Nominal()) reproduces Eq. 18 bit for bit.
/// Outputs: every state (C = I, D = 0). Input: "eta_e" (symmetric elevon, rad).
class Mh1000Model final : public AircraftModel {
 public:
  /// Parameter indices.
  enum Index {
    kV = 0, kAltitude, kMass, kWingspan, kChord, kSurface, kInertia,
    kCX, kCZ, kCm, kCXq, kCZq, kCmq, kCXdelta, kCZdelta, kCmdelta, kNumParams
  };

  /// Built on Mh1000ReferenceData().
  Mh1000Model();
  /// Built on the given data (tests).
  explicit Mh1000Model(Mh1000Data data);

  const std::string& name() const override { return name_; }
  std::string description() const override;
  const std::vector<ParameterInfo>& parameters() const override { return data_.parameters; }
  StateSpace Linearize(const ParamVector& p) const override;

  /// Fixed-size kernel used by Linearize and the fast evaluator (no validation; real-time safe).
  void Matrices(const double* p, Eigen::Matrix4d* a, Eigen::Vector4d* b) const noexcept;
  /// The reference data.
  const Mh1000Data& data() const { return data_; }

 private:
  /// Physical formulas f of the scaled entries at p (order: see kFormula* in the .cc).
  static void Formulas(const double* p, double* f) noexcept;

  std::string name_ = "mh1000";
  Mh1000Data data_;
  double f_nominal_[13] = {};  // one per physical formula (kNumFormulas in the .cc)
};

}  // namespace clearance::models
