// LTI toolkit benchmarks; each algorithm next to a straightforward baseline in the same run.
#include <benchmark/benchmark.h>

#include <cstdlib>

#include <unsupported/Eigen/MatrixFunctions>

#include "clearance/lti/charpoly.h"
#include "clearance/lti/discretize.h"
#include "clearance/lti/freq_response.h"
#include "clearance/lti/hinf.h"
#include "clearance/lti/modal.h"

namespace clearance {
namespace {

// Eight states: four lightly damped pairs hidden by a similarity transform, 2 inputs, 2 outputs.
StateSpace EightStateSystem() {
  std::srand(5);
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(8, 8);
  const double wn[] = {0.5, 1.3, 3.0, 7.0}, zeta[] = {0.05, 0.02, 0.08, 0.03};
  for (int i = 0; i < 4; ++i) {
    a(2 * i, 2 * i + 1) = 1.0;
    a(2 * i + 1, 2 * i) = -wn[i] * wn[i];
    a(2 * i + 1, 2 * i + 1) = -2 * zeta[i] * wn[i];
  }
  const Eigen::MatrixXd t = Eigen::MatrixXd::Random(8, 8) + 3.0 * Eigen::MatrixXd::Identity(8, 8);
  StateSpace g;
  g.a = t * a * t.inverse();
  g.b = Eigen::MatrixXd::Random(8, 2);
  g.c = Eigen::MatrixXd::Random(2, 8);
  g.d = Eigen::MatrixXd::Random(2, 2) * 0.1;
  g.Validate();
  return g;
}

void BM_HinfNormBruinsmaSteinbuch8(benchmark::State& state) {
  const StateSpace g = EightStateSystem();
  for (auto _ : state) benchmark::DoNotOptimize(HinfNorm(g).value);
}
BENCHMARK(BM_HinfNormBruinsmaSteinbuch8);

// Baseline: max singular value on a 2000-point log grid (and still less accurate).
void BM_HinfNormGrid2000Baseline8(benchmark::State& state) {
  const StateSpace g = EightStateSystem();
  const std::vector<double> w = LogSpace(1e-2, 1e2, 2000);
  for (auto _ : state) {
    const FrequencyResponder fr(g);
    double best = 0.0;
    for (double x : w) best = std::max(best, Eigen::JacobiSVD<Eigen::MatrixXcd>(fr.EvalJw(x)).singularValues()(0));
    benchmark::DoNotOptimize(best);
  }
}
BENCHMARK(BM_HinfNormGrid2000Baseline8);

void BM_FreqResponseHessenberg8x100(benchmark::State& state) {
  const StateSpace g = EightStateSystem();
  const std::vector<double> w = LogSpace(1e-2, 1e2, 100);
  for (auto _ : state) {
    const FrequencyResponder fr(g);
    for (double x : w) benchmark::DoNotOptimize(fr.EvalJw(x)(0, 0));
  }
}
BENCHMARK(BM_FreqResponseHessenberg8x100);

// Baseline: a dense complex LU of (jwI - A) at every frequency.
void BM_FreqResponseDenseLuBaseline8x100(benchmark::State& state) {
  const StateSpace g = EightStateSystem();
  const std::vector<double> w = LogSpace(1e-2, 1e2, 100);
  for (auto _ : state) {
    for (double x : w) {
      Eigen::MatrixXcd m = -g.a.cast<std::complex<double>>();
      m.diagonal().array() += std::complex<double>(0, x);
      const Eigen::MatrixXcd h = g.c.cast<std::complex<double>>() * m.partialPivLu().solve(g.b.cast<std::complex<double>>());
      benchmark::DoNotOptimize(h(0, 0));
    }
  }
}
BENCHMARK(BM_FreqResponseDenseLuBaseline8x100);

void BM_CharPolyLaBudde8(benchmark::State& state) {
  const StateSpace g = EightStateSystem();
  for (auto _ : state) benchmark::DoNotOptimize(CharPoly(g.a)(8));
}
BENCHMARK(BM_CharPolyLaBudde8);

// Baseline: eigenvalues, then multiply out the root factors.
void BM_CharPolyFromEigenvaluesBaseline8(benchmark::State& state) {
  const StateSpace g = EightStateSystem();
  for (auto _ : state) benchmark::DoNotOptimize(PolyFromRoots(Eigenvalues(g.a))(8));
}
BENCHMARK(BM_CharPolyFromEigenvaluesBaseline8);

void BM_DiscretizeZohPade8(benchmark::State& state) {
  const StateSpace g = EightStateSystem();
  for (auto _ : state) benchmark::DoNotOptimize(DiscretizeZoh(g, 0.01).a(0, 0));
}
BENCHMARK(BM_DiscretizeZohPade8);

// Baseline: 20-term Taylor series of the augmented exponential (accurate here since ||M dt|| << 1).
void BM_DiscretizeZohTaylorBaseline8(benchmark::State& state) {
  const StateSpace g = EightStateSystem();
  for (auto _ : state) {
    Eigen::MatrixXd m = Eigen::MatrixXd::Zero(10, 10);
    m.topLeftCorner(8, 8) = g.a * 0.01;
    m.topRightCorner(8, 2) = g.b * 0.01;
    Eigen::MatrixXd term = Eigen::MatrixXd::Identity(10, 10), sum = term;
    for (int k = 1; k <= 20; ++k) {
      term = term * m / k;
      sum += term;
    }
    benchmark::DoNotOptimize(sum(0, 0));
  }
}
BENCHMARK(BM_DiscretizeZohTaylorBaseline8);

void BM_Modes8(benchmark::State& state) {
  const StateSpace g = EightStateSystem();
  for (auto _ : state) benchmark::DoNotOptimize(Modes(g.a).size());
}
BENCHMARK(BM_Modes8);

Eigen::Matrix4d Longitudinal4() {
  Eigen::Matrix4d a;
  a << -0.02, 0.1, 0.0, -9.81, -0.3, -1.2, 30.0, 0.0, 0.001, -0.05, -2.0, 0.0, 0.0, 0.0, 1.0, 0.0;
  return a;
}

void BM_ModesFixed4(benchmark::State& state) {
  const Eigen::Matrix4d a = Longitudinal4();
  for (auto _ : state) benchmark::DoNotOptimize(ModesFixed<4>(a)[0].wn_rad_s);
}
BENCHMARK(BM_ModesFixed4);

// Baseline: the dynamic-size path on the same 4 x 4 matrix.
void BM_ModesDynamic4Baseline(benchmark::State& state) {
  const Eigen::MatrixXd a = Longitudinal4();
  for (auto _ : state) benchmark::DoNotOptimize(Modes(a)[0].wn_rad_s);
}
BENCHMARK(BM_ModesDynamic4Baseline);

}  // namespace
}  // namespace clearance

BENCHMARK_MAIN();
