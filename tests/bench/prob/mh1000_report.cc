// Runs the seed 000 MH1000 workflow with the paper's settings and prints the tables of
// docs/results/mh1000.md (Markdown). Usage: mh1000_report [--jobs N] [--seed S]
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "clearance/prob/mh1000_workflow.h"

using clearance::prob::Mh1000Candidate;

int main(int argc, char** argv) {
  clearance::prob::Mh1000WorkflowOptions o;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (std::strcmp(argv[i], "--jobs") == 0) o.jobs = std::atoi(argv[i + 1]);
    if (std::strcmp(argv[i], "--seed") == 0) o.seed = std::strtoull(argv[i + 1], nullptr, 10);
  }
  const clearance::models::Mh1000Model model;
  const auto r = clearance::prob::RunMh1000Workflow(model, o);
  const auto& box = o.gain_box.lo.size() ? o.gain_box : clearance::prob::Mh1000DefaultGainBox(model.data());
  std::printf("seed %llu, jobs %d\n\n", static_cast<unsigned long long>(o.seed), o.jobs);
  std::printf("gain box lo: %.6g %.6g %.6g %.6g\ngain box hi: %.6g %.6g %.6g %.6g\n", box.lo(0), box.lo(1), box.lo(2),
              box.lo(3), box.hi(0), box.hi(1), box.hi(2), box.hi(3));
  std::printf("RGS: N_K = %lld, s = %zu, %.3f s\n", static_cast<long long>(r.rgs.num_samples), r.rgs.successes.size(),
              r.seconds_rgs);
  std::printf("analysis: %lld evaluations, %.3f s (%.0f /s)\n\n", static_cast<long long>(r.evaluations),
              r.seconds_analysis, r.evaluations / r.seconds_analysis);
  std::printf("| gain | K_V | K_alpha | K_q | K_theta | S_RGS margin | w_sp | z_sp | w_ph | z_ph | w_BW |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const Mh1000Candidate& c : r.candidates) {
    std::printf("| %s | %.5g | %.5g | %.5g | %.5g | %+.3f | %.3f | %.3f | %.3f | %.3f | %.3f |\n", c.name.c_str(),
                c.gain(0), c.gain(1), c.gain(2), c.gain(3), c.s_rgs.margin, c.nominal.modes.wn_sp,
                c.nominal.modes.zeta_sp, c.nominal.modes.wn_ph, c.nominal.modes.zeta_ph, c.nominal.bandwidth_rad_s);
  }
  std::printf("\n| gain | P_RSRA %% [95%% CP] | P_RPRA %% [95%% CP] | P_W %% | dP_RSRA | dP_RPRA | dP_W | P_TOT |\n");
  std::printf("|---|---|---|---|---|---|---|---|\n");
  for (std::size_t i = 0; i < r.candidates.size(); ++i) {
    const Mh1000Candidate& c = r.candidates[i];
    const auto& s = r.selection.scores[i];
    const auto& a = c.full.criteria[0];
    const auto& b = c.full.criteria[1];
    std::printf("| %s%s | %.2f [%.2f, %.2f] | %.2f [%.2f, %.2f] | %.2f | %.4g | %.4g | %.4f | %.4f |\n", c.name.c_str(),
                static_cast<int>(i) == r.selection.best ? " **best**" : "", 100 * a.probability, 100 * a.interval.lo,
                100 * a.interval.hi, 100 * b.probability, 100 * b.interval.lo, 100 * b.interval.hi, 100 * s.p_w,
                s.dp_stability, s.dp_performance, s.dp_w, s.p_tot);
  }
  if (r.selection_table4.best >= 0) {
    std::printf("\nselection over the paper's set {K1..K5}: %s (P_TOT %.4f)\n",
                r.selection_table4.scores[static_cast<std::size_t>(r.selection_table4.best)].name.c_str(),
                r.selection_table4.scores[static_cast<std::size_t>(r.selection_table4.best)].p_tot);
  }
  std::printf("\ndegradation curves (P_RSRA %% / P_RPRA %%, aero frozen):\n\n| rho |");
  for (const Mh1000Candidate& c : r.candidates) std::printf(" %s |", c.name.c_str());
  std::printf("\n|---|");
  for (std::size_t i = 0; i < r.candidates.size(); ++i) std::printf("---|");
  std::printf("\n");
  for (std::size_t k = 0; k < r.candidates.front().curve.points.size(); ++k) {
    std::printf("| %.3f |", r.candidates.front().curve.points[k].rho);
    for (const Mh1000Candidate& c : r.candidates) {
      std::printf(" %.1f / %.1f |", 100 * c.curve.points[k].result.criteria[0].probability,
                  100 * c.curve.points[k].result.criteria[1].probability);
    }
    std::printf("\n");
  }
  const auto& w = r.candidates.front().full.criteria[0].worst;
  if (!w.empty()) {
    std::printf("\nworst S_RSRA sample of %s: index %llu margin %.3f\n", r.candidates.front().name.c_str(),
                static_cast<unsigned long long>(w[0].index), w[0].margin);
  }
  return 0;
}
