// A real server on an ephemeral loopback port over a real SQLite file, queried over real HTTP:
// every endpoint's shape and content, authentication, and the read-only contract.

#include <gtest/gtest.h>

#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "db/sqlite_store.h"
#include "tests/web/http_client.h"
#include "tests/web/web_fixture.h"
#include "web/server.h"

namespace clearrig::web {
namespace {

using nlohmann::json;
using testing::DemoIds;
using testing::Get;
using testing::HttpResponse;

class WebApiTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new testing::TempDir();
    path_ = dir_->File("results.db");
    {
      db::SqliteStore store(path_);
      ids_ = testing::FillDemo(store);
    }
    ServerOptions o;
    o.listen = "127.0.0.1:0";
    o.db_path = path_;
    o.threads = 2;
    server_ = new Server(o);
    server_->Start();
  }
  static void TearDownTestSuite() {
    delete server_;
    delete dir_;
  }

  static json GetJson(const std::string& target, int expected_status = 200) {
    const HttpResponse r = Get(server_->port(), target);
    EXPECT_EQ(r.status, expected_status) << target << "\n" << r.body;
    EXPECT_EQ(r.Header("content-type"), "application/json; charset=utf-8") << target;
    return json::parse(r.body);
  }
  static std::string Stage(std::int64_t stage) {
    return "/api/v1/campaigns/" + std::to_string(ids_.campaign) + "/methods/" +
           std::to_string(stage);
  }

  static testing::TempDir* dir_;
  static std::string path_;
  static DemoIds ids_;
  static Server* server_;
};

testing::TempDir* WebApiTest::dir_ = nullptr;
std::string WebApiTest::path_;
DemoIds WebApiTest::ids_;
Server* WebApiTest::server_ = nullptr;

TEST_F(WebApiTest, ReportsTheBoundEphemeralPort) {
  EXPECT_GT(server_->port(), 0);
  EXPECT_EQ(server_->url(), "http://127.0.0.1:" + std::to_string(server_->port()) + "/");
}

TEST_F(WebApiTest, HealthSaysOkWithVersionAndCampaignCount) {
  const json h = GetJson("/api/v1/health");
  EXPECT_EQ(h["status"], "ok");
  EXPECT_EQ(h["campaigns"], 2);
  EXPECT_FALSE(h["version"].get<std::string>().empty());
}

TEST_F(WebApiTest, CampaignListIsNewestFirstAndPaginated) {
  const json all = GetJson("/api/v1/campaigns");
  EXPECT_EQ(all["total"], 2);
  ASSERT_EQ(all["items"].size(), 2u);
  EXPECT_EQ(all["items"][0]["id"], ids_.campaign);
  EXPECT_EQ(all["items"][0]["name"], "demo");
  EXPECT_EQ(all["items"][0]["status"], "running");
  EXPECT_EQ(all["items"][0]["progress"]["done"], 25);
  EXPECT_EQ(all["items"][0]["progress"]["total"], 100);
  EXPECT_EQ(all["items"][0]["stage_count"], 5);
  EXPECT_EQ(all["items"][1]["id"], ids_.older);
  EXPECT_EQ(all["items"][1]["status"], "completed");

  const json page = GetJson("/api/v1/campaigns?limit=1&offset=1");
  EXPECT_EQ(page["limit"], 1);
  EXPECT_EQ(page["offset"], 1);
  EXPECT_EQ(page["total"], 2);
  ASSERT_EQ(page["items"].size(), 1u);
  EXPECT_EQ(page["items"][0]["id"], ids_.older);
  EXPECT_TRUE(GetJson("/api/v1/campaigns?offset=5")["items"].empty());
}

TEST_F(WebApiTest, CampaignHasItsStagesInOrderWithParametersAndCounts) {
  const json c = GetJson("/api/v1/campaigns/" + std::to_string(ids_.campaign));
  EXPECT_EQ(c["name"], "demo");
  EXPECT_EQ(c["seed"], 7);
  ASSERT_EQ(c["stages"].size(), 5u);
  const char* names[] = {"poly", "grid", "prob", "mu", "hil"};
  const char* methods[] = {"polynomial", "grid", "probabilistic", "mu", "hil"};
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(c["stages"][i]["name"], names[i]);
    EXPECT_EQ(c["stages"][i]["method"], methods[i]);
    EXPECT_EQ(c["stages"][i]["status"], "completed");
  }
  const json& poly = c["stages"][0];
  EXPECT_EQ(poly["id"], ids_.poly);
  EXPECT_EQ(poly["counts"]["boxes"], 9);
  EXPECT_EQ(poly["summary"]["cleared_fraction"], 0.5);
  ASSERT_EQ(poly["parameters"].size(), 3u);
  EXPECT_EQ(poly["parameters"][2]["name"], "c");
  EXPECT_EQ(poly["parameters"][2]["lo"], -1.0);
  EXPECT_EQ(c["stages"][1]["counts"]["samples"], 20);
  EXPECT_EQ(c["stages"][4]["counts"]["hil_runs"], 2);
}

