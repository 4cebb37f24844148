// Stored verdicts per second: building MH1000-shaped sample records (16 parameters, 4 criteria)
// with no store, against building and storing them in batches in a SQLite file (WAL), in the
// same run. items_per_second counts verdicts (samples x criteria).

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>

#include <Eigen/Dense>
#include <benchmark/benchmark.h>

#include "clearance/runner/records.h"
#include "db/queries.h"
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
    clearrig::db::Reader reader(path);
    for (auto _ : state) {
      auto page = reader.Samples(1, sid, clearrig::db::VerdictFilter::kFail, state.range(0), 0);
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
    clearrig::db::Reader reader(path);
    for (auto _ : state) {
      auto map = reader.MapSlice(cid, sid, "x", "y", {}, clearrig::db::kMaxLimit, 0);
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

}  // namespace

BENCHMARK(BM_BuildRecordsNoStore)->Arg(1000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_BuildAndStore)->Arg(1)->Arg(100)->Arg(1000)->Arg(10000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_EvaluateNoStore)->Arg(1000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_EvaluateAndStore)->Arg(1000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ReaderMapSlice10000Boxes)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReaderWorstSamples)->Arg(100)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
