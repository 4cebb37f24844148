// Stored verdicts per second: building MH1000-shaped sample records (16 parameters, 4 criteria)
// with no store, against building and storing them in batches in a SQLite file (WAL), in the
// same run. items_per_second counts verdicts (samples x criteria).
//
// BM_Mh1000GridCampaign is the end-to-end figure: a real MH1000 grid campaign (parsed campaign
// text, BuildMethods, RunCampaign with the in-process model evaluator) with --jobs 1 and 2, into
// the SQLite store and into a sink that discards everything, in the same process. The main()
// prints the store/no-store ratios of the medians at the end.

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Dense>
#include <benchmark/benchmark.h>

#include "clearance/campaign/campaign.h"
#include "clearance/runner/method.h"
#include "clearance/campaign/campaign_hash.h"
#include "clearance/results/records.h"
#include "clearance/results/result_sink.h"
#include "clearance/runner/runner.h"
#include "clearance/util/log.h"
#include "web/json_reader.h"
#include "db/sqlite_store.h"

namespace {

constexpr int kParams = 16;
constexpr int kCriteria = 4;

void Fill(std::vector<clearance::SampleRecord>& batch, std::int64_t first) {
  for (std::size_t k = 0; k < batch.size(); ++k) {
    auto& s = batch[k];
    s.index = first + static_cast<std::int64_t>(k);
    s.params.resize(kParams);
    for (int p = 0; p < kParams; ++p)
      s.params[static_cast<std::size_t>(p)] = 1.0 + 1e-3 * static_cast<double>(s.index % 997) + p;
    s.verdicts.resize(kCriteria);
    double worst = 1e300;
    for (int c = 0; c < kCriteria; ++c) {
      const double m = 0.5 - 1e-3 * static_cast<double>((s.index * (c + 7)) % 1009);
      s.verdicts[static_cast<std::size_t>(c)] = {m > 0, m};
      worst = std::min(worst, m);
    }
    s.min_margin = worst;
    s.pass = worst > 0;
  }
}

std::string TempDbPath() {
  const char* base = std::getenv("TMPDIR");
  return std::string(base && *base ? base : "/tmp") + "/bench_db_" + std::to_string(getpid()) +
         ".db";
}

void RemoveDb(const std::string& path) {
  for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(path + suffix);
}

// A stand-in for a cheap model evaluation (MH1000 size: 4 states): eigenvalues of a 4 x 4
// matrix built from the parameters; the stability margin is -max Re(lambda).
double Evaluate(const std::vector<double>& p) {
  Eigen::Matrix4d a;
  a << -0.1 * p[0], 0.2, 0.0, -9.81, -0.01 * p[1], -1.5, 1.0, 0.0, 0.01 * p[2], -8.0 * p[3] / p[4],
      -2.0, 0.0, 0.0, 0.0, 1.0, 0.0;
  Eigen::EigenSolver<Eigen::Matrix4d> es(a, /*computeEigenvectors=*/false);
  return -es.eigenvalues().real().maxCoeff();
}

void EvaluateBatch(std::vector<clearance::SampleRecord>& batch, std::int64_t first) {
  Fill(batch, first);
  for (auto& s : batch) {
    const double m = Evaluate(s.params);
    s.verdicts[0] = {m > 0, m};
    s.min_margin = std::min(s.min_margin, m);
    s.pass = s.min_margin > 0;
  }
}

clearrig::db::SqliteStore* OpenBenchStore(const std::string& path, std::int64_t* stage_id) {
  RemoveDb(path);
  auto* store = new clearrig::db::SqliteStore(path);
  clearance::CampaignRecord c;
  c.name = "bench";
  c.text = "bench";
  c.text_hash = clearance::HashCampaignText(c.text);
  const auto cid = store->BeginCampaign(c);
  clearance::StageRecord st;
  st.campaign_id = cid;
  st.method = clearance::MethodKind::kProbabilistic;
  for (int p = 0; p < kParams; ++p) st.parameter_names.push_back("p" + std::to_string(p));
  for (int k = 0; k < kCriteria; ++k) st.criterion_names.push_back("c" + std::to_string(k));
  *stage_id = store->BeginStage(st);
  return store;
}

// Evaluation stand-in with no store: the reference for what storing costs.
void BM_EvaluateNoStore(benchmark::State& state) {
  std::vector<clearance::SampleRecord> batch(static_cast<std::size_t>(state.range(0)));
  std::int64_t next = 0;
  for (auto _ : state) {
    EvaluateBatch(batch, next);
    next += state.range(0);
    benchmark::DoNotOptimize(batch.data());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0) * kCriteria);
}

