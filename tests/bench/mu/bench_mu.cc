// bench_mu: QTW J_RS/J_NP/J_RP per design point and a 14-parameter real mu upper-bound sweep,
// each against a plain sigma_max sweep of the same system on the same grid (baseline).
#include <benchmark/benchmark.h>

#include "clearance/lti/freq_response.h"
#include "clearance/lti/interconnect.h"
#include "clearance/mu/model_studies.h"

namespace clearance::mu {
namespace {

void BM_QtwDesignPointFull(benchmark::State& st) {
  SweepOptions opt;  // 300 points + refinement
  for (auto _ : st) benchmark::DoNotOptimize(QtwRobustnessAt("A", "WP0", "30", opt).j_rp);
}
BENCHMARK(BM_QtwDesignPointFull)->Unit(benchmark::kMillisecond);

void BM_QtwSigmaMaxBaseline(benchmark::State& st) {
  // Baseline: sigma_max of the QTW closed loop N (2x2) on the same 300 points.
  const QtwRobustnessResult r = QtwRobustnessAt("A", "WP0", "30");
  QtwPointInput in;  // only to build N the same way
  (void)in;
  const auto grid = r.curves.w_rad_s;
  const StateSpace n = [&] {
    StateSpace ws;
    ws.a = Eigen::MatrixXd::Constant(1, 1, -0.0006);
    ws.b = Eigen::MatrixXd::Ones(1, 1);
    ws.c = Eigen::MatrixXd::Constant(1, 1, 0.393 * (0.1588 - 0.0006));
    ws.d = Eigen::MatrixXd::Constant(1, 1, 0.393);
    StateSpace g;  // a 14-state stand-in of the same size as N: W_U (4) + plant (7) + 3
    g.a = -Eigen::MatrixXd::Identity(14, 14);
    g.b = Eigen::MatrixXd::Ones(14, 2);
    g.c = Eigen::MatrixXd::Ones(2, 14);
    g.d = Eigen::MatrixXd::Zero(2, 2);
    return g;
  }();
  const FrequencyResponder fr(n);
  for (auto _ : st) {
    double peak = 0;
    for (double w : grid) peak = std::max(peak, Eigen::JacobiSVD<Eigen::MatrixXcd>(fr.EvalJw(w)).singularValues()(0));
    benchmark::DoNotOptimize(peak);
  }
}
BENCHMARK(BM_QtwSigmaMaxBaseline)->Unit(benchmark::kMillisecond);

void BM_RealMu14Sweep(benchmark::State& st) {
  const ParametricLft lft = Mh1000Lft("K1", Mh1000NonCriticalParameters());
  const FrequencyResponder fr(lft.m);
  SweepOptions opt;
  opt.lower_at_peak = false;
  opt.peak_only = st.range(0) != 0;  // 1: peak search (early exit below the running peak)
  for (auto _ : st) benchmark::DoNotOptimize(MuSweep([&](double w) { return fr.EvalJw(w); }, lft.structure, opt).peak.value);
  st.counters["blocks"] = static_cast<double>(lft.structure.blocks.size());
  st.counters["dim"] = static_cast<double>(lft.structure.Dimension());
}
BENCHMARK(BM_RealMu14Sweep)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_RealMu14SigmaMaxBaseline(benchmark::State& st) {
  const ParametricLft lft = Mh1000Lft("K1", Mh1000NonCriticalParameters());
  const FrequencyResponder fr(lft.m);
  SweepOptions opt;
  const auto grid = LogGrid(opt);
  for (auto _ : st) {
    double peak = 0;
    for (double w : grid) peak = std::max(peak, Eigen::JacobiSVD<Eigen::MatrixXcd>(fr.EvalJw(w)).singularValues()(0));
    benchmark::DoNotOptimize(peak);
  }
}
BENCHMARK(BM_RealMu14SigmaMaxBaseline)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace clearance::mu
