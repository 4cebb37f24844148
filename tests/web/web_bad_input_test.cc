// Malformed requests, each with its expected status: bad ids, negative and huge limits, unknown
// parameters, injection strings, traversal paths (plain and encoded), oversized requests.

#include <gtest/gtest.h>

#include <chrono>
#include <cstdint>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "db/sqlite_store.h"
#include "tests/web/fake_data_source.h"
#include "tests/web/http_client.h"
#include "tests/web/web_fixture.h"
#include "web/http_error.h"
#include "web/query.h"
#include "web/server.h"

namespace clearrig::web {
namespace {

using nlohmann::json;
using testing::HttpResponse;

struct BadCase {
  std::string target;  // path + query, sent as is
  int status;          // expected HTTP status
  std::string code;    // expected error code ("" = any)
};

class WebBadInputTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new testing::TempDir();
    path_ = dir_->File("bad.db");
    {
      db::SqliteStore store(path_);
      ids_ = testing::FillDemo(store);
    }
    ServerOptions o;
    o.listen = "127.0.0.1:0";
    o.db_path = path_;
    o.threads = 2;
    o.max_request_size = 8192;
    o.request_timeout_ms = 2000;
    server_ = new Server(o);
    server_->Start();
  }
  static void TearDownTestSuite() {
    delete server_;
    delete dir_;
  }
  static int port() { return server_->port(); }

  static testing::TempDir* dir_;
  static std::string path_;
  static testing::DemoIds ids_;
  static Server* server_;
};
testing::TempDir* WebBadInputTest::dir_ = nullptr;
std::string WebBadInputTest::path_;
testing::DemoIds WebBadInputTest::ids_;
Server* WebBadInputTest::server_ = nullptr;

