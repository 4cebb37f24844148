#include "clearance/cli/model_report.h"

#include <algorithm>
#include <cmath>

#include "clearance/lti/hinf.h"
#include "clearance/lti/interconnect.h"
#include "clearance/lti/margins.h"
#include "clearance/lti/modal.h"
#include "clearance/models/model_registry.h"
#include "clearance/mu/model_studies.h"
#include "clearance/runner/model_evaluator.h"

namespace clearance::cli {
namespace {

nlohmann::json Finite(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

nlohmann::json PolesJson(const Eigen::MatrixXd& a) {
  nlohmann::json out = nlohmann::json::array();
  for (const Mode& m : Modes(a)) {
    out.push_back({{"re", m.eigenvalue.real()}, {"im", m.eigenvalue.imag()}, {"wn", m.wn_rad_s},
                   {"zeta", m.zeta}, {"mode", ModeKindName(m.kind)}});
  }
  return out;
}

// Seed 002 robustness (J_RS, J_NP, J_RP of eqs. 59-61) of the QTW at a design point of seed 002
// Table 3 (70, 50, 30, 15, 0, CLEAN), computed by the mu library; null at any other point or
// with --param overrides (the workflow is defined by the design point and its Table 3 neighbours).
nlohmann::json QtwRobustnessJson(const ModelQuery& q, const std::string& law) {
  if (q.point.empty() || !q.params.empty() || q.point == "90") return nullptr;
  bool design_point = false;
  for (const auto& dp : mu::QtwDesignPoints()) design_point = design_point || dp.nominal == q.point;
  if (!design_point) return nullptr;
  const mu::QtwRobustnessResult rr = mu::QtwRobustnessAt(law, q.weights, q.point);
  return {{"point", rr.point},
          {"schedule", law},
          {"weights", q.weights},
          {"j_rs", Finite(rr.j_rs)},
          {"j_np", Finite(rr.j_np)},
          {"j_rp", Finite(rr.j_rp)},
          {"j_rp_lower", Finite(rr.j_rp_lower)},
          {"j_rp_certified", Finite(rr.j_rp_certified)},
          {"j_rs_grid", Finite(rr.j_rs_grid)},
          {"j_np_grid", Finite(rr.j_np_grid)},
          {"j_rs_exact_l", Finite(rr.j_rs_exact_l)},
          {"j_rp_exact_l", Finite(rr.j_rp_exact_l)},
          {"j_rs_exact_l_peak_rad_s", Finite(rr.j_rs_exact_l_peak_rad_s)},
          {"j_rp_exact_l_peak_rad_s", Finite(rr.j_rp_exact_l_peak_rad_s)},
          {"w_u_band_position", Finite(rr.w_u_band_position)},
          {"w_u_coverage", Finite(rr.w_u_coverage)},
          {"j_rs_peak_rad_s", Finite(rr.j_rs_peak_rad_s)},
          {"j_np_peak_rad_s", Finite(rr.j_np_peak_rad_s)},
          {"j_rp_peak_rad_s", Finite(rr.j_rp_peak_rad_s)},
          {"nominally_stable", rr.nominally_stable},
          {"robustly_stable", rr.nominally_stable && rr.j_rs < 1.0},
          {"robust_performance", rr.nominally_stable && rr.j_rp_certified < 1.0}};
}

}  // namespace

nlohmann::json ModelReport(const ModelQuery& q) {
  std::vector<std::string> names;
  models::BuiltinModelInfo info;
  for (const auto& m : models::BuiltinModels()) {
    names.push_back(m.name);
    if (m.name == q.model) info = m;
  }
  if (info.name.empty()) {
    std::string list;
    for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
    throw std::invalid_argument("model: unknown model '" + q.model + "'; built-in models: " + list);
  }
  const models::ModelPtr model = models::MakeBuiltinModel(q.model);
  const std::string law = q.scas.empty() ? info.default_scas : q.scas;
  const models::ScasPtr scas = models::MakeBuiltinScas(q.model, law);
  models::ParamVector p = q.point.empty() ? model->Nominal() : model->OperatingPoint(q.point);
  p = model->With(p, q.params);
  models::CheckParams("--param", model->parameters(), p);
  const models::ClosedLoop loop = models::Close(*model, *scas, p);

  nlohmann::json r;
  r["model"] = q.model;
  r["scas"] = law;
  if (!q.point.empty()) r["point"] = q.point;
  for (std::size_t i = 0; i < model->parameters().size(); ++i)
    r["parameters"][model->parameters()[i].name] = p(static_cast<Eigen::Index>(i));
  r["open_loop"]["poles"] = PolesJson(loop.plant.a);
  r["open_loop"]["unstable_poles"] = static_cast<int>(std::count_if(
      r["open_loop"]["poles"].begin(), r["open_loop"]["poles"].end(), [](const nlohmann::json& x) { return x["re"].get<double>() > 0; }));
  r["closed_loop"]["poles"] = PolesJson(loop.system.a);
  const bool stable = IsStable(loop.system.a);
  r["closed_loop"]["stable"] = stable;
  r["closed_loop"]["spectral_abscissa"] = SpectralAbscissa(loop.system.a);

  if (loop.loop.num_inputs() == 1 && loop.loop.num_outputs() == 1) {
    const Margins m = ComputeMargins(loop.loop);
    r["margins"] = {{"loop_signal", loop.loop_signal},
                    {"gain_margin_db", Finite(m.gain_margin_db)},
                    {"phase_crossover_rad_s", Finite(m.phase_crossover_rad_s)},
                    {"phase_margin_deg", Finite(m.phase_margin_deg)},
                    {"gain_crossover_rad_s", Finite(m.gain_crossover_rad_s)}};
  } else {
    r["margins"] = nullptr;
  }
  const auto& in = loop.system.input_names;
  const auto& out = loop.system.output_names;
  const bool has_theta = std::find(out.begin(), out.end(), "theta") != out.end();
  if (stable && has_theta && !in.empty()) {
    const StateSpace g = SelectChannels(loop.system, {0}, {loop.system.OutputIndex("theta")});
    const PitchBandwidth bw = ComputePitchBandwidth(g);
    r["bandwidth"] = {{"input", in.front()}, {"bandwidth_rad_s", Finite(bw.bandwidth_rad_s)},
                      {"phase_bandwidth_rad_s", Finite(bw.phase_bandwidth_rad_s)},
                      {"gain_bandwidth_rad_s", Finite(bw.gain_bandwidth_rad_s)},
                      {"w180_rad_s", Finite(bw.w180_rad_s)}, {"phase_delay_s", Finite(bw.phase_delay_s)}};
  } else {
    r["bandwidth"] = nullptr;
  }
  if (!q.weights.empty()) {
    auto weights = ModelWeights(model);
    if (!weights) throw std::invalid_argument("--weights: model '" + q.model + "' has no weight sets");
    if (std::find(info.weights.begin(), info.weights.end(), q.weights) == info.weights.end())
      throw std::invalid_argument("--weights: unknown weight set '" + q.weights + "' of model '" + q.model + "'");
    const StateSpace s = SelectChannels(loop.system, {loop.system.InputIndex("theta_cmd")}, {loop.system.OutputIndex("e_theta")});
    const StateSpace ws = weights(q.weights, p);
    if (stable) {
      const HinfResult h = HinfNorm(Series(s, ws));
      r["nominal_performance"] = {{"weights", q.weights}, {"value", h.value}, {"peak_rad_s", h.peak_rad_s},
                                  {"met", h.value <= 1.0}};
    } else {
      r["nominal_performance"] = {{"weights", q.weights}, {"value", nullptr}, {"peak_rad_s", nullptr}, {"met", false}};
    }
    if (q.model == "qtw") r["robustness"] = QtwRobustnessJson(q, law);
  }
  return r;
}

}  // namespace clearance::cli
