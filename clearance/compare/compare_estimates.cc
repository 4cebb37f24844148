// Comparators of probability estimates, mu peaks and HIL verdicts.
#include "clearance/compare/detail.h"


namespace clearance::compare::detail {

json CompareProbabilities(const StoredStage& b, const StoredStage& c, const CompareOptions& o,
                          std::vector<std::string>* regressions,
                          std::vector<std::string>* improvements) {
  json out = json::array();
  auto est = [](const ProbabilityRecord& r) {
    return json{{"n", r.n}, {"passes", r.passes}, {"p_hat", Num(r.p_hat)},
                {"ci_lo", Num(r.ci_lo)}, {"ci_hi", Num(r.ci_hi)}, {"confidence", Num(r.confidence)}};
  };
  for (const auto& pb : b.probabilities) {
    const ProbabilityRecord* pc = nullptr;
    for (const auto& x : c.probabilities)
      if (x.candidate == pb.candidate && x.criterion == pb.criterion && Close(x.rho, pb.rho)) pc = &x;
    json e = {{"gain_candidate", pb.candidate}, {"criterion", pb.criterion}, {"rho", Num(pb.rho)},
              {"baseline", est(pb)}};
    std::string what = "stage '" + b.name + "' (" + b.method + "), P(" + pb.criterion + ")";
    if (!pb.candidate.empty()) what += " of '" + pb.candidate + "'";
    if (!Close(pb.rho, 1.0)) what += " at rho " + G(pb.rho);
    if (!pc) {
      e["candidate"] = nullptr;
      e["significant"] = true;
      e["regression"] = true;
      regressions->push_back(what + ": estimate missing in the candidate");
      out.push_back(std::move(e));
      continue;
    }
    // Two estimates differ significantly only when their Clopper-Pearson intervals are disjoint.
    const bool lower = pc->ci_hi < pb.ci_lo, higher = pc->ci_lo > pb.ci_hi;
    const double delta = pc->p_hat - pb.p_hat;
    const bool regression = lower && -delta > o.tolerance_probability;
    e["candidate"] = est(*pc);
    e["delta"] = Num(delta);
    e["significant"] = lower || higher;
    e["regression"] = regression;
    const std::string detail = G(pb.p_hat) + " [" + G(pb.ci_lo) + ", " + G(pb.ci_hi) + "] -> " +
                               G(pc->p_hat) + " [" + G(pc->ci_lo) + ", " + G(pc->ci_hi) + "]";
    if (regression)
      regressions->push_back(what + ": dropped significantly " + detail + " (drop " + G(-delta) +
                             " > tolerance " + G(o.tolerance_probability) + ")");
    if (higher) improvements->push_back(what + ": rose significantly " + detail);
    out.push_back(std::move(e));
  }
  return out;
}


namespace {

bool IsRobustnessCurve(const std::string& curve) {
  return curve == "j_rs" || curve == "j_np" || curve == "j_rp" || curve == "mu_peak";
}

}  // namespace

json CompareMu(const StoredStage& b, const StoredStage& c, std::vector<std::string>* regressions,
               std::vector<std::string>* improvements, std::int64_t* unchanged) {
  json out = json::array();
  for (const auto& mb : b.mu_peaks) {
    const StoredMuPeak* mc = nullptr;
    for (const auto& x : c.mu_peaks)
      if (x.design_point == mb.design_point && x.curve == mb.curve) mc = &x;
    const bool robust = IsRobustnessCurve(mb.curve);
    const bool cleared_b = robust && mb.upper < 1.0;
    const bool cleared_c = robust && mc && mc->upper < 1.0;
    const bool regression = cleared_b && !cleared_c;
    const std::string what = "stage '" + b.name + "' (mu), " + mb.design_point + " " + mb.curve + " peak";
    if (mc && Close(mb.upper, mc->upper) && !regression) {
      ++*unchanged;
      continue;
    }
    json e = {{"design_point", mb.design_point},
              {"curve", mb.curve},
              {"robustness", robust},
              {"baseline", {{"upper", Num(mb.upper)}, {"lower", Num(mb.lower)}, {"frequency_rad_s", Num(mb.frequency_rad_s)}}},
              {"candidate", mc ? json{{"upper", Num(mc->upper)}, {"lower", Num(mc->lower)}, {"frequency_rad_s", Num(mc->frequency_rad_s)}} : json(nullptr)},
              {"delta", mc ? Num(mc->upper - mb.upper) : json(nullptr)},
              {"regression", regression}};
    if (regression)
      regressions->push_back(what + (mc ? " rose from " + G(mb.upper) + " to " + G(mc->upper) + " (was < 1, is not now)"
                                        : " missing in the candidate"));
    if (robust && !cleared_b && cleared_c)
      improvements->push_back(what + " fell from " + G(mb.upper) + " to " + G(mc->upper) + " (< 1 now)");
    out.push_back(std::move(e));
  }
  return out;
}

json CompareHil(const StoredStage& b, const StoredStage& c, std::vector<std::string>* regressions,
                std::vector<std::string>* improvements, json* unmatched) {
  json out = json::array();
  std::vector<bool> used(c.hil_runs.size(), false);
  for (const auto& rb : b.hil_runs) {
    const StoredHilRun* rc = nullptr;
    for (std::size_t j = 0; j < c.hil_runs.size(); ++j)
      if (!used[j] && SameVector(rb.params, c.hil_runs[j].params)) {
        rc = &c.hil_runs[j];
        used[j] = true;
        break;
      }
    const json params = ParamsObject(b.parameters, rb.params);
    if (!rc) {
      (*unmatched)["baseline_only"].push_back({{"point_index", rb.point_index}, {"label", rb.label},
                                               {"verdict", rb.verdict}, {"params", params}});
      continue;
    }
    const bool regression = rb.verdict == "pass" && rc->verdict != "pass";
    const bool improvement = rb.verdict != "pass" && rc->verdict == "pass";
    json e = {{"point_index", rb.point_index},
              {"candidate_point_index", rc->point_index},
              {"label", rb.label},
              {"params", params},
              {"baseline", {{"verdict", rb.verdict}, {"margin", Num(rb.margin)}, {"fault", rb.fault}}},
              {"candidate", {{"verdict", rc->verdict}, {"margin", Num(rc->margin)}, {"fault", rc->fault}}},
              {"changed", rb.verdict != rc->verdict},
              {"regression", regression}};
    const std::string what = "stage '" + b.name + "' (hil), point " + std::to_string(rb.point_index) +
                             " '" + rb.label + "' [" + ParamsText(params, b.parameters) + "]";
    if (regression)
      regressions->push_back(what + ": " + rb.verdict + " -> " + rc->verdict +
                             (rc->verdict == "rig_fault" ? " (" + rc->fault + ")" : " (rig margin " + G(rb.margin) + " -> " + G(rc->margin) + ")"));
    if (improvement) improvements->push_back(what + ": " + rb.verdict + " -> pass");
    out.push_back(std::move(e));
  }
  for (std::size_t j = 0; j < c.hil_runs.size(); ++j)
    if (!used[j])
      (*unmatched)["candidate_only"].push_back(
          {{"point_index", c.hil_runs[j].point_index}, {"label", c.hil_runs[j].label},
           {"verdict", c.hil_runs[j].verdict}, {"params", ParamsObject(c.parameters, c.hil_runs[j].params)}});
  return out;
}

/// Replaces every JSON string equal to `from` by `to` (recursively).

}  // namespace clearance::compare::detail