TEST_F(WebBadInputTest, EachMalformedRequestGetsItsStatusAndTheJsonError) {
  const std::string c = "/api/v1/campaigns/" + std::to_string(ids_.campaign);
  const std::string poly = c + "/methods/" + std::to_string(ids_.poly);
  const std::string grid = c + "/methods/" + std::to_string(ids_.grid);
  const std::vector<BadCase> cases = {
      // ids
      {"/api/v1/campaigns/0", 400, "bad_parameter"},
      {"/api/v1/campaigns/-1", 400, "bad_parameter"},
      {"/api/v1/campaigns/01", 400, "bad_parameter"},
      {"/api/v1/campaigns/1.5", 400, "bad_parameter"},
      {"/api/v1/campaigns/abc", 400, "bad_parameter"},
      {"/api/v1/campaigns/0x10", 400, "bad_parameter"},
      {"/api/v1/campaigns/9223372036854775808", 400, "bad_parameter"},  // INT64_MAX + 1
      {"/api/v1/campaigns/99999999999999999999999", 400, "bad_parameter"},
      {"/api/v1/campaigns/1%20", 400, "bad_parameter"},
      {"/api/v1/campaigns/1;DROP%20TABLE%20campaigns", 400, "bad_parameter"},
      {"/api/v1/campaigns/1%27%20OR%20%271%27=%271", 400, "bad_parameter"},
      {"/api/v1/hil-runs/-5", 400, "bad_parameter"},
      {c + "/methods/x/mu", 400, "bad_parameter"},
      // limits and offsets
      {"/api/v1/campaigns?limit=-1", 400, "bad_parameter"},
      {"/api/v1/campaigns?limit=0", 400, "bad_parameter"},
      {"/api/v1/campaigns?limit=501", 400, "bad_parameter"},
      {"/api/v1/campaigns?limit=99999999999999999999", 400, "bad_parameter"},
      {"/api/v1/campaigns?limit=1e3", 400, "bad_parameter"},
      {"/api/v1/campaigns?limit=", 400, "bad_parameter"},
      {"/api/v1/campaigns?offset=-1", 400, "bad_parameter"},
      {"/api/v1/campaigns?limit=5&limit=6", 400, "bad_parameter"},
      {poly + "/map?x=a&y=b&limit=10001", 400, "bad_parameter"},
      {grid + "/samples?limit=1001", 400, "bad_parameter"},
      // unknown parameters
      {"/api/v1/campaigns?sort=name", 400, "unknown_parameter"},
      {"/api/v1/health?x=1", 400, "unknown_parameter"},
      {c + "?verbose", 400, "unknown_parameter"},
      {poly + "/probabilities?limit=5", 400, "unknown_parameter"},
      {grid + "/samples?verdict=fail&order=margin", 400, "unknown_parameter"},
      // names and numbers
      {poly + "/map?x=a", 400, "bad_parameter"},                         // y missing
      {poly + "/map?x=a&y=a", 400, "bad_parameter"},                     // same axis twice
      {poly + "/map?x=a&y=zz", 400, "bad_parameter"},                    // unknown name (db)
      {poly + "/map?x=a%27--&y=b", 400, "bad_parameter"},                // injection in a name
      {poly + "/map?x=a;DROP%20TABLE%20boxes&y=b", 400, "bad_parameter"},
      {poly + "/map?x=a&y=b&at=c", 400, "bad_parameter"},                // no value
      {poly + "/map?x=a&y=b&at=c:nan", 400, "bad_parameter"},
      {poly + "/map?x=a&y=b&at=c:inf", 400, "bad_parameter"},
      {poly + "/map?x=a&y=b&at=c:1e999", 400, "bad_parameter"},
      {poly + "/map?x=a&y=b&at=c:0x1p3", 400, "bad_parameter"},
      {poly + "/map?x=a&y=b&at=c:1&at=c:2", 400, "bad_parameter"},
      {poly + "/map?x=a&y=b&at=a:1", 400, "bad_parameter"},              // at on an axis
      {poly + "/map?x=a&y=b&at=q:1", 400, "bad_parameter"},              // unknown at (db)
      {poly + "/map?x=a&y=b&at=c:1%00", 400, "bad_parameter"},           // NUL byte
      {poly + "/map?x=a&y=b%zz", 400, "bad_parameter"},                  // broken escape
      {poly + "/map?x=a&y=b%4", 400, "bad_parameter"},
      {grid + "/samples?verdict=FAIL", 400, "bad_parameter"},
      {grid + "/samples?verdict=fail%27%20OR%201=1", 400, "bad_parameter"},
      // unknown routes and ids
      {"/api/v1", 404, "not_found"},
      {"/api/v1/", 404, "not_found"},
      {"/api/v2/campaigns", 404, "not_found"},
      {"/api/v1/campaigns/", 404, "not_found"},
      {"/api/v1/campaigns//", 404, "not_found"},
      {c + "/methods", 404, "not_found"},
      {poly + "/boxes", 404, "not_found"},
      {"/api/v1/campaigns/12345", 404, "not_found"},
      {"/api/v1/hil-runs/12345", 404, "not_found"},
      // traversal and files that are not embedded assets
      {"/../../etc/passwd", 400, "bad_path"},
      {"/%2e%2e/%2e%2e/etc/passwd", 400, "bad_path"},
      {"/%2E%2E%2F%2E%2E%2Fetc%2Fpasswd", 400, "bad_path"},
      {"/..%2f..%2fetc%2fpasswd", 400, "bad_path"},
      {"/assets/../../../etc/passwd", 400, "bad_path"},
      {"/./index.html", 400, "bad_path"},
      {"/..%5c..%5cetc%5cpasswd", 400, "bad_path"},
      {"/etc/passwd", 404, "not_found"},
      {"//etc/passwd", 404, "not_found"},
      {"/index.html/", 404, "not_found"},
      {"/web/assets/app.js", 404, "not_found"},
      {"/CMakeLists.txt", 404, "not_found"},
      {"/results.db", 404, "not_found"},
      {"/.git/config", 404, "not_found"},
  };
  for (const BadCase& bc : cases) {
    const HttpResponse r = testing::Get(port(), bc.target);
    EXPECT_EQ(r.status, bc.status) << bc.target << "\n" << r.body;
    if (r.status == 200) continue;
    json body;
    ASSERT_NO_THROW(body = json::parse(r.body)) << bc.target << "\n" << r.raw;
    ASSERT_TRUE(body.contains("error")) << bc.target;
    EXPECT_FALSE(body["error"]["message"].get<std::string>().empty()) << bc.target;
    if (!bc.code.empty()) {
      EXPECT_EQ(body["error"]["code"], bc.code) << bc.target << " " << r.body;
    }
    EXPECT_EQ(r.body.find("root:"), std::string::npos) << bc.target;  // no /etc/passwd content
  }
  // Nothing was harmed: the tables that the injection strings named are still there.
  EXPECT_EQ(testing::Get(port(), poly + "/map?x=a&y=b").status, 200);
  EXPECT_EQ(json::parse(testing::Get(port(), "/api/v1/campaigns").body)["total"], 2);
}

TEST_F(WebBadInputTest, OversizedHeadersAreRefusedWithAJsonError) {
  const std::string big(20000, 'a');
  const HttpResponse r = testing::Get(port(), "/api/v1/health", "X-Big: " + big + "\r\n");
  EXPECT_TRUE(r.status == 413 || r.status == 431 || r.status == 400) << r.raw.substr(0, 300);
  // CivetWeb reports a header block past max_request_size as 413 or as a malformed message
  // (400), depending on where the buffer fills; either way the body is the JSON error.
  const std::string code = json::parse(r.body)["error"]["code"];
  EXPECT_TRUE(code == "request_too_large" || code == "bad_request") << r.body;
  // A huge request line (URI) is refused too, and the server keeps serving.
  const HttpResponse uri = testing::Get(port(), "/api/v1/campaigns?limit=" + std::string(9000, '1'));
  EXPECT_GE(uri.status, 400) << uri.raw.substr(0, 300);
  EXPECT_EQ(testing::Get(port(), "/api/v1/health").status, 200);
}

