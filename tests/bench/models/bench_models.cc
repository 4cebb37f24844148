// Closed-loop evaluations per second: parameters -> model -> closed loop -> eigenvalues -> modal
// classification. Baseline: dynamic-size path (Linearize + generic Close into StateSpace +
// clearance::Modes). Fast: fixed-size evaluators (fast_evaluator.h). Run:
//   build-models/tests/bench/models/bench_models --benchmark_min_time=1
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "clearance/lti/modal.h"
#include "clearance/models/fast_evaluator.h"
#include "clearance/models/model_registry.h"
#include "clearance/models/pi_rate_scas.h"
#include "clearance/models/static_feedback_scas.h"

namespace cm = clearance::models;

namespace {

constexpr int kSamples = 4096;

// Random parameter vectors inside each parameter's box (deterministic seed).
std::vector<cm::ParamVector> Samples(const cm::AircraftModel& model, bool qtw) {
  std::mt19937_64 rng(42);
  std::vector<cm::ParamVector> out;
  for (int i = 0; i < kSamples; ++i) {
    cm::ParamVector p = model.Nominal();
    for (std::size_t k = 0; k < model.parameters().size(); ++k) {
      const auto& info = model.parameters()[k];
      if (info.distribution == cm::Distribution::kFixed) continue;
      std::uniform_real_distribution<double> u(info.lo, info.hi);
      p[static_cast<Eigen::Index>(k)] = u(rng);
    }
    if (qtw) p[cm::QtwModel::kClean] = 0.0;
    out.push_back(p);
  }
  return out;
}

void BM_Mh1000_Baseline(benchmark::State& state) {
  auto model = cm::MakeBuiltinModel("mh1000");
  auto scas = cm::MakeBuiltinScas("mh1000", "K4");
  const auto samples = Samples(*model, false);
  std::size_t i = 0;
  for (auto _ : state) {
    const cm::ParamVector& p = samples[i++ % samples.size()];
    const cm::ClosedLoop cl = cm::Close(*model, *scas, p);
    const std::vector<clearance::Mode> modes = clearance::Modes(cl.system.a);
    const cm::LongitudinalModes s = cm::SummarizeModes(modes.data(), static_cast<int>(modes.size()));
    benchmark::DoNotOptimize(s);
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_Mh1000_Fast(benchmark::State& state) {
  auto model = std::make_shared<const cm::Mh1000Model>();
  const cm::Mh1000FastEvaluator eval(model, cm::Mh1000ReferenceData().gains.at("K4"));
  const auto samples = Samples(*model, false);
  std::size_t i = 0;
  for (auto _ : state) {
    const cm::ModalEvaluation<4> r = eval.Evaluate(samples[i++ % samples.size()].data());
    benchmark::DoNotOptimize(r);
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_Qtw_Baseline(benchmark::State& state) {
  auto model = cm::MakeBuiltinModel("qtw");
  auto scas = cm::MakeBuiltinScas("qtw", "baseline");
  const auto samples = Samples(*model, true);
  std::size_t i = 0;
  for (auto _ : state) {
    const cm::ParamVector& p = samples[i++ % samples.size()];
    const cm::ClosedLoop cl = cm::Close(*model, *scas, p);
    const std::vector<clearance::Mode> modes = clearance::Modes(cl.system.a);
    const cm::LongitudinalModes s = cm::SummarizeModes(modes.data(), static_cast<int>(modes.size()));
    benchmark::DoNotOptimize(s);
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_Qtw_Fast(benchmark::State& state) {
  auto model = std::make_shared<const cm::QtwModel>();
  const cm::QtwFastEvaluator eval(model, cm::QtwScasConfig("baseline"));
  const auto samples = Samples(*model, true);
  std::size_t i = 0;
  for (auto _ : state) {
    const cm::ModalEvaluation<8> r = eval.Evaluate(samples[i++ % samples.size()].data());
    benchmark::DoNotOptimize(r);
  }
  state.SetItemsProcessed(state.iterations());
}

}  // namespace

BENCHMARK(BM_Mh1000_Baseline);
BENCHMARK(BM_Mh1000_Fast);
BENCHMARK(BM_Qtw_Baseline);
BENCHMARK(BM_Qtw_Fast);
BENCHMARK_MAIN();
