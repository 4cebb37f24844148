// `clearance run` with hil stages, end to end: the CLI starts its own rig-plant and rig-scas,
// flies the points, stores every run; killing rig-scas mid-campaign costs one retried point,
// not the campaign.
#include <gtest/gtest.h>

#include <dirent.h>
#include <signal.h>
#include <sqlite3.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "rig/child_process.h"

using namespace std::chrono_literals;

namespace {

const char* kCampaign = R"(campaign: rig-cli-test
model: {builtin: qtw}
scas: baseline
parameters:
  - {name: tilt_deg, range: [0, 90], nominal: 15}
  - {name: M_w_scale, range: [0.0, 3.0], nominal: 1.0}
criteria:
  - name: pitch_step
    type: step_response
    amplitude_rad: 0.05
    duration_s: 35
    dt_s: 0.02
    overshoot_pct: 95
    settling_time_s: 30
stages:
  - name: fly
    method: hil
    points: named
    named: [{tilt_deg: 5}, {tilt_deg: 10}, {tilt_deg: 15}, {tilt_deg: 20}, {tilt_deg: 25}]
rig:
  plant_rate_hz: 200
  start_s: 0.5
)";

std::string TempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("clearrig-" + std::to_string(::getpid()) + "-" + name)).string();
}

/// Children of `parent` whose command name is `comm`.
std::vector<pid_t> ChildrenNamed(pid_t parent, const std::string& comm) {
  std::vector<pid_t> out;
  DIR* d = ::opendir("/proc");
  if (d == nullptr) return out;
  while (dirent* e = ::readdir(d)) {
    const pid_t pid = static_cast<pid_t>(std::atoi(e->d_name));
    if (pid <= 0) continue;
    std::ifstream in("/proc/" + std::string(e->d_name) + "/stat");
    std::string stat;
    try {  // a process that exits while its stat is read fails the read with ESRCH: skip it
      stat.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    } catch (const std::exception&) {
      continue;
    }
    const auto l = stat.find('('), r = stat.rfind(')');
    if (l == std::string::npos || r == std::string::npos) continue;
    const std::string name = stat.substr(l + 1, r - l - 1);
    int ppid = 0;
    char state = 0;
    if (std::sscanf(stat.c_str() + r + 1, " %c %d", &state, &ppid) != 2) continue;
    if (ppid == parent && name == comm && state != 'Z') out.push_back(pid);
  }
  ::closedir(d);
  return out;
}

struct StoredRun {
  long long point;
  std::string verdict, fault;
};

