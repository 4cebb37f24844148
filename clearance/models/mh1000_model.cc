#include "clearance/models/mh1000_model.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

#include "clearance/models/embedded_data.h"

namespace clearance::models {
namespace {

// Exact unit conversions (international foot and pound).
constexpr double kFtToM = 0.3048;
constexpr double kLbToKg = 0.45359237;
constexpr double kFt2ToM2 = kFtToM * kFtToM;
constexpr double kLbFt2ToKgM2 = kLbToKg * kFtToM * kFtToM;

constexpr int kNumFormulas = 13;
// Formula slots: which Eq. 18 entry each scales.
enum Formula { kA00, kA01, kA02, kA10, kA11, kA12, kA13, kA20, kA21, kA22, kB0, kB1, kB2 };
constexpr int kRow[kNumFormulas] = {0, 0, 0, 1, 1, 1, 1, 2, 2, 2, 0, 1, 2};
constexpr int kCol[kNumFormulas] = {0, 1, 2, 0, 1, 2, 3, 0, 1, 2, -1, -1, -1};  // -1: B

struct Source {
  const char* json_name;
  const char* json_unit;  // expected unit in the JSON ("" = dimensionless/any)
  const char* si_name;
  const char* si_unit;
  double factor;  // SI = factor * table value
  const char* description;
  double valid_min;
};

constexpr double kInf = std::numeric_limits<double>::infinity();
const Source kSources[Mh1000Model::kNumParams] = {
    {"flight_speed", "ft/s", "flight_speed_mps", "m/s", kFtToM, "flight speed V (Table 2 no. 1)", 1e-3},
    {"altitude", "ft", "altitude_m", "m", kFtToM, "altitude h, ISA density (Table 2 no. 2)", -610.0},
    {"mass", "lb", "mass_kg", "kg", kLbToKg, "mass m (Table 2 no. 3)", 1e-6},
    {"wingspan", "ft", "wingspan_m", "m", kFtToM, "wingspan b (Table 2 no. 4; no longitudinal effect)", 1e-6},
    {"mean_aero_chord", "ft", "mean_aero_chord_m", "m", kFtToM, "mean aerodynamic chord c (Table 2 no. 5)", 1e-6},
    {"wing_surface", "ft^2", "wing_surface_m2", "m^2", kFt2ToM2, "wing surface S (Table 2 no. 6)", 1e-6},
    {"pitch_inertia", "lb ft^2", "pitch_inertia_kgm2", "kg m^2", kLbFt2ToKgM2, "pitch moment of inertia I_yy (Table 2 no. 7)", 1e-9},
    {"C_X", "", "C_X", "-", 1.0, "trim axial-force coefficient (Table 3 no. 8)", -kInf},
    {"C_Z", "", "C_Z", "-", 1.0, "trim normal-force coefficient (Table 3 no. 9)", -kInf},
    {"C_m", "", "C_m", "-", 1.0, "trim pitching-moment coefficient (Table 3 no. 10)", -kInf},
    {"C_Xq", "1/rad", "C_Xq", "1/rad", 1.0, "axial force due to pitch rate (Table 3 no. 11)", -kInf},
    {"C_Zq", "1/rad", "C_Zq", "1/rad", 1.0, "normal force due to pitch rate (Table 3 no. 12)", -kInf},
    {"C_mq", "1/rad", "C_mq", "1/rad", 1.0, "pitch damping (Table 3 no. 13)", -kInf},
    {"C_Xdelta", "1/rad", "C_Xdelta", "1/rad", 1.0, "axial force due to elevon (Table 3 no. 14)", -kInf},
    {"C_Zdelta", "1/rad", "C_Zdelta", "1/rad", 1.0, "normal force due to elevon (Table 3 no. 15)", -kInf},
    {"C_mdelta", "1/rad", "C_mdelta", "1/rad", 1.0, "pitching moment due to elevon (Table 3 no. 16)", -kInf},
};

double Num(const YAML::Node& node, const std::string& where) {
  if (!node) throw std::invalid_argument("MH1000 data: missing field '" + where + "'");
  try {
    const double v = node.as<double>();
    if (!std::isfinite(v)) throw std::invalid_argument("MH1000 data: '" + where + "' is not finite");
    return v;
  } catch (const YAML::Exception&) {
    throw std::invalid_argument("MH1000 data: '" + where + "' is not a number");
  }
}

}  // namespace

double IsaDensity(double h_m) {
  constexpr double kRho0 = 1.225, kT0 = 288.15, kLapse = 0.0065, kG0 = 9.80665, kR = 287.05287;
  return kRho0 * std::pow(1.0 - kLapse * h_m / kT0, kG0 / (kR * kLapse) - 1.0);
}

Mh1000Data ParseMh1000Data(std::string_view json) {
  YAML::Node root;
  try {
    root = YAML::Load(std::string(json));
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(std::string("MH1000 data: cannot parse: ") + e.what());
  }
  Mh1000Data d;
  const YAML::Node a = root["A"], b = root["B"];
  if (!a || a.size() != 4 || !b || b.size() != 4) throw std::invalid_argument("MH1000 data: A must be 4x4 and B 4x1");
  for (std::size_t i = 0; i < 4; ++i) {
    if (a[i].size() != 4 || b[i].size() != 1) throw std::invalid_argument("MH1000 data: A must be 4x4 and B 4x1");
    for (std::size_t j = 0; j < 4; ++j) {
      d.a(static_cast<int>(i), static_cast<int>(j)) = Num(a[i][j], "A[" + std::to_string(i) + "][" + std::to_string(j) + "]");
    }
    d.b(static_cast<int>(i)) = Num(b[i][0], "B[" + std::to_string(i) + "]");
  }
  const YAML::Node params = root["uncertain_parameters"];
  if (!params || params.size() != Mh1000Model::kNumParams) {
    throw std::invalid_argument("MH1000 data: uncertain_parameters must list 16 parameters");
  }
  for (int i = 0; i < Mh1000Model::kNumParams; ++i) {
    const Source& src = kSources[i];
    const YAML::Node node = params[static_cast<std::size_t>(i)];
    const std::string where = std::string("uncertain_parameters.") + src.json_name + ".";
    if (!node["name"] || node["name"].as<std::string>() != src.json_name) {
      throw std::invalid_argument("MH1000 data: uncertain_parameters[" + std::to_string(i) + "] must be '" + src.json_name + "'");
    }
    const std::string unit = node["unit"] ? node["unit"].as<std::string>() : "";
    if (*src.json_unit && unit != src.json_unit) {
      throw std::invalid_argument("MH1000 data: '" + where + "unit' is '" + unit + "', expected '" + src.json_unit + "'");
    }
    ParameterInfo p;
    p.name = src.si_name;
    p.unit = src.si_unit;
    p.description = src.description;
    p.valid_min = src.valid_min;
    if (i == Mh1000Model::kAltitude) p.valid_max = 11000.0;  // ISA troposphere
    const std::string pdf = node["pdf"] ? node["pdf"].as<std::string>() : "";
    if (pdf == "uniform") {
      p.distribution = Distribution::kUniform;
      p.nominal = src.factor * Num(node["nominal"], where + "nominal");
      p.lo = src.factor * Num(node["lo"], where + "lo");
      p.hi = src.factor * Num(node["hi"], where + "hi");
      p.mean = p.nominal;
    } else if (pdf == "gaussian") {
      p.distribution = Distribution::kGaussian;
      p.mean = p.nominal = src.factor * Num(node["mean"], where + "mean");
      p.sigma = src.factor * Num(node["sigma"], where + "sigma");
      p.lo = p.mean - 3.0 * p.sigma;
      p.hi = p.mean + 3.0 * p.sigma;
    } else {
      throw std::invalid_argument("MH1000 data: '" + where + "pdf' must be uniform or gaussian");
    }
    d.parameters.push_back(p);
  }
  const YAML::Node gains = root["gains_table4"];
  if (!gains) throw std::invalid_argument("MH1000 data: missing field 'gains_table4'");
  for (const auto& g : gains) {
    const std::string name = g.first.as<std::string>();
    if (g.second.size() != 4) throw std::invalid_argument("MH1000 data: gains_table4." + name + " must have 4 entries");
    Eigen::RowVector4d k;
    for (std::size_t j = 0; j < 4; ++j) k(static_cast<int>(j)) = Num(g.second[j], "gains_table4." + name);
    d.gains[name] = k;
  }
  const YAML::Node spec = root["spec_S_RGS"];
  if (!spec) throw std::invalid_argument("MH1000 data: missing field 'spec_S_RGS'");
  d.omega_sp_min = Num(spec["omega_sp"][0], "spec_S_RGS.omega_sp[0]");
  d.omega_sp_max = Num(spec["omega_sp"][1], "spec_S_RGS.omega_sp[1]");
  d.zeta_sp_min = Num(spec["zeta_sp"][0], "spec_S_RGS.zeta_sp[0]");
  d.zeta_sp_max = Num(spec["zeta_sp"][1], "spec_S_RGS.zeta_sp[1]");
  d.omega_ph_min = Num(spec["omega_ph"][0], "spec_S_RGS.omega_ph[0]");
  d.omega_ph_max = Num(spec["omega_ph"][1], "spec_S_RGS.omega_ph[1]");
  d.zeta_ph_min = Num(spec["zeta_ph"][0], "spec_S_RGS.zeta_ph[0]");
  d.zeta_ph_max = Num(spec["zeta_ph"][1], "spec_S_RGS.zeta_ph[1]");
  return d;
}

const Mh1000Data& Mh1000ReferenceData() {
  static const Mh1000Data data = ParseMh1000Data(Mh1000DataJson());
  return data;
}

Mh1000Model::Mh1000Model() : Mh1000Model(Mh1000ReferenceData()) {}

Mh1000Model::Mh1000Model(Mh1000Data data) : data_(std::move(data)) {
  if (data_.parameters.size() != kNumParams) throw std::invalid_argument("mh1000: need 16 parameters");
  double p0[kNumParams];
  for (int i = 0; i < kNumParams; ++i) p0[i] = data_.parameters[static_cast<std::size_t>(i)].nominal;
  Formulas(p0, f_nominal_);
  for (int k = 0; k < kNumFormulas; ++k) {
    const double entry = kCol[k] < 0 ? data_.b(kRow[k]) : data_.a(kRow[k], kCol[k]);
    if (entry != 0.0 && (f_nominal_[k] == 0.0 || !std::isfinite(f_nominal_[k]))) {
      throw std::invalid_argument("mh1000: the physical formula of a nonzero Eq. 18 entry vanishes at nominal");
    }
    if (f_nominal_[k] == 0.0) f_nominal_[k] = 1.0;  // entry is 0: any ratio keeps it 0
  }
}

std::string Mh1000Model::description() const {
  return "MH1000 mini-UAV (seed 000) longitudinal: 4 states [V alpha q theta], elevon input, 16 uncertain "
         "parameters scaling Eq. 18 by physical ratios";
}

void Mh1000Model::Formulas(const double* p, double* f) noexcept {
  const double rho = IsaDensity(p[kAltitude]);
  const double v = p[kV], m = p[kMass], c = p[kChord], s = p[kSurface], iyy = p[kInertia];
  const double rvs = rho * v * s;       // rho V S
  const double rv2s = rvs * v;          // rho V^2 S
  f[kA00] = rvs * p[kCX] / m;           // X_V   = rho V S C_X / m
  f[kA01] = rv2s / m;                   // X_alpha ~ rho V^2 S / (2 m) (C_X_alpha not uncertain)
  f[kA02] = rvs * c * p[kCXq] / m;      // X_q   = rho V S c C_Xq / (4 m)
  f[kA10] = rho * s * p[kCZ] / m;       // Z_V/V = rho S C_Z / m
  f[kA11] = rvs / m;                    // Z_alpha/V ~ rho V S / (2 m)
  f[kA12] = 1.0 + rho * s * c * p[kCZq] / (4.0 * m);  // 1 + Z_q/V = 1 + rho S c C_Zq / (4 m)
  f[kA13] = 1.0 / v;                    // -g sin(gamma0) / V
  f[kA20] = rvs * c * p[kCm] / iyy;     // M_V   = rho V S c C_m / I_yy
  f[kA21] = rv2s * c / iyy;             // M_alpha ~ rho V^2 S c / (2 I_yy)
  f[kA22] = rvs * c * c * p[kCmq] / iyy;  // M_q = rho V S c^2 C_mq / (4 I_yy)
  f[kB0] = rv2s * p[kCXdelta] / m;      // X_delta = rho V^2 S C_Xdelta / (2 m)
  f[kB1] = rvs * p[kCZdelta] / m;       // Z_delta/V = rho V S C_Zdelta / (2 m)
  f[kB2] = rv2s * c * p[kCmdelta] / iyy;  // M_delta = rho V^2 S c C_mdelta / (2 I_yy)
}

void Mh1000Model::Matrices(const double* p, Eigen::Matrix4d* a, Eigen::Vector4d* b) const noexcept {
  double f[kNumFormulas];
  Formulas(p, f);
  *a = data_.a;
  *b = data_.b;
  for (int k = 0; k < kNumFormulas; ++k) {
    const double ratio = f[k] / f_nominal_[k];
    if (kCol[k] < 0) {
      (*b)(kRow[k]) *= ratio;
    } else {
      (*a)(kRow[k], kCol[k]) *= ratio;
    }
  }
}

StateSpace Mh1000Model::Linearize(const ParamVector& p) const {
  CheckParams(name_, data_.parameters, p);
  Eigen::Matrix4d a;
  Eigen::Vector4d b;
  Matrices(p.data(), &a, &b);
  StateSpace s;
  s.a = a;
  s.b = b;
  s.c = Eigen::MatrixXd::Identity(4, 4);
  s.d = Eigen::MatrixXd::Zero(4, 1);
  s.state_names = {"V", "alpha", "q", "theta"};
  s.input_names = {"eta_e"};
  s.output_names = s.state_names;
  s.Validate();
  return s;
}

}  // namespace clearance::models