// The same evaluations, each batch stored as it is produced.
void BM_EvaluateAndStore(benchmark::State& state) {
  const std::string path = TempDbPath();
  std::int64_t sid = 0;
  {
    std::unique_ptr<clearrig::db::SqliteStore> store(OpenBenchStore(path, &sid));
    std::vector<clearance::SampleRecord> batch(static_cast<std::size_t>(state.range(0)));
    std::int64_t next = 0;
    for (auto _ : state) {
      EvaluateBatch(batch, next);
      next += state.range(0);
      store->WriteSamples(sid, batch);
    }
    state.SetItemsProcessed(state.iterations() * state.range(0) * kCriteria);
  }
  RemoveDb(path);
}

// Read side: the 100 worst of 200 000 stored samples (what GET .../samples?verdict=fail serves).
void BM_ReaderWorstSamples(benchmark::State& state) {
  const std::string path = TempDbPath();
  std::int64_t sid = 0;
  {
    std::unique_ptr<clearrig::db::SqliteStore> store(OpenBenchStore(path, &sid));
    std::vector<clearance::SampleRecord> batch(1000);
    for (std::int64_t next = 0; next < 200000; next += 1000) {
      Fill(batch, next);
      store->WriteSamples(sid, batch);
    }
  }
  {
    clearrig::web::JsonReader reader(path);
    for (auto _ : state) {
      auto page = reader.Samples(1, sid, clearrig::web::VerdictFilter::kFail, state.range(0), 0);
      benchmark::DoNotOptimize(page);
    }
  }
  RemoveDb(path);
}

// Read side: a 10 000-box map of a 3-parameter polynomial stage (what GET .../map serves).
void BM_ReaderMapSlice10000Boxes(benchmark::State& state) {
  const std::string path = TempDbPath();
  RemoveDb(path);
  std::int64_t cid = 0, sid = 0;
  {
    clearrig::db::SqliteStore store(path);
    clearance::CampaignRecord c;
    c.name = "map";
    c.text = "map";
    cid = store.BeginCampaign(c);
    clearance::StageRecord st;
    st.campaign_id = cid;
    st.method = clearance::MethodKind::kPolynomial;
    st.parameter_names = {"x", "y", "z"};
    st.parameter_nominal = {0.5, 0.5, 0.5};
    st.criterion_names = {"d_stability"};
    sid = store.BeginStage(st);
    std::vector<clearance::BoxRecord> boxes;
    for (int i = 0; i < 100; ++i)
      for (int j = 0; j < 100; ++j) {
        clearance::BoxRecord b;
        b.index = i * 100 + j;
        b.lo = {0.01 * i, 0.01 * j, 0.0};
        b.hi = {0.01 * (i + 1), 0.01 * (j + 1), 1.0};
        b.label = (i + j) % 3 == 0 ? clearance::BoxLabel::kNotCleared : clearance::BoxLabel::kCleared;
        b.margin = 0.01 * (i - j);
        b.fit_error = 1e-3;
        b.depth = 7;
        boxes.push_back(b);
      }
    store.WriteBoxes(sid, boxes);
  }
  {
    clearrig::web::JsonReader reader(path);
    for (auto _ : state) {
      auto map = reader.MapSlice(cid, sid, "x", "y", {}, clearrig::web::kMaxLimit, 0);
      benchmark::DoNotOptimize(map);
      if (state.range(0)) benchmark::DoNotOptimize(map->dump());
    }
  }
  RemoveDb(path);
}

