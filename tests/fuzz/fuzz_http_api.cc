// libFuzzer harness: the HTTP API (web/api.h Api::Handle) as a function of method, path, query
// and headers, on a real SQLite file built once at start (tests/web/web_fixture.h FillDemo:
// one stage per method, HIL runs with traces) read through the server's reader pool.
// docs/ci.md, "Fuzzing".
//
// Input: six lines, "METHOD\nPATH\nQUERY\nAUTHORIZATION\nIF-NONE-MATCH\nCOOKIE" (missing lines
// are empty; PATH as CivetWeb hands it over, already percent-decoded). A request with an
// Authorization or Cookie line goes to an Api with the token "fuzztoken", others to one without
// a token. Findings: Handle throwing (it must never throw), a status outside the documented
// set, a 500 (the database is intact, so an internal error is a bug), a JSON response that does
// not parse or an error body without error.code/error.message; and crashes, ASan/UBSan reports.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "db/sqlite_store.h"
#include "tests/web/web_fixture.h"
#include "web/api.h"
#include "web/reader_pool.h"

namespace {

struct World {
  clearrig::test_support::TempDir dir{"clearrig-fuzz-http"};
  std::shared_ptr<clearrig::web::DataSource> data;
  std::unique_ptr<clearrig::web::Api> open_api;
  std::unique_ptr<clearrig::web::Api> token_api;
  World() {
    const std::string path = dir.File("results.db");
    {
      clearrig::db::SqliteStore store(path);
      clearrig::web::testing::FillDemo(store);
    }
    data = clearrig::web::MakeReaderPool(path, 2);
    open_api = std::make_unique<clearrig::web::Api>(*data, "", "fuzz");
    token_api = std::make_unique<clearrig::web::Api>(*data, "fuzztoken", "fuzz");
  }
};

World& TheWorld() {
  static World* w = new World();  // built once; never destroyed (libFuzzer exits the process)
  return *w;
}

// The next line of [pos, end) (without '\n'); advances pos past it.
std::string NextLine(const std::string& s, std::size_t& pos) {
  if (pos >= s.size()) return "";
  std::size_t nl = s.find('\n', pos);
  if (nl == std::string::npos) nl = s.size();
  std::string line = s.substr(pos, nl - pos);
  pos = nl + 1;
  return line;
}

[[noreturn]] void Finding(const std::string& what, const clearrig::web::Request& r,
                          const std::string& body) {
  std::fprintf(stderr, "fuzz_http_api: %s\n  request: %s %s ? %s\n  body: %.2000s\n", what.c_str(),
               r.method.c_str(), r.path.c_str(), r.query.c_str(), body.c_str());
  std::abort();
}

bool DocumentedStatus(int s) {
  // 414: a path over 1024 bytes (web/api.cc).
  return s == 200 || s == 303 || s == 304 || s == 400 || s == 401 || s == 404 || s == 405 ||
         s == 414;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  TheWorld();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 16 * 1024) return -1;  // CivetWeb refuses larger request heads itself
  const std::string in(reinterpret_cast<const char*>(data), size);
  std::size_t pos = 0;
  clearrig::web::Request r;
  r.method = NextLine(in, pos);
  r.path = NextLine(in, pos);
  r.query = NextLine(in, pos);
  r.authorization = NextLine(in, pos);
  r.if_none_match = NextLine(in, pos);
  r.cookie = NextLine(in, pos);
  World& w = TheWorld();
  const clearrig::web::Api& api =
      (r.authorization.empty() && r.cookie.empty()) ? *w.open_api : *w.token_api;
  clearrig::web::Response resp;
  try {
    resp = api.Handle(r);
  } catch (const std::exception& e) {
    Finding(std::string("Handle threw: ") + e.what(), r, "");
  } catch (...) {
    Finding("Handle threw a non-std exception", r, "");
  }
  if (!DocumentedStatus(resp.status)) {
    Finding("status " + std::to_string(resp.status), r, resp.body);
  }
  if (resp.content_type.rfind("application/json", 0) == 0 && !resp.body.empty()) {
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(resp.body);
    } catch (const std::exception& e) {
      Finding(std::string("JSON body does not parse: ") + e.what(), r, resp.body);
    }
    if (resp.status >= 400) {
      if (!j.is_object() || !j.contains("error") || !j["error"].is_object() ||
          !j["error"].contains("code") || !j["error"]["code"].is_string() ||
          !j["error"].contains("message") || !j["error"]["message"].is_string()) {
        Finding("error body without error.code/error.message", r, resp.body);
      }
    }
  }
  return 0;
}
