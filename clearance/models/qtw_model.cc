#include "clearance/models/qtw_model.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

#include "clearance/models/embedded_data.h"

namespace clearance::models {
namespace {

constexpr int kN = 7;
constexpr int kM = 3;

YAML::Node Need(const YAML::Node& node, const std::string& key, const std::string& where) {
  YAML::Node child = node[key];
  if (!child) throw std::invalid_argument("QTW data: missing field '" + where + key + "'");
  return child;
}

double Num(const YAML::Node& node, const std::string& where) {
  try {
    const double v = node.as<double>();
    if (!std::isfinite(v)) throw std::invalid_argument("QTW data: '" + where + "' is not finite");
    return v;
  } catch (const YAML::Exception&) {
    throw std::invalid_argument("QTW data: '" + where + "' is not a number");
  }
}

template <int R, int C>
Eigen::Matrix<double, R, C> Mat(const YAML::Node& node, const std::string& where) {
  if (!node.IsSequence() || node.size() != R) {
    throw std::invalid_argument("QTW data: '" + where + "' must have " + std::to_string(R) + " rows");
  }
  Eigen::Matrix<double, R, C> m;
  for (int i = 0; i < R; ++i) {
    const YAML::Node row = node[static_cast<std::size_t>(i)];
    if (!row.IsSequence() || row.size() != C) {
      throw std::invalid_argument("QTW data: '" + where + "' row " + std::to_string(i) + " must have " +
                                  std::to_string(C) + " columns");
    }
    for (int j = 0; j < C; ++j) {
      m(i, j) = Num(row[static_cast<std::size_t>(j)], where + "[" + std::to_string(i) + "][" + std::to_string(j) + "]");
    }
  }
  return m;
}

std::vector<std::string> Names(const YAML::Node& node, const std::string& where) {
  std::vector<std::string> out;
  for (const auto& n : node) out.push_back(n.as<std::string>());
  if (out.empty()) throw std::invalid_argument("QTW data: '" + where + "' is empty");
  return out;
}

ParameterInfo Param(std::string name, std::string unit, std::string description, double nominal, double lo,
                    double hi, Distribution dist, double valid_min, double valid_max) {
  ParameterInfo p;
  p.name = std::move(name);
  p.unit = std::move(unit);
  p.description = std::move(description);
  p.nominal = nominal;
  p.lo = lo;
  p.hi = hi;
  p.distribution = dist;
  p.mean = nominal;
  p.valid_min = valid_min;
  p.valid_max = valid_max;
  return p;
}

}  // namespace

StateSpace WeightStateSpace(const PerformanceWeight& w) {
  StateSpace s;
  s.a = Eigen::MatrixXd::Constant(1, 1, -w.p);
  s.b = Eigen::MatrixXd::Constant(1, 1, 1.0);
  s.c = Eigen::MatrixXd::Constant(1, 1, w.k_hf * (w.z - w.p));
  s.d = Eigen::MatrixXd::Constant(1, 1, w.k_hf);
  s.state_names = {"x_ws"};
  s.input_names = {"e_theta"};
  s.output_names = {"z_perf"};
  s.Validate();
  return s;
}

QtwData ParseQtwData(std::string_view json) {
  YAML::Node root;
  try {
    root = YAML::Load(std::string(json));
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(std::string("QTW data: cannot parse: ") + e.what());
  }
  QtwData d;
  d.state_names = Names(Need(root, "states", ""), "states");
  d.input_names = Names(Need(root, "inputs", ""), "inputs");
  if (d.state_names.size() != kN || d.input_names.size() != kM) {
    throw std::invalid_argument("QTW data: expected 7 states and 3 inputs");
  }
  const YAML::Node pts = Need(root, "operating_points", "");
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const std::string where = "operating_points[" + std::to_string(i) + "].";
    QtwOperatingPoint op;
    op.name = Need(pts[i], "name", where).as<std::string>();
    op.tilt_deg = Num(Need(pts[i], "tilt_deg", where), where + "tilt_deg");
    op.clean = Need(pts[i], "flaps", where).as<std::string>() == "retracted";
    op.trim_tas_mps = Num(Need(pts[i], "trim_tas_mps", where), where + "trim_tas_mps");
    op.a = Mat<kN, kN>(Need(pts[i], "A", where), where + "A");
    op.b = Mat<kN, kM>(Need(pts[i], "B", where), where + "B");
    d.points.push_back(op);
  }
  for (const auto& sched : Need(root, "gain_schedules", "")) {
    const std::string sname = sched.first.as<std::string>();
    for (const auto& pt : sched.second) {
      const std::string pname = pt.first.as<std::string>();
      const std::string where = "gain_schedules." + sname + "." + pname + ".";
      PiRateGains g;
      g.k_p = Num(Need(pt.second, "k_ptheta", where), where + "k_ptheta");
      g.k_i = Num(Need(pt.second, "k_itheta", where), where + "k_itheta");
      g.k_rate[0] = Num(Need(pt.second, "k_flelv", where), where + "k_flelv");
      g.k_rate[1] = Num(Need(pt.second, "k_pwelv", where), where + "k_pwelv");
      d.schedules[sname][pname] = g;
    }
  }
  for (const auto& gain : Need(root, "gain_bounds_BND0", "")) {
    const std::string gname = gain.first.as<std::string>();
    const std::string where = "gain_bounds_BND0." + gname + ".";
    const YAML::Node mins = Need(gain.second, "min", where);
    const YAML::Node maxs = Need(gain.second, "max", where);
    for (const auto& pt : mins) {
      const std::string pname = pt.first.as<std::string>();
      GainBound b;
      b.min = Num(pt.second, where + "min." + pname);
      b.max = Num(Need(maxs, pname, where + "max."), where + "max." + pname);
      d.bounds_bnd0[gname][pname] = b;
    }
  }
  const YAML::Node weights = Need(root, "performance_weights", "");
  for (const auto& set : weights) {
    const std::string sname = set.first.as<std::string>();
    if (!set.second.IsMap()) continue;  // "form"
    for (const auto& pt : set.second) {
      const std::string pname = pt.first.as<std::string>();
      const std::string where = "performance_weights." + sname + "." + pname + ".";
      PerformanceWeight w;
      w.k_hf = Num(Need(pt.second, "K_HF", where), where + "K_HF");
      w.z = Num(Need(pt.second, "z", where), where + "z");
      w.p = Num(Need(pt.second, "p", where), where + "p");
      d.weights[sname][pname] = w;
    }
  }
  return d;
}