// Baseline: the same records built, no store.
void BM_BuildRecordsNoStore(benchmark::State& state) {
  std::vector<clearance::SampleRecord> batch(static_cast<std::size_t>(state.range(0)));
  std::int64_t next = 0;
  for (auto _ : state) {
    Fill(batch, next);
    next += state.range(0);
    benchmark::DoNotOptimize(batch.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * state.range(0) * kCriteria);
}

// Built and stored: one WriteSamples transaction per batch of range(0) samples.
void BM_BuildAndStore(benchmark::State& state) {
  const std::string path = TempDbPath();
  RemoveDb(path);
  {
    clearrig::db::SqliteStore store(path);
    clearance::CampaignRecord c;
    c.name = "bench";
    c.text = "bench";
    c.text_hash = clearance::HashCampaignText(c.text);
    const auto cid = store.BeginCampaign(c);
    clearance::StageRecord st;
    st.campaign_id = cid;
    st.method = clearance::MethodKind::kProbabilistic;
    for (int p = 0; p < kParams; ++p) st.parameter_names.push_back("p" + std::to_string(p));
    for (int k = 0; k < kCriteria; ++k) st.criterion_names.push_back("c" + std::to_string(k));
    const auto sid = store.BeginStage(st);
    std::vector<clearance::SampleRecord> batch(static_cast<std::size_t>(state.range(0)));
    std::int64_t next = 0;
    for (auto _ : state) {
      Fill(batch, next);
      next += state.range(0);
      store.WriteSamples(sid, batch);
    }
    state.SetItemsProcessed(state.iterations() * state.range(0) * kCriteria);
    state.counters["samples_stored"] = static_cast<double>(next);
  }
  state.counters["file_MB"] =
      static_cast<double>(std::filesystem::file_size(path)) / (1024.0 * 1024.0);
  RemoveDb(path);
}


// ---- A real MH1000 grid campaign through the runner ----

// MH1000 with the Table 4 gain K4, all 16 parameters uncertain, a 3-axis grid (the other 13 at
// nominal). Criteria "modal": closed-loop eigenvalues and the S_RGS modal windows (cheap, ~6 us
// per node: the hard case for the store); "demo": those plus S_RPRA bandwidth / phase delay (a
// frequency sweep per node, ~1 ms), the criteria of deploy/campaigns/mh1000-demo.yaml.
std::string Mh1000GridCampaign(bool demo_criteria, int points) {
  std::string text = R"yaml(campaign: bench-mh1000-grid
model: {builtin: mh1000}
scas: K4
parameters: all
criteria:
  - {name: stable, type: d_region, region: [{half_plane: {sigma: 0.0}}]}
  - name: s_rgs
    type: modal
    short_period: {wn: [4, 6], zeta: [0.5, 0.9]}
    phugoid: {wn: [1, 1.5], zeta: [0.1, 0.3]}
)yaml";
  if (demo_criteria) text += "  - {name: s_rpra, type: bandwidth, bandwidth_rad_s: [2.5, 5], phase_delay_s: [0, 0.05]}\n";
  text += "stages:\n  - {name: grid, method: grid, axes: [flight_speed_mps, mass_kg, pitch_inertia_kgm2], points: " +
          std::to_string(points) + ", batch: 2048}\n";
  return text;
}

// "No store": accepts every write and keeps nothing (counts the verdicts it was given).
class DiscardSink final : public clearance::ResultSink {
 public:
  std::int64_t BeginCampaign(const clearance::CampaignRecord&) override { return 1; }
  std::optional<clearance::CampaignRecord> FindCampaign(const std::string&) override { return std::nullopt; }
  void ReopenCampaign(std::int64_t) override {}
  void UpdateProgress(std::int64_t, std::int64_t, std::int64_t) override {}
  void FinishCampaign(std::int64_t, clearance::CampaignStatus) override {}
  std::int64_t BeginStage(const clearance::StageRecord&) override { return ++stages_; }
  std::vector<clearance::StageRecord> Stages(std::int64_t) override { return {}; }
  void FinishStage(std::int64_t, clearance::StageStatus, const std::string&, std::int64_t,
                   const clearance::CriteriaPass&) override {}
  void WriteSamples(std::int64_t, const std::vector<clearance::SampleRecord>& samples) override {
    for (const auto& r : samples) verdicts_ += static_cast<std::int64_t>(r.verdicts.size());
  }
  void WriteBoxes(std::int64_t, const std::vector<clearance::BoxRecord>&) override {}
  void WriteProbabilities(std::int64_t, const std::vector<clearance::ProbabilityRecord>&) override {}
  void WriteMu(std::int64_t, const std::vector<clearance::MuPointRecord>&) override {}
  std::int64_t WriteHilRun(std::int64_t, const clearance::HilRunRecord&) override { return 1; }
  std::vector<std::int64_t> StoredSampleIndices(std::int64_t) override { return {}; }
  std::vector<clearance::ProbabilityRecord> StoredProbabilities(std::int64_t) override { return {}; }
  std::vector<clearance::HilRunRecord> StoredHilRuns(std::int64_t) override { return {}; }
  std::vector<clearance::SampleRecord> WorstSamples(std::int64_t, std::int64_t) override { return {}; }
  /// Verdicts received so far.
  std::int64_t verdicts() const { return verdicts_; }

 private:
  std::int64_t stages_ = 0;
  std::int64_t verdicts_ = 0;
};

// Counts the verdicts stored in the stage's sample chunks (what a reader would find).
std::int64_t StoredVerdicts(const std::string& path) {
  clearrig::web::JsonReader reader(path);
  const auto c = reader.Campaign(1);
  if (!c) return -1;
  std::int64_t n = 0;
  for (const auto& st : (*c)["stages"])
    n += st["counts"]["samples"].get<std::int64_t>() * static_cast<std::int64_t>(st["criteria"].size());
  return n;
}

