// bench_mu: QTW J_RS/J_NP/J_RP per design point and a 14-parameter real mu upper-bound sweep,
// each against a plain sigma_max sweep of the same system on the same grid (baseline).
#include <benchmark/benchmark.h>

#include <string>

#include "clearance/lti/freq_response.h"
#include "clearance/lti/interconnect.h"
#include "clearance/mu/model_studies.h"
#include "clearance/mu/qtw_robustness.h"
#include "clearance/mu/weight_fit.h"

namespace clearance::mu {
namespace {

const char* const kPoints[] = {"30", "70"};  // an easy and the hardest weight shape

// The whole design point: l(w), exact-l figures, band fit of W_U, coverage on the 10x grid, N,
// J_RS/J_NP/J_RP + S_WC on 300 points + refinement, H-infinity certificates, J_RP certificate.
void BM_QtwDesignPointFull(benchmark::State& st) {
  SweepOptions opt;  // 300 points + refinement
  const char* point = kPoints[st.range(0)];
  for (auto _ : st) benchmark::DoNotOptimize(QtwRobustnessAt("A", "WP0", point, opt).j_rp);
  st.SetLabel(std::string("A/WP0/") + point);
}
BENCHMARK(BM_QtwDesignPointFull)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// The same with the seed-style least-squares fit (no band fit; everything else identical).
void BM_QtwDesignPointLeastSquares(benchmark::State& st) {
  QtwPointInput in = QtwPointInputAt("A", "WP0", kPoints[st.range(0)], SweepOptions{});
  in.fit = QtwPointInput::WeightFit::kLeastSquares;
  for (auto _ : st) benchmark::DoNotOptimize(EvaluateQtwDesignPoint(in).j_rp);
  st.SetLabel(std::string("A/WP0/") + kPoints[st.range(0)]);
}
BENCHMARK(BM_QtwDesignPointLeastSquares)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// The band fit alone, on the design point's own band (sweep grid only, no extension).
void BM_QtwBandFit(benchmark::State& st) {
  const QtwRobustnessResult r = QtwRobustnessAt("A", "WP0", kPoints[st.range(0)]);
  int evals = 0;
  for (auto _ : st) {
    const BandFit f = FitBandWeight(r.curves.w_rad_s, r.curves.l, r.curves.w_u_band, 2);
    evals = f.evaluations;
    benchmark::DoNotOptimize(f.band_position);
  }
  st.counters["evaluations"] = evals;
}
BENCHMARK(BM_QtwBandFit)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// The J_RP certificate over the sweep band alone (N with the fitted weight).
void BM_QtwJrpCertificate(benchmark::State& st) {
  const QtwPointInput in = QtwPointInputAt("A", "WP0", kPoints[st.range(0)], SweepOptions{});
  const QtwRobustnessResult r = EvaluateQtwDesignPoint(in);
  const StateSpace n = QtwClosedLoop(in, r.w_u);
  int checks = 0;
  for (auto _ : st) benchmark::DoNotOptimize(CertifiedMuUpperOnBand(n, r.curves.w_rad_s, r.j_rp * (1 + 1e-4), &checks));
  st.counters["eigenproblems"] = checks;
}
BENCHMARK(BM_QtwJrpCertificate)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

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