const QtwData& QtwReferenceData() {
  static const QtwData data = ParseQtwData(QtwDataJson());
  return data;
}

QtwModel::QtwModel() : QtwModel(QtwReferenceData()) {}

QtwModel::QtwModel(QtwData data) : data_(std::move(data)) {
  for (std::size_t i = 0; i < data_.points.size(); ++i) {
    const auto& op = data_.points[i];
    if (op.clean) {
      if (clean_index_ >= 0) throw std::invalid_argument("QTW data: more than one CLEAN point");
      clean_index_ = static_cast<int>(i);
    } else {
      by_tilt_.push_back(static_cast<int>(i));
    }
  }
  std::sort(by_tilt_.begin(), by_tilt_.end(),
            [&](int x, int y) { return data_.points[static_cast<std::size_t>(x)].tilt_deg < data_.points[static_cast<std::size_t>(y)].tilt_deg; });
  for (int i : by_tilt_) tilts_.push_back(data_.points[static_cast<std::size_t>(i)].tilt_deg);
  for (std::size_t i = 1; i < tilts_.size(); ++i) {
    if (!(tilts_[i] > tilts_[i - 1])) throw std::invalid_argument("QTW data: duplicate tilt " + std::to_string(tilts_[i]));
  }
  if (tilts_.size() < 2) throw std::invalid_argument("QTW data: need at least two flaps-extended points");
  const double lo = tilts_.front(), hi = tilts_.back();
  params_ = {
      Param("tilt_deg", "deg", "wing tilt angle (90 helicopter mode, 0 airplane mode)", lo, lo, hi,
            Distribution::kUniform, lo, hi),
      Param("clean", "-", "1 = CLEAN cruise configuration (flaps retracted, tilt 0), 0 = flaps extended", 0, 0, 0,
            Distribution::kFixed, 0, clean_index_ >= 0 ? 1 : 0),
      Param("M_u_scale", "-", "multiplier of the pitching-moment derivative A(q,u)", 1, 0.8, 1.2,
            Distribution::kUniform, -10, 10),
      Param("M_w_scale", "-", "multiplier of the pitching-moment derivative A(q,w) (M_alpha/V)", 1, 0.8, 1.2,
            Distribution::kUniform, -10, 10),
      Param("M_q_scale", "-", "multiplier of the pitch damping A(q,q)", 1, 0.8, 1.2, Distribution::kUniform, -10, 10),
      Param("M_delta_scale", "-", "multiplier of the elevator effectiveness A(q,d_flelv), A(q,d_pwelv)", 1, 0.8,
            1.2, Distribution::kUniform, -10, 10),
  };
}

