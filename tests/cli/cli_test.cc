// The `clearance` executable as a user runs it: help, version, exit codes, run, resume, bad input.
#include <gtest/gtest.h>
#include <signal.h>
#include <sqlite3.h>

#include <chrono>
#include <fstream>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <thread>

#include "db/sqlite_store.h"
#include "tests/cli/cli_test_util.h"

namespace clearance::test {
namespace {

const char* kCampaign = R"(campaign: cli-grid
model: {builtin: qtw}
scas: baseline
parameters:
  - {name: tilt_deg, range: [0, 90], nominal: 15}
  - {name: M_w_scale, range: [0.0, 3.0], nominal: 1.0}
criteria:
  - {name: stable, type: d_region, region: [{half_plane: {sigma: 0.0}}]}
stages:
  - {name: nominal, method: nominal}
  - {name: grid, method: grid, axes: [tilt_deg, M_w_scale], points: POINTS, batch: 256}
)";

// Sample rows stored for the grid stage (the campaign's second stage, id 2 in a fresh file).
const char* kGridRows = "SELECT coalesce(sum(n), 0) FROM sample_chunks WHERE stage_id = 2";

std::string Campaign(int points) {
  std::string s = kCampaign;
  s.replace(s.find("POINTS"), 6, std::to_string(points));
  return s;
}

// One integer from a read-only query; -1 when the query cannot run (e.g. the writer has not
// created the schema yet).
long long TryCount(const std::string& db, const std::string& sql) {
  sqlite3* h = nullptr;
  if (sqlite3_open_v2(db.c_str(), &h, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
    sqlite3_close(h);
    return -1;
  }
  sqlite3_busy_timeout(h, 5000);
  sqlite3_stmt* st = nullptr;
  if (sqlite3_prepare_v2(h, sql.c_str(), -1, &st, nullptr) != SQLITE_OK) {
    sqlite3_close(h);
    return -1;
  }
  long long n = -1;
  if (sqlite3_step(st) == SQLITE_ROW) n = sqlite3_column_int64(st, 0);
  sqlite3_finalize(st);
  sqlite3_close(h);
  return n;
}

long long Count(const std::string& db, const std::string& sql) {
  const long long n = TryCount(db, sql);
  EXPECT_GE(n, 0) << sql;
  return n;
}

TEST(Cli, HelpAndVersion) {
  TempDir t;
  auto r = RunClearance("--help", t.path());
  EXPECT_EQ(r.exit_code, 0);
  for (const char* sub : {"run", "serve", "demo", "models", "model", "self-check"})
    EXPECT_NE(r.out.find(sub), std::string::npos) << sub;
  r = RunClearance("--version", t.path());
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.out.rfind("clearance ", 0), 0u);
  for (const char* sub : {"run --help", "serve --help", "demo --help", "models --help", "model show --help", "self-check --help"}) {
    r = RunClearance(sub, t.path());
    EXPECT_EQ(r.exit_code, 0) << sub;
    EXPECT_NE(r.out.find("Usage"), std::string::npos) << sub;
  }
}

TEST(Cli, UnknownSubcommandAndBadOptionsExit2) {
  TempDir t;
  auto r = RunClearance("frobnicate", t.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("frobnicate"), std::string::npos) << r.err;
  r = RunClearance("", t.path());
  EXPECT_EQ(r.exit_code, 2);
  r = RunClearance("run --jobs -3 x.yaml", t.path());
  EXPECT_EQ(r.exit_code, 2);
  r = RunClearance("--log-level loud models", t.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--log-level"), std::string::npos);
}

TEST(Cli, BadCampaignExit2WithLocationAndStoreUntouched) {
  TempDir t;
  const std::string db = t.path() + "/r.db";
  const std::string good = t.Write("good.yaml", Campaign(3));
  ASSERT_EQ(RunClearance("run -q --db " + db + " " + good, t.path()).exit_code, 0);
  const long long before = Count(db, "SELECT count(*) FROM campaigns");
  std::string bad = Campaign(3);
  bad.replace(bad.find("points: 3"), 9, "pionts: 3");
  const std::string badf = t.Write("bad.yaml", bad);
  const auto r = RunClearance("run -q --db " + db + " " + badf, t.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(badf + ":11:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("unknown key 'pionts' (did you mean 'points'?)"), std::string::npos) << r.err;
  EXPECT_EQ(Count(db, "SELECT count(*) FROM campaigns"), before);
  const auto missing = RunClearance("run -q --db " + db + " " + t.path() + "/nope.yaml", t.path());
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("nope.yaml"), std::string::npos);
}

TEST(Cli, CheckValidatesCampaignsWithoutRunningThemAndSaysWhatTheyCost) {
  // GIVEN a good campaign (nominal + a 5 x 5 grid) and one with a misspelt key
  TempDir t;
  const std::string good = t.Write("good.yaml", Campaign(5));
  std::string bad = Campaign(5);
  bad.replace(bad.find("points: 5"), 9, "pionts: 5");
  const std::string badf = t.Write("bad.yaml", bad);
  // WHEN both are checked
  const auto r = RunClearance("check " + good + " " + badf, t.path());
  // THEN the run exits 2, the good one is reported with its cost (1 + 25), the bad one located
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.out.find(good + ": ok: campaign 'cli-grid', 2 stages, 26 planned evaluations (nominal 1, grid 25)"),
            std::string::npos) << r.out;
  EXPECT_NE(r.err.find(badf + ":11:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("unknown key 'pionts'"), std::string::npos) << r.err;
  // and nothing was created next to them (no database, no rig)
  EXPECT_FALSE(std::filesystem::exists(t.path() + "/clearance.db"));
  // AND --json gives one report per file
  const auto j = RunClearance("check --json " + good + " " + badf, t.path());
  EXPECT_EQ(j.exit_code, 2);
  const nlohmann::json v = nlohmann::json::parse(j.out);
  ASSERT_EQ(v.size(), 2u);
  EXPECT_TRUE(v[0]["ok"].get<bool>());
  EXPECT_EQ(v[0]["evaluations"], 26);
  EXPECT_EQ(v[0]["stages"][1]["evaluations"], 25);
  EXPECT_FALSE(v[1]["ok"].get<bool>());
  EXPECT_EQ(v[1]["error"]["line"], 11);
  EXPECT_EQ(v[1]["error"]["field"], "stages[1].pionts");
  // AND a good file alone exits 0
  EXPECT_EQ(RunClearance("check " + good, t.path()).exit_code, 0);
}

TEST(Cli, HostileCampaignFilesGetAClearErrorInBoundedTimeAndMemory) {
  TempDir t;
  struct Case { std::string name, text, expect; };
  std::string deep = Campaign(3);  // a 10^10-node grid
  deep.replace(deep.find("points: 3"), 9, "points: 100000");
  // An alias bomb: the parameter list is 10^11 strings if expanded.
  std::string bomb = "campaign: bomb\nmodel: {builtin: qtw}\nscas: baseline\nx-anchors:\n  a0: &a0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int i = 1; i <= 11; ++i) {
    bomb += "  a" + std::to_string(i) + ": &a" + std::to_string(i) + " [";
    for (int k = 0; k < 10; ++k) bomb += (k ? ", *a" : "*a") + std::to_string(i - 1);
    bomb += "]\n";
  }
  bomb += "parameters: *a11\ncriteria:\n  - {name: stable, type: d_region, region: [{half_plane: {sigma: 0.0}}]}\n"
          "stages:\n  - {name: nominal, method: nominal}\n";
  const std::vector<Case> cases = {
      {"grid.yaml", deep, "the grid has more than 1e8 nodes"},
      {"bomb.yaml", bomb, "parameters[0]: expected a map with key 'name'"},
  };
  for (const auto& c : cases) {
    const std::string f = t.Write(c.name, c.text);
    const auto t0 = std::chrono::steady_clock::now();
    const auto r = RunClearance("check " + f, t.path());
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_EQ(r.exit_code, 2) << c.name << ": " << r.err;
    EXPECT_NE(r.err.find(f), std::string::npos) << c.name << ": " << r.err;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << c.name << ": " << r.err;
    EXPECT_LT(s, 5.0) << c.name;  // a bound, not a benchmark: well under a second here
  }
  // A 17 MiB file is refused before it is read.
  const std::string big = t.path() + "/big.yaml";
  {
    std::ofstream o(big);
    o << Campaign(3) << "# ";
    const std::string line(1024, 'x');
    for (int i = 0; i < 17 * 1024; ++i) o << line;
  }
  const auto r = RunClearance("check " + big, t.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(big + ": the campaign file is 17 MiB; the limit is 16 MiB"), std::string::npos) << r.err;
}

TEST(Cli, RunJsonSummary) {
  TempDir t;
  const std::string f = t.Write("c.yaml", Campaign(5));
  const auto r = RunClearance("run -q --json --db " + t.path() + "/r.db " + f, t.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["campaign"], "cli-grid");
  EXPECT_EQ(j["status"], "completed");
  ASSERT_EQ(j["stages"].size(), 2u);
  EXPECT_EQ(j["stages"][1]["method"], "grid");
  EXPECT_EQ(j["stages"][1]["evaluations"], 25);
  EXPECT_EQ(j["stages"][1]["summary"]["evaluated"], 25);
}

// GIVEN a long grid campaign WHEN the process is SIGKILLed mid-run THEN the file is intact,
// rows are whole batches, and --resume completes it with no gaps and no duplicates.
TEST(Cli, ResumeAfterSigkill) {
  TempDir t;
  const int points = 120;  // 14400 nodes
  const std::string f = t.Write("c.yaml", Campaign(points));
  const std::string db = t.path() + "/r.db";
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const std::string exe = ClearanceExe();
    execl(exe.c_str(), exe.c_str(), "run", "-q", "--jobs", "1", "--db", db.c_str(), f.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  // Kill once some (not all) samples are stored.
  long long stored = 0;
  for (int i = 0; i < 1200 && stored < 1000; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(25));
    if (std::filesystem::exists(db)) stored = TryCount(db, kGridRows);
  }
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the run finished before it could be killed; raise `points`";
  const long long total = 1LL * points * points;
  const long long after_kill = Count(db, kGridRows);
  EXPECT_GT(after_kill, 0);
  EXPECT_LT(after_kill, total);
  EXPECT_EQ(after_kill % 256, 0) << "rows are whole batches";
  {
    clearrig::db::SqliteStore store(db);  // opens: the file is not corrupt
    const auto stages = store.Stages(1);
    ASSERT_EQ(stages.size(), 2u);
    EXPECT_EQ(static_cast<long long>(store.StoredSampleIndices(stages[1].id).size()), after_kill);
  }
  const auto r = RunClearance("run -q --resume --jobs 2 --json --db " + db + " " + f, t.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["resumed"].get<bool>());
  EXPECT_EQ(j["campaign_id"], 1);
  EXPECT_EQ(Count(db, "SELECT count(*) FROM campaigns"), 1);
  EXPECT_EQ(Count(db, kGridRows), total) << "no duplicates";
  clearrig::db::SqliteStore store(db);
  const auto idx = store.StoredSampleIndices(store.Stages(1)[1].id);
  ASSERT_EQ(static_cast<long long>(idx.size()), total);
  for (long long k = 0; k < total; ++k) ASSERT_EQ(idx[static_cast<std::size_t>(k)], k) << "gap at " << k;
}

TEST(Cli, ModelsListsBuiltins) {
  TempDir t;
  const auto r = RunClearance("models --json", t.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  std::vector<std::string> names;
  for (const auto& m : j) names.push_back(m["name"]);
  EXPECT_NE(std::find(names.begin(), names.end(), "qtw"), names.end());
  EXPECT_NE(std::find(names.begin(), names.end(), "mh1000"), names.end());
}

}  // namespace
}  // namespace clearance::test