TEST_F(WebApiTest, PolynomialMapAtNominalSliceHasTheBoxesContainingIt) {
  const json m = GetJson(Stage(ids_.poly) + "/map?x=a&y=b");
  EXPECT_EQ(m["kind"], "boxes");
  EXPECT_EQ(m["x"]["name"], "a");
  EXPECT_EQ(m["y"]["hi"], 4.0);
  // c = 0 (nominal) lies in boxes 0..6 and the upper half 8 of the split cell.
  ASSERT_EQ(m["items"].size(), 8u);
  for (const auto& box : m["items"]) {
    const int i = box["index"];
    ASSERT_NE(i, 7);
    if (i == 8) {
      EXPECT_EQ(box["label"], "cleared");
      EXPECT_EQ(box["x"], json::array({3.0, 4.0}));
      EXPECT_EQ(box["y"], json::array({2.0, 4.0}));
      continue;
    }
    EXPECT_EQ(box["label"], clearance::ToString(testing::DemoBoxLabel(i)));
    EXPECT_EQ(box["x"], json::array({double(i % 4), double(i % 4) + 1}));
    EXPECT_EQ(box["y"], json::array({2.0 * (i / 4), 2.0 * (i / 4) + 2}));
  }
  EXPECT_EQ(m["counts"]["cleared"], 4);      // boxes 0, 3, 6, 8
  EXPECT_EQ(m["counts"]["not_cleared"], 2);  // boxes 1, 4
  EXPECT_EQ(m["counts"]["undetermined"], 2); // boxes 2, 5
}

TEST_F(WebApiTest, PolynomialMapSliceFollowsTheAtValue) {
  const json m = GetJson(Stage(ids_.poly) + "/map?x=a&y=b&at=c:-0.75");
  ASSERT_EQ(m["items"].size(), 8u);
  bool saw_low = false;
  for (const auto& box : m["items"]) {
    EXPECT_NE(box["index"], 8);
    if (box["index"] == 7) {
      saw_low = true;
      EXPECT_EQ(box["label"], "not_cleared");
    }
  }
  EXPECT_TRUE(saw_low);
  // Percent-encoded colon and swapped axes work too.
  const json swapped = GetJson(Stage(ids_.poly) + "/map?x=b&y=a&at=c%3A-0.75");
  EXPECT_EQ(swapped["x"]["name"], "b");
  EXPECT_EQ(swapped["items"].size(), 8u);
}

TEST_F(WebApiTest, GridMapHasOneCellPerGridPointWithItsVerdict) {
  const json m = GetJson(Stage(ids_.grid) + "/map?x=a&y=b");
  EXPECT_EQ(m["kind"], "cells");
  ASSERT_EQ(m["items"].size(), 20u);
  int cleared = 0;
  for (const auto& cell : m["items"]) {
    const double a = cell["x_value"], b = cell["y_value"];
    EXPECT_EQ(cell["label"], a + b < 4.5 ? "cleared" : "not_cleared") << a << "," << b;
    EXPECT_DOUBLE_EQ(cell["margin"].get<double>(), 4.5 - a - b);
    cleared += cell["label"] == "cleared";
  }
  EXPECT_EQ(cleared, 14);  // a + b <= 4 on the 5 x 4 grid
  EXPECT_EQ(m["counts"]["cleared"], 14);
  const json page = GetJson(Stage(ids_.grid) + "/map?x=a&y=b&limit=5&offset=18");
  EXPECT_EQ(page["items"].size(), 2u);
  EXPECT_EQ(page["total"], 20);
}