std::string QtwModel::description() const {
  return "QTW-UAV (McART3 quad tilt-wing, seed 002) longitudinal: 7 states, 3 inputs, 12 operating points "
         "interpolated along tilt_deg 0..90 plus CLEAN";
}

void QtwModel::Matrices(const double* p, Eigen::Matrix<double, 7, 7>* a, Eigen::Matrix<double, 7, 3>* b) const noexcept {
  if (p[kClean] > 0.5 && clean_index_ >= 0) {
    const auto& op = data_.points[static_cast<std::size_t>(clean_index_)];
    *a = op.a;
    *b = op.b;
  } else {
    const double tilt = p[kTilt];
    // Piecewise-linear interpolation along tilt; t == 0 / t == 1 reproduce the table exactly.
    std::size_t i = 1;
    while (i + 1 < tilts_.size() && tilts_[i] < tilt) ++i;
    const double t = (tilt - tilts_[i - 1]) / (tilts_[i] - tilts_[i - 1]);
    const auto& p0 = data_.points[static_cast<std::size_t>(by_tilt_[i - 1])];
    const auto& p1 = data_.points[static_cast<std::size_t>(by_tilt_[i])];
    if (t == 0.0) {
      *a = p0.a;
      *b = p0.b;
    } else if (t == 1.0) {
      *a = p1.a;
      *b = p1.b;
    } else {
      *a = (1.0 - t) * p0.a + t * p1.a;
      *b = (1.0 - t) * p0.b + t * p1.b;
    }
  }
  (*a)(2, 0) *= p[kMuScale];
  (*a)(2, 1) *= p[kMwScale];
  (*a)(2, 2) *= p[kMqScale];
  (*a)(2, 4) *= p[kMdeltaScale];
  (*a)(2, 5) *= p[kMdeltaScale];
}

StateSpace QtwModel::Linearize(const ParamVector& p) const {
  CheckParams(name_, params_, p);
  const double clean = p[kClean];
  if (clean != 0.0 && clean != 1.0) throw std::invalid_argument("qtw: parameter 'clean' must be 0 or 1");
  if (clean == 1.0 && p[kTilt] != 0.0) {
    throw std::invalid_argument("qtw: parameter 'tilt_deg' must be 0 when 'clean' is 1 (CLEAN is an airplane-mode configuration)");
  }
  Eigen::Matrix<double, 7, 7> a;
  Eigen::Matrix<double, 7, 3> b;
  Matrices(p.data(), &a, &b);
  StateSpace s;
  s.a = a;
  s.b = b;
  s.c = Eigen::MatrixXd::Identity(kN, kN);
  s.d = Eigen::MatrixXd::Zero(kN, kM);
  s.state_names = data_.state_names;
  s.input_names = data_.input_names;
  s.output_names = data_.state_names;
  s.Validate();
  return s;
}

std::vector<std::string> QtwModel::OperatingPointNames() const {
  std::vector<std::string> out;
  for (const auto& op : data_.points) out.push_back(op.name);
  return out;
}