// range(0): 1 = into the SQLite store (a fresh file per run, opened inside the timed region as
// `clearance run` does), 0 = into DiscardSink. range(1): --jobs. range(2): 0 = "modal" criteria
// on 48^3 nodes, 1 = "demo" criteria on 12^3 nodes. CPU time is the whole process's (workers too).
void BM_Mh1000GridCampaign(benchmark::State& state) {
  const bool store = state.range(0) != 0;
  const int jobs = static_cast<int>(state.range(1));
  const bool demo = state.range(2) != 0;
  const int points = demo ? 12 : 48;
  const std::int64_t expected = static_cast<std::int64_t>(points) * points * points * (demo ? 3 : 2);
  const clearance::CampaignSpec spec = clearance::ParseCampaign(Mh1000GridCampaign(demo, points), "bench-mh1000-grid.yaml");
  const std::vector<clearance::MethodPtr> methods = clearance::BuildMethods(spec);
  clearance::RunOptions opt;
  opt.jobs = jobs;
  const std::string path = TempDbPath();
  std::int64_t verdicts = 0;
  for (auto _ : state) {
    state.PauseTiming();
    RemoveDb(path);
    state.ResumeTiming();
    if (store) {
      clearrig::db::SqliteStore sink(path);
      clearance::RunCampaign(spec, methods, sink, opt);
    } else {
      DiscardSink sink;
      clearance::RunCampaign(spec, methods, sink, opt);
      verdicts = sink.verdicts();
    }
    state.PauseTiming();
    if (store) verdicts = StoredVerdicts(path);
    state.ResumeTiming();
  }
  if (verdicts != expected) state.SkipWithError("unexpected verdict count");
  state.SetItemsProcessed(state.iterations() * verdicts);
  state.counters["verdicts"] = static_cast<double>(verdicts);
  RemoveDb(path);
}

// Keeps the median wall and CPU time of every BM_Mh1000GridCampaign configuration and prints
// the store / no-store ratios after the console output.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const auto& r : runs) {
      const std::string name = r.benchmark_name();
      if (name.rfind("BM_Mh1000GridCampaign", 0) != 0 || r.error_occurred) continue;
      if (r.run_type == Run::RT_Aggregate && r.aggregate_name != "median") continue;
      // Without repetitions there is one plain run; with them, keep the median aggregate.
      const std::string key = name.substr(0, name.find("/process_time"));
      if (r.run_type == Run::RT_Aggregate || !medians_.count(key))
        medians_[key] = {r.GetAdjustedRealTime(), r.GetAdjustedCPUTime()};
    }
    ConsoleReporter::ReportRuns(runs);
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    for (int demo : {0, 1}) {
      for (int jobs : {1, 2}) {
        const std::string tail = "/jobs:" + std::to_string(jobs) + "/criteria:" + std::to_string(demo);
        const auto s = medians_.find("BM_Mh1000GridCampaign/store:1" + tail);
        const auto n = medians_.find("BM_Mh1000GridCampaign/store:0" + tail);
        if (s == medians_.end() || n == medians_.end()) continue;
        std::printf("MH1000 grid, %s criteria, --jobs %d: wall %.0f / %.0f ms = %.3f (store %+.1f%%), "
                    "CPU %.0f / %.0f ms = %.3f (store %+.1f%%)\n",
                    demo ? "demo" : "modal", jobs, s->second.first, n->second.first, s->second.first / n->second.first,
                    100.0 * (s->second.first / n->second.first - 1.0), s->second.second, n->second.second,
                    s->second.second / n->second.second, 100.0 * (s->second.second / n->second.second - 1.0));
      }
    }
  }

 private:
  std::map<std::string, std::pair<double, double>> medians_;  // name -> (wall, CPU) per iteration
};

}  // namespace

BENCHMARK(BM_BuildRecordsNoStore)->Arg(1000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_BuildAndStore)->Arg(1)->Arg(100)->Arg(1000)->Arg(10000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_EvaluateNoStore)->Arg(1000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_EvaluateAndStore)->Arg(1000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ReaderMapSlice10000Boxes)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReaderWorstSamples)->Arg(100)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Mh1000GridCampaign)
    ->ArgNames({"store", "jobs", "criteria"})
    ->ArgsProduct({{0, 1}, {1, 2}, {0, 1}})
    ->MeasureProcessCPUTime()
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

int main(int argc, char** argv) {
  clearance::log::Threshold().store(clearance::log::Level::kWarn);  // no per-stage lines
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
