// Probabilistic-method throughput. RSRA samples/s on the MH1000 (16 parameters, modal spec
// S_RSRA) and on the QTW (6 parameters, closed-loop stability), with 1 and 2 threads, beside the
// naive baseline (dynamic path: Linearize + generic Close into StateSpace + clearance::Modes)
// measured in the same run; RGS wall time with the paper's settings (eps 4e-5, delta 3e-4,
// N_K = 202790, 2 critical parameters, 4 vertices) on one thread. Run:
//   <build>/tests/bench/prob/bench_prob --benchmark_min_time=1   # <build>: any build dir of this tree
#include <memory>
#include <vector>

#include <benchmark/benchmark.h>

#include "clearance/lti/modal.h"
#include "clearance/models/fast_evaluator.h"
#include "clearance/models/model_registry.h"
#include "clearance/models/pi_rate_scas.h"
#include "clearance/prob/mh1000_workflow.h"

namespace cm = clearance::models;
namespace cp = clearance::prob;

namespace {

constexpr std::int64_t kN = 11717;  // Chernoff N for eps = delta = 0.0145

cp::RsraOptions Options(int jobs, std::vector<std::string> criteria) {
  cp::RsraOptions o;
  o.samples.fixed_n = kN;
  o.seed = 7;
  o.jobs = jobs;
  o.criteria = std::move(criteria);
  return o;
}

const cm::Mh1000Model& Mh1000() {
  static const cm::Mh1000Model kModel;
  return kModel;
}
Eigen::RowVector4d K4() { return Mh1000().data().gains.at("K4"); }

void BM_RsraMh1000Modal(benchmark::State& state) {
  const cp::ParameterSpace space = cp::ParameterSpaceFromModel(Mh1000());
  const auto f = cp::Mh1000Evaluator(Mh1000(), K4(), cp::ModalSpec{}, cp::PitchPerformanceSpec{}, false);
  const cp::RsraOptions o = Options(static_cast<int>(state.range(0)), cp::Mh1000CriterionNames());
  for (auto _ : state) benchmark::DoNotOptimize(cp::RunRsra(space, o, f));
  state.SetItemsProcessed(state.iterations() * kN);
}

void BM_RsraMh1000Modal_NaiveBaseline(benchmark::State& state) {
  const cp::ParameterSpace space = cp::ParameterSpaceFromModel(Mh1000());
  const auto scas = cm::MakeBuiltinScas("mh1000", "K4");
  cp::SampleEvaluator eval = [&scas](const Eigen::VectorXd& pi, std::vector<clearance::CriterionVerdict>& out) {
    const cm::ClosedLoop cl = cm::Close(Mh1000(), *scas, pi);
    const std::vector<clearance::Mode> modes = clearance::Modes(cl.system.a);
    Eigen::Vector4cd l;
    for (int i = 0; i < 4; ++i) l[i] = modes[static_cast<std::size_t>(i)].eigenvalue;
    out[0] = cp::EvaluateModes(cp::ModalSpec{}, cp::PairModes(l));
  };
  const cp::RsraOptions o = Options(static_cast<int>(state.range(0)), {"S_RSRA"});
  for (auto _ : state) benchmark::DoNotOptimize(cp::RunRsra(space, o, eval));
  state.SetItemsProcessed(state.iterations() * kN);
}

void BM_RsraMh1000ModalAndBandwidth(benchmark::State& state) {
  const cp::ParameterSpace space = cp::ParameterSpaceFromModel(Mh1000());
  const auto f = cp::Mh1000Evaluator(Mh1000(), K4(), cp::ModalSpec{}, cp::PitchPerformanceSpec{}, true);
  const cp::RsraOptions o = Options(static_cast<int>(state.range(0)), cp::Mh1000CriterionNames());
  for (auto _ : state) benchmark::DoNotOptimize(cp::RunRsra(space, o, f));
  state.SetItemsProcessed(state.iterations() * kN);
}

// QTW: tilt uniform over [0, 90] deg with the flaps extended, four derivative scalings uniform;
// criterion: closed-loop stability with margin -max Re(lambda).
cp::ParameterSpace QtwSpace(const cm::AircraftModel& model) {
  cp::ParameterSpace s = cp::ParameterSpaceFromModel(model);
  return s.WithDistribution(cm::QtwModel::kClean, cp::Distribution::Fixed(0.0));
}

void BM_RsraQtwStability(benchmark::State& state) {
  auto model = std::make_shared<const cm::QtwModel>();
  const cm::QtwFastEvaluator fast(model, cm::QtwScasConfig("baseline"));
  const cp::ParameterSpace space = QtwSpace(*model);
  cp::SampleEvaluator eval = [&fast](const Eigen::VectorXd& pi, std::vector<clearance::CriterionVerdict>& out) {
    const cm::ModalEvaluation<8> r = fast.Evaluate(pi.data());
    out[0] = {r.summary.stable(), -r.summary.max_real};
  };
  const cp::RsraOptions o = Options(static_cast<int>(state.range(0)), {"stable"});
  for (auto _ : state) benchmark::DoNotOptimize(cp::RunRsra(space, o, eval));
  state.SetItemsProcessed(state.iterations() * kN);
}

void BM_RsraQtwStability_NaiveBaseline(benchmark::State& state) {
  auto model = cm::MakeBuiltinModel("qtw");
  auto scas = cm::MakeBuiltinScas("qtw", "baseline");
  const cp::ParameterSpace space = QtwSpace(*model);
  cp::SampleEvaluator eval = [&](const Eigen::VectorXd& pi, std::vector<clearance::CriterionVerdict>& out) {
    const cm::ClosedLoop cl = cm::Close(*model, *scas, pi);
    const double abscissa = clearance::SpectralAbscissa(cl.system.a);
    out[0] = {abscissa < 0.0, -abscissa};
  };
  const cp::RsraOptions o = Options(static_cast<int>(state.range(0)), {"stable"});
  for (auto _ : state) benchmark::DoNotOptimize(cp::RunRsra(space, o, eval));
  state.SetItemsProcessed(state.iterations() * kN);
}

// Algorithm 1 with the paper's settings on the default gain box around Table 4.
void BM_RgsPaperSettings(benchmark::State& state) {
  const cm::Mh1000Model& model = Mh1000();
  const cp::ParameterSpace space = cp::ParameterSpaceFromModel(model);
  std::vector<Eigen::MatrixXd> va, vb;
  for (const Eigen::VectorXd& p : cp::CriticalVertices(
           space, {model.ParameterIndex("flight_speed_mps"), model.ParameterIndex("mass_kg")})) {
    Eigen::Matrix4d a;
    Eigen::Vector4d b;
    model.Matrices(p.data(), &a, &b);
    va.emplace_back(a);
    vb.emplace_back(b);
  }
  const cp::ModalVertexCriterion crit(va, vb, cp::ModalSpec{});
  const cp::GainBox box = cp::Mh1000DefaultGainBox(model.data());
  cp::RgsOptions o;  // eps 4e-5, delta 3e-4
  o.jobs = static_cast<int>(state.range(0));
  std::size_t s = 0;
  for (auto _ : state) {
    const cp::RgsResult r = cp::RunRgs(box, o, cp::GainCriterion(crit));
    s = r.successes.size();
    benchmark::DoNotOptimize(s);
  }
  state.counters["N_K"] = static_cast<double>(clearance::prob::LogOverLogSampleSize(4e-5, 3e-4));
  state.counters["successes"] = static_cast<double>(s);
  state.SetItemsProcessed(state.iterations() * clearance::prob::LogOverLogSampleSize(4e-5, 3e-4));
}

}  // namespace

BENCHMARK(BM_RsraMh1000Modal)->Arg(1)->Arg(2)->UseRealTime()->MeasureProcessCPUTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RsraMh1000Modal_NaiveBaseline)->Arg(1)->UseRealTime()->MeasureProcessCPUTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RsraMh1000ModalAndBandwidth)->Arg(1)->Arg(2)->UseRealTime()->MeasureProcessCPUTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RsraQtwStability)->Arg(1)->Arg(2)->UseRealTime()->MeasureProcessCPUTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RsraQtwStability_NaiveBaseline)->Arg(1)->UseRealTime()->MeasureProcessCPUTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RgsPaperSettings)->Arg(1)->UseRealTime()->MeasureProcessCPUTime()->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
