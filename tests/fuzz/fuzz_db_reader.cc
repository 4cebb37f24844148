// libFuzzer harness: the readers of a result database on a damaged file (issue 26, items 1 and
// 4). A good file is built once at start (tests/web/web_fixture.h FillDemo: one stage per
// method, HIL runs with traces); each input damages a copy of it and hands the copy to one of
// the four readers a copied or half-written file meets. docs/ci.md, "Fuzzing".
//
// Input: byte 0 picks the reader, byte 1 holds flags, then edits.
//   reader 0  `clearance serve`: the reader pool (a db::CorruptError on open gives the damaged
//             source, as web/server.cc does) and Api::Handle on every GET route of the good
//             file's campaigns, stages and HIL runs;
//   reader 1  `clearance report`: ReportDocument over every campaign;
//   reader 2  `clearance compare`: compare::LoadRun of each campaign;
//   reader 3  `clearance run --resume`: opening the file with db::SqliteStore.
//   flags bit 0: truncate the copy to the length in the next 4 bytes (little-endian, modulo the
//             file's size); bit 1: drop the last page (a copy cut at a page boundary).
//   edits     records of a 4-byte little-endian offset (modulo the size), a length byte
//             (1 + b % 16) and that many bytes written there (cut at the end of the input).
// Findings, besides crashes and ASan/UBSan reports: Handle throwing, a status outside
// 200/303/304/400/404/500, a 500 or an error without a JSON error.code/error.message; the
// report or compare readers throwing anything but the db layer's errors, an HttpError 500
// (damaged_database, internal) or std::invalid_argument (no such campaign); the store failing
// with anything but a db error, or changing the file when it refused it.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "clearance/compare/stored_run.h"
#include "db/sqlite_store.h"
#include "db/sqlite_util.h"
#include "tests/web/web_fixture.h"
#include "web/api.h"
#include "web/http_error.h"
#include "web/reader_pool.h"
#include "web/report.h"

namespace {

using clearrig::web::HttpError;

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

void Spit(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
}

struct World {
  clearrig::test_support::TempDir dir{"clearrig-fuzz-db"};
  std::string good;                 // the good file's bytes
  std::string path;                 // where each damaged copy is written
  std::vector<std::int64_t> campaigns;
  std::vector<std::string> routes;  // GET paths (query after '?')
  World() {
    const std::string good_path = dir.File("good.db");
    clearrig::web::testing::DemoIds ids;
    {
      clearrig::db::SqliteStore store(good_path);
      ids = clearrig::web::testing::FillDemo(store);
    }
    good = Slurp(good_path);
    path = dir.File("damaged.db");
    campaigns = {ids.campaign, ids.older};
    const std::string c = "/api/v1/campaigns/" + std::to_string(ids.campaign);
    routes = {"/api/v1/health", "/api/v1/campaigns", c, c + "/view",
              "/api/v1/campaigns/" + std::to_string(ids.older),
              "/api/v1/hil-runs/" + std::to_string(ids.hil_run),
              "/api/v1/hil-runs/" + std::to_string(ids.hil_run) + "/view",
              "/api/v1/compare?base=" + std::to_string(ids.older) + "&cand=" + std::to_string(ids.campaign),
              "/api/v1/compare/view?base=" + std::to_string(ids.campaign) + "&cand=" + std::to_string(ids.campaign)};
    for (std::int64_t m : {ids.poly, ids.grid, ids.prob, ids.mu, ids.hil}) {
      const std::string s = c + "/methods/" + std::to_string(m);
      for (const char* tail : {"/map?x=a&y=b", "/map?x=a&y=b&criterion=stable", "/probabilities",
                               "/samples?verdict=all", "/mu", "/hil-runs", "/view", "/mu-view?design_point=s_wc"})
        routes.push_back(s + tail);
    }
  }
};

World& TheWorld() {
  static World* w = new World();  // built once; never destroyed (libFuzzer exits the process)
  return *w;
}

[[noreturn]] void Finding(const std::string& what, const std::string& detail = "") {
  std::fprintf(stderr, "fuzz_db_reader: %s\n  %.2000s\n", what.c_str(), detail.c_str());
  std::abort();
}

// The documented failures of a reader on a damaged file.
bool Documented(const std::exception& e) {
  if (dynamic_cast<const clearrig::db::DbError*>(&e) != nullptr) return true;  // Corrupt/Schema too
  if (dynamic_cast<const std::invalid_argument*>(&e) != nullptr) return true;
  if (const auto* h = dynamic_cast<const HttpError*>(&e)) return h->status() == 500 || h->status() == 404;
  return false;
}

template <class F>
void ExpectDocumented(const char* reader, F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    if (!Documented(e)) Finding(std::string(reader) + ": undocumented exception", e.what());
  } catch (...) {
    Finding(std::string(reader) + ": non-std exception");
  }
}