TEST_F(WebBadInputTest, MalformedRequestLinesDoNotCrashTheServer) {
  for (const std::string& raw :
       {std::string("GARBAGE\r\n\r\n"), std::string("GET\r\n\r\n"),
        std::string("GET / HTTP/9.9\r\n\r\n"), std::string("FOO / HTTP/1.1\r\nHost: x\r\n\r\n"),
        std::string("GET http://example.com/ HTTP/1.1\r\nHost: x\r\n\r\n"),
        std::string("\x01\x02\x03\r\n\r\n", 7)}) {
    const HttpResponse r = testing::SendRaw(port(), raw, 5);
    EXPECT_NE(r.status, 200) << raw;
  }
  EXPECT_EQ(testing::Get(port(), "/api/v1/health").status, 200);
}

TEST_F(WebBadInputTest, ASlowClientIsCutOffByTheRequestTimeout) {
  // Sends half a request line and nothing else: the server must close within the timeout (2 s).
  const auto t0 = std::chrono::steady_clock::now();
  const HttpResponse r = testing::SendRaw(port(), "GET /api/v1/hea", 10);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_NE(r.status, 200);
  EXPECT_LT(s, 8.0);
  EXPECT_EQ(testing::Get(port(), "/api/v1/health").status, 200);
}

TEST(WebInternalErrorTest, ADataSourceFailureIs500WithTheJsonError) {
  ServerOptions o;
  o.listen = "127.0.0.1:0";
  Server s(o, std::make_shared<testing::FakeDataSource>());
  s.Start();
  const HttpResponse r = testing::Get(s.port(), "/api/v1/campaigns/666");
  EXPECT_EQ(r.status, 500);
  EXPECT_EQ(json::parse(r.body)["error"]["code"], "internal");
  const HttpResponse bad = testing::Get(s.port(), "/api/v1/campaigns/1/methods/2/map?x=nope&y=b");
  EXPECT_EQ(bad.status, 400);  // std::invalid_argument from the data source -> 400
}

TEST(WebQueryTest, ParsesDecodesAndRejects) {
  const Query q = Query::Parse("x=a&at=c%3A1.5&at=d:2&flag&&y=b+c");
  EXPECT_EQ(q.Required("x"), "a");
  EXPECT_EQ(q.All("at"), (std::vector<std::string>{"c:1.5", "d:2"}));
  EXPECT_TRUE(q.Has("flag"));
  EXPECT_EQ(q.Required("y"), "b c");
  EXPECT_THROW(q.CheckAllowed({"x", "y", "flag"}, {}), HttpError);
  EXPECT_NO_THROW(q.CheckAllowed({"x", "y", "flag", "at"}, {"at"}));
  EXPECT_THROW(q.CheckAllowed({"x", "y", "flag", "at"}, {}), HttpError);  // at repeated
  EXPECT_THROW(Query::Parse("=1"), HttpError);
  std::string many;
  for (int i = 0; i < 65; ++i) many += "a" + std::to_string(i) + "=1&";
  EXPECT_THROW(Query::Parse(many), HttpError);

  EXPECT_EQ(ParseId("9223372036854775807", "id"), 9223372036854775807LL);
  EXPECT_THROW(ParseId("9223372036854775808", "id"), HttpError);
  EXPECT_THROW(ParseId("+1", "id"), HttpError);
  EXPECT_DOUBLE_EQ(ParseFinite("-1.25e-3", "v"), -1.25e-3);
  EXPECT_THROW(ParseFinite("1e309", "v"), HttpError);
  EXPECT_THROW(ParseFinite("1.0.0", "v"), HttpError);
  EXPECT_THROW(ParseFinite(" 1", "v"), HttpError);
  EXPECT_EQ(ParseName("alpha_2", "n"), "alpha_2");
  EXPECT_THROW(ParseName("alpha-2", "n"), HttpError);
  EXPECT_THROW(ParseName(std::string(129, 'a'), "n"), HttpError);
  try {
    ParseCount("600", 1, 500, "limit");
    FAIL();
  } catch (const HttpError& e) {
    EXPECT_EQ(e.status(), 400);
    EXPECT_NE(std::string(e.what()).find("limit"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("[1, 500]"), std::string::npos);
  }
}

// Found by tests/fuzz/fuzz_query (UBSan: signed overflow in ParseCount): 19 digits can exceed
// int64; such a count is refused whatever the bounds, never wrapped into them.
TEST(WebQueryTest, ACountBeyondTheInt64RangeIsRefusedNotWrapped) {
  constexpr std::int64_t kMin = std::numeric_limits<std::int64_t>::min();
  constexpr std::int64_t kMax = std::numeric_limits<std::int64_t>::max();
  EXPECT_EQ(ParseCount("9223372036854775807", 0, kMax, "n"), kMax);
  for (const char* s : {"9223372036854775808", "9223372038574856707", "9999999999999999999"}) {
    try {
      const std::int64_t v = ParseCount(s, kMin, kMax, "n");
      ADD_FAILURE() << s << " was accepted as " << v;
    } catch (const HttpError& e) {
      EXPECT_EQ(e.status(), 400) << s;
    }
  }
  EXPECT_THROW(ParseCount("9223372038574856707", 0, 10000, "limit"), HttpError);
}

}  // namespace
}  // namespace clearrig::web