TEST_F(WebApiTest, FailingSamplesComeWorstFirst) {
  const json s = GetJson(Stage(ids_.prob) + "/samples?verdict=fail&limit=5");
  EXPECT_EQ(s["verdict"], "fail");
  EXPECT_EQ(s["total"], 20);  // margins 1 - 0.05 i <= 0 for i = 20..39
  ASSERT_EQ(s["items"].size(), 5u);
  EXPECT_EQ(s["items"][0]["index"], 39);
  EXPECT_NEAR(s["items"][0]["min_margin"].get<double>(), -0.95, 1e-12);
  EXPECT_NEAR(s["items"][0]["params"]["a"].get<double>(), 3.9, 1e-12);
  EXPECT_EQ(s["items"][0]["verdicts"][0]["criterion"], "stab");
  for (std::size_t k = 1; k < 5; ++k)
    EXPECT_LE(s["items"][k - 1]["min_margin"].get<double>(),
              s["items"][k]["min_margin"].get<double>());
  EXPECT_EQ(GetJson(Stage(ids_.prob) + "/samples")["verdict"], "fail");
  EXPECT_EQ(GetJson(Stage(ids_.prob) + "/samples?verdict=pass&limit=1000")["total"], 20);
  EXPECT_EQ(GetJson(Stage(ids_.prob) + "/samples?verdict=all&offset=30")["items"].size(), 10u);
}

TEST_F(WebApiTest, ProbabilitiesHaveIntervalsAndADegradationCurve) {
  const json p = GetJson(Stage(ids_.prob) + "/probabilities");
  ASSERT_EQ(p["items"].size(), 3u);
  ASSERT_EQ(p["curves"].size(), 1u);
  const json& pts = p["curves"][0]["points"];
  ASSERT_EQ(pts.size(), 3u);
  EXPECT_EQ(p["curves"][0]["criterion"], "all");
  EXPECT_EQ(pts[0]["rho"], 1.0);
  EXPECT_EQ(pts[2]["rho"], 2.0);
  EXPECT_DOUBLE_EQ(pts[2]["p_hat"].get<double>(), 0.8);
  EXPECT_DOUBLE_EQ(pts[2]["ci_lo"].get<double>(), 0.78);
  EXPECT_EQ(pts[1]["passes"], 950);
}

TEST_F(WebApiTest, MuCurvesAreSortedByFrequencyWithPeaks) {
  const json m = GetJson(Stage(ids_.mu) + "/mu");
  ASSERT_EQ(m["design_points"].size(), 1u);
  const json& dp = m["design_points"][0];
  EXPECT_EQ(dp["name"], "tilt_15/baseline/WP0");
  const json& swc = dp["curves"]["s_wc"];
  ASSERT_EQ(swc["frequency_rad_s"].size(), 20u);
  EXPECT_NEAR(swc["frequency_rad_s"][0].get<double>(), 0.01, 1e-12);
  EXPECT_NEAR(swc["upper"][19].get<double>(), 100.0 / std::sqrt(1.0 + 1e4), 1e-12);
  EXPECT_TRUE(swc["lower"][0].is_null());  // NaN is stored as null
  EXPECT_NEAR(dp["peaks"]["inv_ws"]["upper"].get<double>(), 200.0 / std::sqrt(0.25 + 1e4), 1e-9);
}

TEST_F(WebApiTest, HilRunListAndOneRunWithItsTrace) {
  const json list = GetJson(Stage(ids_.hil) + "/hil-runs");
  ASSERT_EQ(list["items"].size(), 2u);
  EXPECT_EQ(list["items"][0]["id"], ids_.hil_run);
  EXPECT_EQ(list["items"][0]["verdict"], "fail");
  EXPECT_EQ(list["items"][0]["station"], "bench-a");  // the rig station that flew it
  EXPECT_EQ(list["items"][1]["station"], "bench-b");
  const json run = GetJson("/api/v1/hil-runs/" + std::to_string(ids_.hil_run));
  EXPECT_EQ(run["point_label"], "worst:grid#19");
  EXPECT_EQ(run["station"], "bench-a");
  EXPECT_EQ(run["trace"]["channels"], json::array({"theta_rad", "q_rad_s"}));
  ASSERT_EQ(run["trace"]["time_s"].size(), 50u);
  EXPECT_NEAR(run["trace"]["values"]["theta_rad"][49].get<double>(), 0.49, 1e-12);
}

