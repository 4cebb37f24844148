#pragma once
// QTW-UAV (McART3 quad-tilt-wing) longitudinal model of seed 002, interpolated along wing tilt.

#include <array>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Dense>

#include "clearance/models/aircraft_model.h"
#include "clearance/models/pi_rate_law.h"

namespace clearance::models {

/// One tabulated operating point (seed 002 appendix). Units: SI (m/s, rad, rad/s); inputs in %.
struct QtwOperatingPoint {
  std::string name;         ///< "90".."0" or "CLEAN"
  double tilt_deg = 0.0;    ///< wing tilt, deg (90 = helicopter mode)
  bool clean = false;       ///< flaps retracted (the CLEAN cruise configuration, tilt 0)
  double trim_tas_mps = 0;  ///< trim true airspeed, m/s
  Eigen::Matrix<double, 7, 7> a;  ///< states [u w q theta d_flelv d_pwelv d_th]
  Eigen::Matrix<double, 7, 3> b;  ///< inputs [d_flelv_CP d_pwelv_CP d_th_CP], per %
};

/// Performance weight W_S(s) = k_hf (s + z) / (s + p) (seed 002 Table 7/8).
struct PerformanceWeight {
  double k_hf = 0.0;  ///< high-frequency gain, -
  double z = 0.0;     ///< zero, rad/s
  double p = 0.0;     ///< pole, rad/s
};

/// W_S as a state-space system: A = -p, B = 1, C = k_hf (z - p), D = k_hf. Input "e_theta", output "z_perf".
StateSpace WeightStateSpace(const PerformanceWeight& w);

/// Lower and upper bound of one gain at one design point (BND0), in the gain's units.
struct GainBound {
  double min = 0.0;
  double max = 0.0;
};

/// Everything the project takes from seed 002, parsed from the embedded JSON.
struct QtwData {
  std::vector<std::string> state_names;  ///< u w q theta d_flelv d_pwelv d_th
  std::vector<std::string> input_names;  ///< d_flelv_CP d_pwelv_CP d_th_CP
  std::vector<QtwOperatingPoint> points;  ///< in file order: 90, 80, ..., 0, CLEAN
  /// schedule ("baseline", "A", "B", "C") -> design point ("90".."0", "CLEAN") -> gains
  /// (k_p = k_ptheta, k_i = k_itheta, k_rate = {k_flelv, k_pwelv}).
  std::map<std::string, std::map<std::string, PiRateGains>> schedules;
  /// gain name ("k_flelv", "k_pwelv", "k_ptheta", "k_itheta") -> design point -> bound (BND0).
  std::map<std::string, std::map<std::string, GainBound>> bounds_bnd0;
  /// weight set ("WP0", "WP1") -> design point -> W_S.
  std::map<std::string, std::map<std::string, PerformanceWeight>> weights;
};

/// The parsed reference data (parsed once from the embedded JSON; immutable).
const QtwData& QtwReferenceData();

/// Parses QTW data from JSON text; throws std::invalid_argument naming the field on bad data.
QtwData ParseQtwData(std::string_view json);

/// The QTW model. Parameters (ParamVector order):
///   0 tilt_deg      wing tilt, deg, [0, 90]; matrices piecewise-linear between tabulated tilts
///   1 clean         0 = flaps extended (interpolated), 1 = CLEAN (requires tilt_deg == 0)
///   2 M_u_scale     multiplier of A(q,u)  (pitching moment due to u)
///   3 M_w_scale     multiplier of A(q,w)  (pitching moment due to w, i.e. M_alpha / V)
///   4 M_q_scale     multiplier of A(q,q)  (pitch damping)
///   5 M_delta_scale multiplier of A(q,d_flelv) and A(q,d_pwelv) (elevator effectiveness)
/// The scalings act on one row of A, so every characteristic-polynomial coefficient is affine in
/// them jointly (det(sI - A) is linear in each row).
/// Outputs: every state (C = I, D = 0).
class QtwModel final : public AircraftModel {
 public:
  /// Parameter indices.
  enum Index { kTilt = 0, kClean, kMuScale, kMwScale, kMqScale, kMdeltaScale, kNumParams };

  /// Built on QtwReferenceData().
  QtwModel();
  /// Built on the given data (tests). Throws std::invalid_argument on inconsistent data.
  explicit QtwModel(QtwData data);

  const std::string& name() const override { return name_; }
  std::string description() const override;
  const std::vector<ParameterInfo>& parameters() const override { return params_; }
  StateSpace Linearize(const ParamVector& p) const override;
  std::vector<std::string> OperatingPointNames() const override;
  ParamVector OperatingPoint(const std::string& point) const override;
  bool HasPerformanceWeights() const override { return true; }
  /// WP0/WP1 (QtwWeight) interpolated piecewise-linearly in K_HF, z and p along tilt between
  /// the design points 0..70 deg, held outside them; CLEAN at clean >= 0.5.
  StateSpace PerformanceWeightAt(const std::string& set, const ParamVector& p) const override;

  /// Fixed-size kernel used by Linearize and the fast evaluator: A, B at p[0..kNumParams).
  /// Does no validation (call CheckParams first); real-time safe.
  void Matrices(const double* p, Eigen::Matrix<double, 7, 7>* a, Eigen::Matrix<double, 7, 3>* b) const noexcept;
  /// The reference data the model was built on.
  const QtwData& data() const { return data_; }

 private:
  std::string name_ = "qtw";
  QtwData data_;
  std::vector<ParameterInfo> params_;
  std::vector<int> by_tilt_;  ///< indices of flaps-extended points, increasing tilt
  std::vector<double> tilts_;  ///< their tilts
  int clean_index_ = -1;
};

/// Built-in QTW SCAS configuration for schedule "baseline", "A", "B" or "C": effectors
/// d_flelv_CP (k_flelv) and d_pwelv_CP (k_pwelv), scheduled on tilt_deg, CLEAN gains on clean = 1.
/// Schedules A, B, C have no tilt-90 gains: above 70 deg their tilt-70 gains are held.
/// Throws std::invalid_argument for an unknown schedule.
PiRateScasConfig QtwScasConfig(const std::string& schedule);

/// W_S of weight set ("WP0"/"WP1") at a design point ("70","50","30","15","0","CLEAN");
/// throws std::invalid_argument naming what is unknown.
PerformanceWeight QtwWeight(const std::string& set, const std::string& point);

}  // namespace clearance::models
