// `clearance run --serve`: the real executable serves the dashboard API on a free loopback port
// while its campaign runs; a real HTTP client sees the campaign running with growing progress,
// then completed; the server keeps serving the final state until SIGINT, then exits 0.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fcntl.h>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>
#include <thread>

#include "tests/cli/cli_test_util.h"
#include "tests/web/http_client.h"

namespace clearance::test {
namespace {

using Clock = std::chrono::steady_clock;
using clearrig::web::testing::Get;
using nlohmann::json;

// Long enough (tens of thousands of QTW step responses) to be watched while it runs.
const char* kCampaign = R"yaml(campaign: serve-live
model: {builtin: qtw}
scas: baseline
parameters:
  - {name: tilt_deg, range: [0, 90], nominal: 15}
  - {name: M_w_scale, range: [0.0, 3.0], nominal: 1.0}
criteria:
  - {name: stable, type: d_region, region: [{half_plane: {sigma: 0.0}}]}
  - {name: step, type: step_response, amplitude_rad: 0.05, duration_s: 20, dt_s: 0.02, overshoot_pct: 60}
stages:
  - {name: nominal, method: nominal}
  - {name: grid, method: grid, axes: [tilt_deg, M_w_scale], points: POINTS, batch: 200}
)yaml";

std::string Slurp(const std::string& path) {
  std::ifstream in(path);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

TEST(RunServe, DashboardApiShowsTheCampaignLiveThenCompleted) {
  TempDir t;
  std::string text = kCampaign;
  text.replace(text.find("POINTS"), 6, "121");  // 14 641 grid nodes
  const std::string file = t.Write("live.yaml", text);
  const std::string db = t.path() + "/live.sqlite";
  const std::string err = t.path() + "/stderr.txt";
  Child child({"run", file, "--db", db, "--quiet", "--jobs", "1", "--serve", "--listen", "127.0.0.1:0"},
              t.path() + "/stdout.txt", err);
  ASSERT_GT(child.pid(), 0);

  // The port the server bound (port 0 = the kernel's choice) from the URL it logs.
  int port = 0;
  const std::regex url(R"(serving http://127\.0\.0\.1:(\d+)/ while the campaign runs)");
  for (auto end = Clock::now() + std::chrono::seconds(30); port == 0 && Clock::now() < end;) {
    std::smatch m;
    const std::string log = Slurp(err);
    if (std::regex_search(log, m, url)) port = std::stoi(m[1].str());
    else std::this_thread::sleep_for(std::chrono::milliseconds(20));
    ASSERT_TRUE(child.Alive()) << Slurp(err);
  }
  ASSERT_GT(port, 0) << Slurp(err);

  const auto health = Get(port, "/api/v1/health");
  ASSERT_EQ(health.status, 200) << health.raw;
  EXPECT_EQ(json::parse(health.body)["status"], "ok") << health.body;

  // Poll the campaign list: running with progress growing, then completed.
  int running_polls = 0;
  std::int64_t last_done = -1, total = 0;
  bool partial_seen = false;
  std::string status;
  for (auto end = Clock::now() + std::chrono::seconds(150); status != "completed" && Clock::now() < end;) {
    const auto r = Get(port, "/api/v1/campaigns");
    ASSERT_EQ(r.status, 200) << r.raw;
    const json list = json::parse(r.body);
    if (!list["items"].empty()) {
      const json& c = list["items"][0];
      ASSERT_EQ(list["items"].size(), 1u);
      EXPECT_EQ(c["name"], "serve-live");
      status = c["status"];
      const std::int64_t done = c["progress"]["done"];
      total = c["progress"]["total"];
      if (status == "running") {
        ++running_polls;
        EXPECT_GE(done, last_done) << "progress went backwards";
        if (done > 0 && done < total) partial_seen = true;
      }
      last_done = done;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  ASSERT_EQ(status, "completed") << Slurp(err);
  EXPECT_GT(running_polls, 0) << "never saw the campaign running";
  EXPECT_TRUE(partial_seen) << "never saw partial progress while running";
  EXPECT_EQ(total, 1 + 121 * 121);
  EXPECT_EQ(last_done, total);

  // The final state stays served (stage summaries included) until SIGINT.
  const auto list = json::parse(Get(port, "/api/v1/campaigns").body);
  const std::int64_t id = list["items"][0]["id"];
  const auto one = Get(port, "/api/v1/campaigns/" + std::to_string(id));
  ASSERT_EQ(one.status, 200);
  const json c = json::parse(one.body);
  ASSERT_EQ(c["stages"].size(), 2u);
  for (const auto& s : c["stages"]) EXPECT_EQ(s["status"], "completed") << s["name"];
  EXPECT_EQ(c["stages"][1]["counts"]["samples"], 121 * 121);
  EXPECT_TRUE(child.Alive());
  EXPECT_EQ(child.Stop(SIGINT, std::chrono::seconds(20)), 0) << Slurp(err);
}

}  // namespace
}  // namespace clearance::test