TEST_F(WebApiTest, UnknownIdsAre404WithTheJsonError) {
  const std::string big = "9223372036854775807";  // INT64_MAX: valid, but not stored
  for (const std::string& t :
       {"/api/v1/campaigns/" + big, Stage(999) + "/map?x=a&y=b", Stage(ids_.poly + 100) + "/mu",
        "/api/v1/campaigns/" + std::to_string(ids_.older) + "/methods/" +
            std::to_string(ids_.poly) + "/probabilities",
        "/api/v1/hil-runs/" + big}) {
    const json e = GetJson(t, 404);
    EXPECT_EQ(e["error"]["code"], "not_found") << t;
    EXPECT_FALSE(e["error"]["message"].get<std::string>().empty());
  }
}

TEST_F(WebApiTest, DashboardAndItsAssetsAreServedFromTheBinary) {
  const HttpResponse page = Get(server_->port(), "/");
  EXPECT_EQ(page.status, 200);
  EXPECT_EQ(page.Header("content-type"), "text/html; charset=utf-8");
  EXPECT_NE(page.body.find("app.js"), std::string::npos);
  EXPECT_EQ(Get(server_->port(), "/index.html").body, page.body);
  const HttpResponse js = Get(server_->port(), "/app.js");
  EXPECT_EQ(js.status, 200);
  EXPECT_EQ(js.Header("content-type"), "text/javascript; charset=utf-8");
  EXPECT_EQ(js.Header("x-content-type-options"), "nosniff");
  EXPECT_EQ(Get(server_->port(), "/style.css").status, 200);
  // No CDN or other external reference anywhere in the page.
  EXPECT_EQ(page.body.find("http://"), std::string::npos);
  EXPECT_EQ(page.body.find("https://"), std::string::npos);
  EXPECT_EQ(js.body.find("https://"), std::string::npos);
}

TEST_F(WebApiTest, HeadGetsTheHeadersWithoutABody) {
  const HttpResponse get = Get(server_->port(), "/api/v1/campaigns");
  const HttpResponse head = testing::Request(server_->port(), "HEAD", "/api/v1/campaigns");
  EXPECT_EQ(head.status, 200);
  EXPECT_EQ(head.Header("content-length"), std::to_string(get.body.size()));
  EXPECT_TRUE(head.body.empty());
}

TEST_F(WebApiTest, EveryWritingMethodIs405) {
  for (const char* m : {"POST", "PUT", "DELETE", "PATCH", "OPTIONS"}) {
    const HttpResponse r = testing::SendRaw(
        server_->port(), std::string(m) +
                             " /api/v1/campaigns HTTP/1.1\r\nHost: x\r\nContent-Length: 2\r\n"
                             "Connection: close\r\n\r\n{}");
    EXPECT_EQ(r.status, 405) << m;
    EXPECT_EQ(r.Header("allow"), "GET, HEAD") << m;
    EXPECT_EQ(json::parse(r.body)["error"]["code"], "method_not_allowed") << m;
  }
}

/// Options of a loopback server on port 0 over a fresh demo database `file` in `dir`.
ServerOptions DemoServer(const testing::TempDir& dir, const std::string& file, const std::string& token = "") {
  const std::string path = dir.File(file);
  { db::SqliteStore store(path); testing::FillDemo(store); }
  ServerOptions o;
  o.listen = "127.0.0.1:0";
  o.db_path = path;
  o.token = token;
  return o;
}