ParamVector QtwModel::OperatingPoint(const std::string& point) const {
  for (const auto& op : data_.points) {
    if (op.name != point) continue;
    ParamVector p = Nominal();
    p[kTilt] = op.tilt_deg;
    p[kClean] = op.clean ? 1.0 : 0.0;
    return p;
  }
  std::string known;
  for (const auto& op : data_.points) known += (known.empty() ? "" : ", ") + op.name;
  throw std::invalid_argument("qtw: unknown operating point '" + point + "' (known: " + known + ")");
}

PiRateScasConfig QtwScasConfig(const std::string& schedule) {
  const QtwData& d = QtwReferenceData();
  auto it = d.schedules.find(schedule);
  if (it == d.schedules.end()) {
    std::string known;
    for (const auto& [k, v] : d.schedules) known += (known.empty() ? "" : ", ") + k;
    throw std::invalid_argument("qtw: unknown SCAS '" + schedule + "' (known: " + known + ")");
  }
  PiRateScasConfig c;
  c.name = schedule;
  c.description = "QTW PI+rate SCAS, gain schedule '" + schedule + "' (seed 002 Table " +
                  (schedule == "baseline" ? std::string("4") : schedule == "A" ? "11" : schedule == "B" ? "12" : "13") + ")";
  c.attitude_output = "theta";
  c.rate_output = "q";
  c.command_input = "theta_cmd";
  c.effectors = {"d_flelv_CP", "d_pwelv_CP"};
  c.schedule_parameter = "tilt_deg";
  c.flag_parameter = "clean";
  std::vector<std::pair<double, PiRateGains>> pts;
  bool have_clean = false;
  for (const auto& [pname, g] : it->second) {
    if (pname == "CLEAN") {
      c.flag_gains = g;
      have_clean = true;
    } else {
      pts.emplace_back(std::stod(pname), g);
    }
  }
  if (!have_clean) throw std::invalid_argument("qtw: SCAS '" + schedule + "' has no CLEAN gains");
  std::sort(pts.begin(), pts.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
  for (const auto& [t, g] : pts) {
    c.breakpoints.push_back(t);
    c.gains.push_back(g);
  }
  c.output_min.assign(3, -100.0);
  c.output_max.assign(3, 100.0);
  ValidatePiRateConfig(c);
  return c;
}

StateSpace QtwModel::PerformanceWeightAt(const std::string& set, const ParamVector& p) const {
  PerformanceWeight w;
  if (p(kClean) >= 0.5) {
    w = QtwWeight(set, "CLEAN");
  } else {
    // Design points with weights, by tilt; piecewise-linear in (K_HF, z, p), held outside.
    static const double kTilts[] = {0, 15, 30, 50, 70};
    static const char* kNames[] = {"0", "15", "30", "50", "70"};
    const double tilt = p(kTilt);
    int hi = 1;
    while (hi < 4 && kTilts[hi] < tilt) ++hi;
    const double t = std::clamp((tilt - kTilts[hi - 1]) / (kTilts[hi] - kTilts[hi - 1]), 0.0, 1.0);
    const auto a = QtwWeight(set, kNames[hi - 1]);
    const auto b = QtwWeight(set, kNames[hi]);
    w.k_hf = a.k_hf + t * (b.k_hf - a.k_hf);
    w.z = a.z + t * (b.z - a.z);
    w.p = a.p + t * (b.p - a.p);
  }
  return WeightStateSpace(w);
}

PerformanceWeight QtwWeight(const std::string& set, const std::string& point) {
  const QtwData& d = QtwReferenceData();
  auto it = d.weights.find(set);
  if (it == d.weights.end()) throw std::invalid_argument("qtw: unknown weight set '" + set + "' (known: WP0, WP1)");
  auto jt = it->second.find(point);
  if (jt == it->second.end()) {
    throw std::invalid_argument("qtw: weight set '" + set + "' has no weight at point '" + point +
                                "' (design points: 70, 50, 30, 15, 0, CLEAN)");
  }
  return jt->second;
}

}  // namespace clearance::models