std::shared_ptr<clearrig::web::DataSource> Open(const std::string& path) {
  try {
    return clearrig::web::MakeReaderPool(path, 1);
  } catch (const clearrig::db::CorruptError& e) {
    return clearrig::web::MakeDamagedSource(e.what());  // what `clearance serve` does
  }
}

void Serve(World& w) {
  std::shared_ptr<clearrig::web::DataSource> data;
  ExpectDocumented("serve (open)", [&] { data = Open(w.path); });
  if (!data) return;  // a file that is no ClearRig database (SchemaError): serve refuses to start
  const clearrig::web::Api api(*data, "", "fuzz");
  for (const std::string& route : w.routes) {
    clearrig::web::Request r;
    r.method = "GET";
    const auto q = route.find('?');
    r.path = route.substr(0, q);
    r.query = q == std::string::npos ? "" : route.substr(q + 1);
    clearrig::web::Response resp;
    try {
      resp = api.Handle(r);
    } catch (const std::exception& e) {
      Finding("Handle threw on " + route, e.what());
    }
    const int s = resp.status;
    if (s != 200 && s != 303 && s != 304 && s != 400 && s != 404 && s != 500)
      Finding("status " + std::to_string(s) + " on " + route, resp.body);
    if (s < 400) continue;
    nlohmann::json j = nlohmann::json::parse(resp.body, nullptr, false);
    if (j.is_discarded() || !j.is_object() || !j.contains("error") || !j["error"].is_object() ||
        !j["error"].contains("code") || !j["error"]["code"].is_string() || !j["error"].contains("message") ||
        !j["error"]["message"].is_string())
      Finding("error " + std::to_string(s) + " without a JSON error.code/error.message on " + route, resp.body);
  }
}

void Report(World& w) {
  ExpectDocumented("report", [&] {
    auto data = clearrig::web::MakeReaderPool(w.path, 1);
    clearrig::web::ReportProvenance p;
    p.database = w.path;
    (void)clearrig::web::ReportDocument(*data, w.campaigns, p, {}, "");
  });
}

void Compare(World& w) {
  for (std::int64_t id : w.campaigns)
    ExpectDocumented("compare", [&] { (void)clearance::compare::LoadRun(clearance::compare::RunRef{w.path, std::to_string(id)}); });
}

void Resume(World& w, const std::string& bytes) {
  try {
    clearrig::db::SqliteStore store(w.path);
  } catch (const clearrig::db::DbError& e) {
    // Refused: the file must be exactly as it was (run --resume leaves a damaged file untouched).
    if (Slurp(w.path) != bytes) Finding("the store changed a file it refused", e.what());
  } catch (const std::exception& e) {
    Finding("store: undocumented exception", e.what());
  }
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  TheWorld();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 2 || size > 4096) return -1;
  World& w = TheWorld();
  std::string bytes = w.good;
  std::size_t pos = 2;
  auto u32 = [&](std::uint32_t& v) {
    if (pos + 4 > size) return false;
    v = static_cast<std::uint32_t>(data[pos]) | static_cast<std::uint32_t>(data[pos + 1]) << 8 |
        static_cast<std::uint32_t>(data[pos + 2]) << 16 | static_cast<std::uint32_t>(data[pos + 3]) << 24;
    pos += 4;
    return true;
  };
  const std::uint8_t flags = data[1];
  std::uint32_t cut = 0;
  if ((flags & 1) != 0 && u32(cut)) bytes.resize(cut % bytes.size());
  if ((flags & 2) != 0 && bytes.size() > 16384) bytes.resize(bytes.size() - 16384);
  std::uint32_t off = 0;
  while (!bytes.empty() && pos < size && u32(off)) {
    if (pos >= size) break;
    const std::size_t len = 1 + data[pos++] % 16;
    for (std::size_t i = 0; i < len && pos < size; ++i) bytes[(off + i) % bytes.size()] = static_cast<char>(data[pos++]);
  }
  for (const char* suffix : {"-wal", "-shm"}) std::remove((w.path + suffix).c_str());
  Spit(w.path, bytes);
  switch (data[0] % 4) {
    case 0: Serve(w); break;
    case 1: Report(w); break;
    case 2: Compare(w); break;
    default: Resume(w, bytes); break;
  }
  return 0;
}