TEST(WebServerTest, RefusesANonLoopbackAddressWithoutAToken) {
  ServerOptions o;
  o.listen = "0.0.0.0:0";
  o.db_path = "/nonexistent.db";
  Server s(o);
  try {
    s.Start();
    FAIL() << "started without a token";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("token"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(s.running());
}

TEST(WebServerTest, RejectsMalformedListenAddresses) {
  for (const char* listen : {"8080", "example.com:80", "127.0.0.1:99999", "127.0.0.1:", ":80",
                             "[::1", "127.0.0.1:8x"}) {
    ServerOptions o;
    o.listen = listen;
    o.db_path = "/nonexistent.db";
    Server s(o);
    EXPECT_THROW(s.Start(), std::invalid_argument) << listen;
  }
  EXPECT_TRUE(IsLoopbackHost("127.3.4.5"));
  EXPECT_TRUE(IsLoopbackHost("[::1]"));
  EXPECT_FALSE(IsLoopbackHost("10.0.0.1"));
  EXPECT_FALSE(IsLoopbackHost("128.0.0.1"));
}

TEST(WebServerTest, AMissingDatabaseFailsAtStartNamingTheFile) {
  ServerOptions o;
  o.listen = "127.0.0.1:0";
  o.db_path = "/nonexistent/dir/results.db";
  Server s(o);
  try {
    s.Start();
    FAIL() << "started on a missing database";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/results.db"), std::string::npos)
        << e.what();
  }
}

TEST(WebServerTest, TokenIsRequiredOnEveryRequestWhenSet) {
  testing::TempDir dir;
  ServerOptions o = DemoServer(dir, "t.db", "s3cret-token-value");
  Server s(o);
  s.Start();
  for (const char* t : {"/", "/app.js", "/api/v1/health", "/api/v1/campaigns", "/nope"}) {
    const HttpResponse none = Get(s.port(), t);
    EXPECT_EQ(none.status, 401) << t;
    EXPECT_EQ(json::parse(none.body)["error"]["code"], "unauthorized");
    EXPECT_EQ(none.Header("www-authenticate"), "Bearer realm=\"clearrig\"");
    EXPECT_EQ(Get(s.port(), t, "Authorization: Bearer wrong-token-value\r\n").status, 401) << t;
    EXPECT_EQ(Get(s.port(), t, "Authorization: Bearer s3cret-token-valu\r\n").status, 401) << t;
    EXPECT_EQ(Get(s.port(), t, "Authorization: Basic czNjcmV0\r\n").status, 401) << t;
  }
  EXPECT_EQ(Get(s.port(), "/api/v1/campaigns", "Authorization: Bearer s3cret-token-value\r\n").status,
            200);
  EXPECT_EQ(Get(s.port(), "/", "Authorization: Bearer s3cret-token-value\r\n").status, 200);
  EXPECT_EQ(Get(s.port(), "/nope", "Authorization: Bearer s3cret-token-value\r\n").status, 404);
}

TEST(WebServerTest, ABrowserLogsInOnceWithTheTokenInTheUrlAndThenUsesTheCookie) {
  testing::TempDir dir;
  ServerOptions o = DemoServer(dir, "c.db", "s3cret-token-value");
  Server s(o);
  s.Start();
  // GIVEN the dashboard URL with the token, as a browser opens it
  const HttpResponse login = Get(s.port(), "/?token=s3cret-token-value");
  // THEN a 303 back to the page without the token, with an HttpOnly, SameSite=Strict cookie
  EXPECT_EQ(login.status, 303);
  EXPECT_EQ(login.Header("location"), "/");
  const std::string set_cookie = login.Header("set-cookie");
  EXPECT_EQ(set_cookie.rfind("clearrig_token=s3cret-token-value;", 0), 0u) << set_cookie;
  EXPECT_NE(set_cookie.find("HttpOnly"), std::string::npos) << set_cookie;
  EXPECT_NE(set_cookie.find("SameSite=Strict"), std::string::npos) << set_cookie;
  // AND the page and the API answer with that cookie (among others), and refuse a wrong one
  const std::string jar = "Cookie: theme=dark; clearrig_token=s3cret-token-value\r\n";
  EXPECT_EQ(Get(s.port(), "/", jar).status, 200);
  EXPECT_EQ(Get(s.port(), "/api/v1/campaigns", jar).status, 200);
  EXPECT_EQ(Get(s.port(), "/api/v1/campaigns", "Cookie: clearrig_token=s3cret-token-valu\r\n").status, 401);
  EXPECT_EQ(Get(s.port(), "/api/v1/campaigns", "Cookie: xclearrig_token=s3cret-token-value\r\n").status, 401);
  // AND a wrong token in the URL sets nothing
  const HttpResponse bad = Get(s.port(), "/?token=wrong-token-value");
  EXPECT_EQ(bad.status, 401);
  EXPECT_EQ(bad.Header("set-cookie"), "");
  // AND the API itself never takes the token from the URL (it would end up in logs and history)
  EXPECT_EQ(Get(s.port(), "/api/v1/campaigns?token=s3cret-token-value").status, 401);
}

TEST(WebServerTest, StopIsIdempotentAndTheServerCanRestart) {
  testing::TempDir dir;
  ServerOptions o = DemoServer(dir, "r.db");
  Server s(o);
  s.Start();
  EXPECT_THROW(s.Start(), std::logic_error);
  s.Stop();
  s.Stop();
  EXPECT_FALSE(s.running());
  s.Start();
  EXPECT_EQ(Get(s.port(), "/api/v1/health").status, 200);
}

}  // namespace
}  // namespace clearrig::web
