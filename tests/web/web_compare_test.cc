// GET /api/v1/compare over a real server and SQLite file: the comparison report of two stored
// campaigns, the same document the comparison library gives for the file, and its 400/404s.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "clearance/campaign/campaign_hash.h"
#include "clearance/compare/compare.h"
#include "db/sqlite_store.h"
#include "tests/web/http_client.h"
#include "tests/web/web_fixture.h"
#include "web/server.h"

namespace clearrig::web {
namespace {

using nlohmann::json;
using testing::Get;

// A 3 x 3 grid over (a, b) in [0, 2]^2, margin 1 everywhere except at the nodes `fail`.
std::int64_t StoreGridRun(db::SqliteStore& store, const std::vector<int>& fail) {
  using namespace clearance;
  CampaignRecord c;
  c.name = "gate";
  c.text = "name: gate\nseed: 1\n";
  c.text_hash = HashCampaignText(c.text);
  const std::int64_t id = store.BeginCampaign(c);
  StageRecord s;
  s.campaign_id = id;
  s.name = "grid";
  s.method = MethodKind::kGrid;
  s.parameter_names = {"a", "b"};
  s.parameter_lo = {0.0, 0.0};
  s.parameter_hi = {2.0, 2.0};
  s.parameter_nominal = {1.0, 1.0};
  s.criterion_names = {"stab"};
  const std::int64_t sid = store.BeginStage(s);
  std::vector<SampleRecord> cells;
  for (int i = 0; i < 9; ++i) {
    SampleRecord r;
    r.index = i;
    r.params = {double(i / 3), double(i % 3)};
    const bool bad = std::find(fail.begin(), fail.end(), i) != fail.end();
    r.min_margin = bad ? -0.25 * (i + 1) : 1.0;
    r.pass = !bad;
    r.verdicts = {{r.pass, r.min_margin}};
    cells.push_back(r);
  }
  store.WriteSamples(sid, cells);
  store.FinishStage(sid, StageStatus::kCompleted, "{}", 9);
  store.FinishCampaign(id, CampaignStatus::kCompleted);
  return id;
}

class WebCompareTest : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = dir_.File("results.db");
    {
      db::SqliteStore store(path_);
      base_ = StoreGridRun(store, {});
      cand_ = StoreGridRun(store, {4, 7});
    }
    ServerOptions o;
    o.listen = "127.0.0.1:0";
    o.db_path = path_;
    server_ = std::make_unique<Server>(o);
    server_->Start();
  }
  testing::HttpResponse Fetch(const std::string& query) {
    return Get(server_->port(), "/api/v1/compare?" + query);
  }

  testing::TempDir dir_;
  std::string path_;
  std::int64_t base_ = 0, cand_ = 0;
  std::unique_ptr<Server> server_;
};

TEST_F(WebCompareTest, ReportNamesTheLostNodesWorstFirst) {
  const auto r = Fetch("base=" + std::to_string(base_) + "&cand=" + std::to_string(cand_));
  ASSERT_EQ(r.status, 200) << r.body;
  const json doc = json::parse(r.body);
  EXPECT_TRUE(doc["comparable"].get<bool>());
  EXPECT_TRUE(doc["regression"].get<bool>());
  const json& crit = doc["stages"][0]["criteria"][0];
  EXPECT_EQ(crit["criterion"], "stab");
  EXPECT_EQ(crit["lost"], 2);
  EXPECT_EQ(crit["baseline"]["cleared"], 9);
  EXPECT_EQ(crit["candidate"]["cleared"], 7);
  // Node 7 (margin -2) is worse than node 4 (margin -1.25): listed first.
  ASSERT_EQ(crit["lost_points"].size(), 2u);
  EXPECT_EQ(crit["lost_points"][0]["index"], 7);
  EXPECT_EQ(crit["lost_points"][0]["params"]["a"], 2.0);
  EXPECT_EQ(crit["lost_points"][0]["params"]["b"], 1.0);
  EXPECT_EQ(crit["lost_points"][1]["index"], 4);
  // The other way round nothing is lost.
  const json back = json::parse(
      Fetch("base=" + std::to_string(cand_) + "&cand=" + std::to_string(base_)).body);
  EXPECT_FALSE(back["regression"].get<bool>());
  EXPECT_EQ(back["stages"][0]["criteria"][0]["gained"], 2);
}

TEST_F(WebCompareTest, SameDocumentAsTheLibraryReadingTheFile) {
  // `clearance compare DB:1 DB:2 --json` prints CompareRuns of the runs LoadRun reads from the
  // file; the server reads them through its own pooled connection.
  const auto r = Fetch("base=" + std::to_string(base_) + "&cand=" + std::to_string(cand_) +
                       "&tolerance_area=0.5&max_listed=1");
  ASSERT_EQ(r.status, 200) << r.body;
  clearance::compare::CompareOptions o;
  o.tolerance_area = 0.5;
  o.max_listed = 1;
  const json lib = clearance::compare::CompareRuns(
      clearance::compare::LoadRun({path_, std::to_string(base_)}),
      clearance::compare::LoadRun({path_, std::to_string(cand_)}), o);
  EXPECT_EQ(json::parse(r.body), lib);
  EXPECT_FALSE(lib["regression"].get<bool>());  // 2 of 9 lost is within 50 %
  EXPECT_EQ(lib["stages"][0]["criteria"][0]["lost_points"].size(), 1u);
}

TEST_F(WebCompareTest, BadOrUnknownIdsAreJsonErrors) {
  const auto unknown = Fetch("base=" + std::to_string(base_) + "&cand=999");
  EXPECT_EQ(unknown.status, 404);
  EXPECT_NE(json::parse(unknown.body)["error"]["message"].get<std::string>().find("campaign 999"),
            std::string::npos)
      << unknown.body;
  for (const std::string q : {"base=1", "base=x&cand=2", "base=1&cand=2&tolerance_area=2",
                              "base=1&cand=2&allow_different=yes", "base=1&cand=2&color=red",
                              "base=-1&cand=2"}) {
    const auto r = Fetch(q);
    EXPECT_EQ(r.status, 400) << q << "\n" << r.body;
    EXPECT_EQ(r.Header("content-type"), "application/json; charset=utf-8") << q;
  }
}

}  // namespace
}  // namespace clearrig::web