std::vector<StoredRun> HilRuns(const std::string& db) {
  sqlite3* h = nullptr;
  EXPECT_EQ(sqlite3_open_v2(db.c_str(), &h, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  sqlite3_stmt* s = nullptr;
  EXPECT_EQ(sqlite3_prepare_v2(h, "SELECT point_index, verdict, fault FROM hil_runs ORDER BY point_index", -1, &s, nullptr), SQLITE_OK);
  std::vector<StoredRun> out;
  while (sqlite3_step(s) == SQLITE_ROW)
    out.push_back({sqlite3_column_int64(s, 0), reinterpret_cast<const char*>(sqlite3_column_text(s, 1)),
                   reinterpret_cast<const char*>(sqlite3_column_text(s, 2))});
  sqlite3_finalize(s);
  sqlite3_close(h);
  return out;
}

// Points stored so far while the campaign writes; 0 while the file or its tables do not exist.
std::size_t StoredPoints(const std::string& db) {
  if (!std::filesystem::exists(db)) return 0;
  sqlite3* h = nullptr;
  std::size_t n = 0;
  if (sqlite3_open_v2(db.c_str(), &h, SQLITE_OPEN_READONLY, nullptr) == SQLITE_OK) {
    sqlite3_busy_timeout(h, 1000);
    sqlite3_stmt* s = nullptr;
    if (sqlite3_prepare_v2(h, "SELECT COUNT(*) FROM hil_runs", -1, &s, nullptr) == SQLITE_OK && sqlite3_step(s) == SQLITE_ROW)
      n = static_cast<std::size_t>(sqlite3_column_int64(s, 0));
    sqlite3_finalize(s);
  }
  sqlite3_close(h);
  return n;
}

long long TraceRows(const std::string& db) {
  sqlite3* h = nullptr;
  sqlite3_open_v2(db.c_str(), &h, SQLITE_OPEN_READONLY, nullptr);
  sqlite3_stmt* s = nullptr;
  sqlite3_prepare_v2(h, "SELECT COUNT(*) FROM hil_trace", -1, &s, nullptr);
  const long long n = sqlite3_step(s) == SQLITE_ROW ? sqlite3_column_int64(s, 0) : -1;
  sqlite3_finalize(s);
  sqlite3_close(h);
  return n;
}

TEST(RigCampaignCli, killing_rig_scas_mid_campaign_retries_the_point_and_the_campaign_completes) {
  const std::string yaml = TempPath("kill.yaml"), db = TempPath("kill.db");
  std::ofstream(yaml) << kCampaign;
  std::filesystem::remove(db);
  auto run = clearrig::rig::ChildProcess::Spawn({CLEARANCE_EXE, "run", yaml, "--db", db, "--quiet"});
  // Wait for the CLI's own rig-scas, let the first point or two fly, then kill it.
  std::vector<pid_t> scas;
  for (int i = 0; i < 300 && scas.empty(); ++i) {
    std::this_thread::sleep_for(50ms);
    scas = ChildrenNamed(run.pid(), "rig-scas");
  }
  ASSERT_EQ(scas.size(), 1u) << "clearance run did not start rig-scas";
  // Kill it once the first point is stored (mid-campaign whatever the machine's speed: a fixed
  // 2.5 s once let a fast rig fly all five points first).
  std::size_t stored = 0;
  for (int i = 0; i < 1200 && stored == 0; ++i) {
    std::this_thread::sleep_for(50ms);
    stored = StoredPoints(db);
  }
  ASSERT_GE(stored, 1u) << "no point stored within 60 s";
  ASSERT_LT(stored, 5u) << "every point flew before the kill: the test cannot kill mid-campaign";
  ASSERT_EQ(::kill(scas[0], SIGKILL), 0);
  // The CLI notices the fault and starts a fresh rig-scas.
  bool restarted = false;
  for (int i = 0; i < 900 && !restarted; ++i) {
    std::this_thread::sleep_for(50ms);
    for (pid_t p : ChildrenNamed(run.pid(), "rig-scas")) restarted = restarted || p != scas[0];
  }
  EXPECT_TRUE(restarted) << "no new rig-scas within 45 s of the kill";
  const auto code = run.Wait(180s);
  ASSERT_TRUE(code.has_value()) << "campaign did not finish";
  EXPECT_EQ(*code, 0);
  // Every point stored once, in order, none lost; the killed point was retried on a restarted
  // rig-scas, so no point is left as a rig fault.
  const auto runs = HilRuns(db);
  ASSERT_EQ(runs.size(), 5u);
  for (std::size_t i = 0; i < runs.size(); ++i) {
    EXPECT_EQ(runs[i].point, static_cast<long long>(i));
    EXPECT_NE(runs[i].verdict, "rig_fault") << "point " << i << ": " << runs[i].fault;
  }
  EXPECT_GT(TraceRows(db), 5 * 100);
  // The rig nodes were stopped with the campaign.
  EXPECT_TRUE(ChildrenNamed(run.pid(), "rig-plant").empty());
  std::filesystem::remove(yaml);
  for (const char* ext : {"", "-wal", "-shm"}) std::filesystem::remove(db + ext);
}

TEST(RigCampaignCli, a_bad_rig_section_exits_2_before_anything_is_stored_or_started) {
  const std::string yaml = TempPath("bad.yaml"), db = TempPath("bad.db");
  std::ofstream(yaml) << kCampaign << "  frame_divder: 2\n";
  std::filesystem::remove(db);
  const std::string cmd = std::string(CLEARANCE_EXE) + " run " + yaml + " --db " + db + " --quiet 2>" + yaml + ".err";
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 2);
  std::ifstream in(yaml + ".err");
  const std::string err((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(err.find("bad.yaml:"), std::string::npos) << err;
  EXPECT_NE(err.find("frame_divder"), std::string::npos) << err;
  EXPECT_NE(err.find("frame_divider"), std::string::npos) << "no did-you-mean: " << err;
  EXPECT_FALSE(std::filesystem::exists(db)) << "the database was touched";
  std::filesystem::remove(yaml);
  std::filesystem::remove(yaml + ".err");
}

std::vector<std::vector<double>> HilParams(const std::string& db) {
  sqlite3* h = nullptr;
  sqlite3_open_v2(db.c_str(), &h, SQLITE_OPEN_READONLY, nullptr);
  sqlite3_stmt* s = nullptr;
  sqlite3_prepare_v2(h, "SELECT params FROM hil_runs ORDER BY point_index", -1, &s, nullptr);
  std::vector<std::vector<double>> out;
  while (sqlite3_step(s) == SQLITE_ROW) {
    std::vector<double> v(static_cast<std::size_t>(sqlite3_column_bytes(s, 0)) / sizeof(double));  // little-endian float64 (x86)
    std::memcpy(v.data(), sqlite3_column_blob(s, 0), v.size() * sizeof(double));
    out.push_back(std::move(v));
  }
  sqlite3_finalize(s);
  sqlite3_close(h);
  return out;
}

TEST(RigCampaignCli, random_hil_points_are_reproducible_and_give_a_clopper_pearson_probability) {
  std::string text = kCampaign;
  text.replace(text.find("    points: named"), std::string("    points: named\n    named: [{tilt_deg: 5}, {tilt_deg: 10}, {tilt_deg: 15}, {tilt_deg: 20}, {tilt_deg: 25}]").size(),
               "    points: random\n    count: 3");
  const std::string yaml = TempPath("random.yaml");
  std::ofstream(yaml) << text;
  std::vector<std::vector<double>> params[2];
  for (int k = 0; k < 2; ++k) {
    const std::string db = TempPath("random" + std::to_string(k) + ".db"), out = db + ".json";
    std::filesystem::remove(db);
    const std::string cmd = std::string(CLEARANCE_EXE) + " run " + yaml + " --db " + db + " --quiet --json >" + out;
    ASSERT_EQ(std::system(cmd.c_str()), 0);
    std::ifstream in(out);
    const auto j = nlohmann::json::parse(in);
    const auto& sum = j["stages"].at(0)["summary"];
    ASSERT_EQ(sum["judged"].get<int>() + sum["rig_faults"].get<int>(), 3) << sum.dump();
    const double p = sum["probability"].get<double>(), lo = sum["ci_lo"].get<double>(), hi = sum["ci_hi"].get<double>();
    EXPECT_DOUBLE_EQ(p, sum["passed"].get<double>() / sum["judged"].get<double>());
    EXPECT_LE(lo, p);
    EXPECT_GE(hi, p);
    EXPECT_GT(hi - lo, 0.3);  // three points cannot pin a probability down
    params[k] = HilParams(db);
    ASSERT_EQ(params[k].size(), 3u);
    for (const auto& v : params[k]) {  // drawn inside the campaign's box
      ASSERT_EQ(v.size(), 2u);
      EXPECT_GE(v[0], 0.0);
      EXPECT_LE(v[0], 90.0);
      EXPECT_GE(v[1], 0.0);
      EXPECT_LE(v[1], 3.0);
    }
    for (const char* ext : {"", "-wal", "-shm", ".json"}) std::filesystem::remove(db + ext);
  }
  EXPECT_EQ(params[0], params[1]) << "the same seed must fly the same points";
  EXPECT_NE(params[0][0], params[0][1]);
  std::filesystem::remove(yaml);
}

struct JudgedRun {
  std::string verdict;
  double margin, model_margin;
  int model_pass;
};

std::vector<JudgedRun> Judged(const std::string& db) {
  sqlite3* h = nullptr;
  sqlite3_open_v2(db.c_str(), &h, SQLITE_OPEN_READONLY, nullptr);
  sqlite3_stmt* s = nullptr;
  sqlite3_prepare_v2(h, "SELECT verdict, margin, model_margin, model_pass FROM hil_runs ORDER BY point_index", -1, &s, nullptr);
  std::vector<JudgedRun> out;
  while (sqlite3_step(s) == SQLITE_ROW) {
    out.push_back({reinterpret_cast<const char*>(sqlite3_column_text(s, 0)), sqlite3_column_double(s, 1),
                   sqlite3_column_double(s, 2), sqlite3_column_int(s, 3)});
  }
  sqlite3_finalize(s);
  sqlite3_close(h);
  return out;
}

TEST(RigCampaignCli, a_real_time_hil_stage_flies_at_the_plant_rate_and_agrees_with_lockstep) {
  // GIVEN two points with a 2 s pitch-step criterion, flown once in lockstep and once in real
  // time at 200 Hz (noise-free)
  const std::string base = R"(campaign: rig-rt-test
model: {builtin: qtw}
scas: baseline
parameters:
  - {name: tilt_deg, range: [0, 90], nominal: 15}
criteria:
  - name: pitch_step
    type: step_response
    amplitude_rad: 0.05
    duration_s: 2
    dt_s: 0.02
    overshoot_pct: 95
stages:
  - name: fly
    method: hil
    points: named
    named: [{tilt_deg: 10}, {tilt_deg: 60}]
rig:
  plant_rate_hz: 200
  start_s: 0.5
)";
  std::vector<JudgedRun> runs[2];
  double wall_s[2] = {0, 0};
  const char* modes[2] = {"lockstep", "realtime"};
  for (int k = 0; k < 2; ++k) {
    const std::string yaml = TempPath(std::string("rt-") + modes[k] + ".yaml"), db = TempPath(std::string("rt-") + modes[k] + ".db");
    std::ofstream(yaml) << base << "  step: " << modes[k] << "\n";
    std::filesystem::remove(db);
    const auto t0 = std::chrono::steady_clock::now();
    const std::string cmd = std::string(CLEARANCE_EXE) + " run " + yaml + " --db " + db + " --quiet";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << modes[k];
    wall_s[k] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    runs[k] = Judged(db);
    std::filesystem::remove(yaml);
    for (const char* ext : {"", "-wal", "-shm"}) std::filesystem::remove(db + ext);
  }
  // THEN the real-time stage took real time: 2 points x 2.5 s of flight
  EXPECT_GT(wall_s[1], 2 * 2.5);
  // AND both judged every point, with the same verdicts and nearly the same margins (real time
  // applies the latest answer at the next step instead of the same step: a small extra delay)
  ASSERT_EQ(runs[0].size(), 2u);
  ASSERT_EQ(runs[1].size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_NE(runs[1][i].verdict, "rig_fault") << "point " << i;
    EXPECT_EQ(runs[1][i].verdict, runs[0][i].verdict) << "point " << i;
    EXPECT_NEAR(runs[1][i].margin, runs[0][i].margin, 0.01) << "point " << i;
    EXPECT_EQ(runs[1][i].model_pass, runs[0][i].model_pass);
    std::printf("point %zu: lockstep %s margin %.4f, real time %s margin %.4f, model margin %.4f\n", i,
                runs[0][i].verdict.c_str(), runs[0][i].margin, runs[1][i].verdict.c_str(), runs[1][i].margin,
                runs[0][i].model_margin);
  }
}

}  // namespace
