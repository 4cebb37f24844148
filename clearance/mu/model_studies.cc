#include "clearance/mu/model_studies.h"

#include <stdexcept>

#include "clearance/models/mh1000_model.h"
#include "clearance/models/pi_rate_scas.h"
#include "clearance/models/qtw_model.h"

namespace clearance::mu {
namespace {

// q from [d_flelv_CP, d_pwelv_CP] of the QTW plant at an operating point.
StateSpace RateChannel(const models::QtwModel& m, const std::string& point) {
  const StateSpace g = m.Linearize(m.OperatingPoint(point));
  StateSpace r;
  r.a = g.a;
  r.b = Eigen::MatrixXd(g.num_states(), 2);
  r.b.col(0) = g.b.col(g.InputIndex("d_flelv_CP"));
  r.b.col(1) = g.b.col(g.InputIndex("d_pwelv_CP"));
  const int q = g.OutputIndex("q");
  r.c = g.c.row(q);
  r.d = Eigen::MatrixXd(1, 2);
  r.d(0, 0) = g.d(q, g.InputIndex("d_flelv_CP"));
  r.d(0, 1) = g.d(q, g.InputIndex("d_pwelv_CP"));
  r.input_names = {"d_flelv_CP", "d_pwelv_CP"};
  r.output_names = {"q"};
  r.Validate();
  return r;
}

}  // namespace

const std::vector<QtwDesignPoint>& QtwDesignPoints() {
  static const std::vector<QtwDesignPoint> kPoints = {
      {"90", {"80"}},       {"70", {"80", "60"}}, {"50", {"60", "40"}},   {"30", {"40", "20"}},
      {"15", {"20", "10"}}, {"0", {"10", "CLEAN"}}, {"CLEAN", {"0"}},
  };
  return kPoints;
}

QtwPointInput QtwPointInputAt(const std::string& schedule, const std::string& weights, const std::string& point,
                              const SweepOptions& opt) {
  const QtwDesignPoint* dp = nullptr;
  for (const auto& p : QtwDesignPoints())
    if (p.nominal == point) dp = &p;
  if (!dp) throw std::invalid_argument("QtwRobustnessAt: unknown design point '" + point + "'");
  static const models::QtwModel model;
  const models::PerformanceWeight ws = models::QtwWeight(weights, point);
  const models::PiRateScas scas(models::QtwScasConfig(schedule));
  const models::PiRateGains g = scas.GainsAt(model, model.OperatingPoint(point));
  QtwPointInput in;
  in.point = point;
  in.g_q_nominal = RateChannel(model, point);
  for (const auto& p : dp->perturbed) in.g_q_perturbed.push_back(RateChannel(model, p));
  in.gains = {g.k_p, g.k_i, g.k_rate[0], g.k_rate[1]};
  in.ws_k_hf = ws.k_hf;
  in.ws_z = ws.z;
  in.ws_p = ws.p;
  in.sweep = opt;
  return in;
}

QtwRobustnessResult QtwRobustnessAt(const std::string& schedule, const std::string& weights,
                                    const std::string& point, const SweepOptions& opt) {
  return EvaluateQtwDesignPoint(QtwPointInputAt(schedule, weights, point, opt));
}

std::vector<QtwRobustnessResult> QtwRobustnessStudy(const std::string& schedule, const std::string& weights,
                                                    const SweepOptions& opt) {
  std::vector<QtwRobustnessResult> out;
  for (const auto& p : QtwDesignPoints()) {
    if (p.nominal == "90") continue;  // no weight (and no A/B/C gains) at tilt 90
    out.push_back(QtwRobustnessAt(schedule, weights, p.nominal, opt));
  }
  return out;
}

std::vector<std::string> Mh1000AeroParameters() {
  return {"C_X", "C_Z", "C_m", "C_Xq", "C_Zq", "C_mq", "C_Xdelta", "C_Zdelta", "C_mdelta"};
}

std::vector<std::string> Mh1000NonCriticalParameters() {
  static const models::Mh1000Model model;
  std::vector<std::string> out;
  for (const auto& p : model.parameters())
    if (p.name.rfind("flight_speed", 0) != 0 && p.name.rfind("mass", 0) != 0) out.push_back(p.name);
  return out;
}

ParametricLft Mh1000Lft(const std::string& gain, const std::vector<std::string>& names_in) {
  static const models::Mh1000Model model;
  const auto it = model.data().gains.find(gain);
  if (it == model.data().gains.end()) throw std::invalid_argument("Mh1000Lft: unknown gain '" + gain + "'");
  const std::vector<std::string> names = names_in.empty() ? Mh1000AeroParameters() : names_in;
  const auto& infos = model.parameters();
  std::vector<int> index;
  std::vector<double> half;
  for (const auto& n : names) {
    const int i = models::FindParameter("mh1000", infos, n);
    index.push_back(i);
    half.push_back(0.5 * (infos[static_cast<size_t>(i)].hi - infos[static_cast<size_t>(i)].lo));
  }
  const models::ParamVector nom = model.Nominal();
  std::vector<double> p0(nom.data(), nom.data() + nom.size());
  auto ab = [&](const std::vector<double>& p, Eigen::MatrixXd* a, Eigen::MatrixXd* b) {
    Eigen::Matrix4d af;
    Eigen::Vector4d bf;
    model.Matrices(p.data(), &af, &bf);
    *a = af;
    *b = bf;
  };
  // Box centre: the LFT is built around the centre of [lo, hi] (== nominal for symmetric boxes).
  for (size_t k = 0; k < index.size(); ++k) {
    const auto& inf = infos[static_cast<size_t>(index[k])];
    p0[static_cast<size_t>(index[k])] = 0.5 * (inf.lo + inf.hi);
  }
  return BuildStateFeedbackLft(ab, p0, index, half, names, it->second);
}

}  // namespace clearance::mu
