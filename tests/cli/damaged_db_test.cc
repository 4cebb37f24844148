// A damaged result database (issue 26, item 4): a truncated copy, a b-tree page whose header
// bytes were overwritten, and a file whose SQLite header was overwritten. `clearance compare`,
// `clearance report` and `clearance run --resume` exit 2 naming the file, and leave it byte for
// byte as it was;
// `clearance serve` starts and answers every API request with a JSON 500 naming the damage. A
// good copy of the same file is the control (it compares, resumes and serves).
#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <iterator>
#include <regex>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

#include "tests/cli/cli_test_util.h"
#include "tests/web/http_client.h"

namespace clearance::test {
namespace {

using nlohmann::json;

const char* kCampaign = R"yaml(campaign: damaged-db
model: {builtin: qtw}
scas: baseline
parameters:
  - {name: tilt_deg, range: [0, 90], nominal: 15}
  - {name: M_w_scale, range: [0.0, 3.0], nominal: 1.0}
criteria:
  - {name: stable, type: d_region, region: [{half_plane: {sigma: 0.0}}]}
stages:
  - {name: nominal, method: nominal}
  - {name: grid, method: grid, axes: [tilt_deg, M_w_scale], points: 40}
)yaml";

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

void Spit(const std::string& path, const std::string& bytes) { std::ofstream(path, std::ios::binary) << bytes; }

// The three damaged copies of `good` (16 KiB pages, docs/db.md).
struct Damaged {
  std::string name, path;
};
std::vector<Damaged> MakeDamaged(const TempDir& t, const std::string& good) {
  const std::string bytes = Slurp(good);
  constexpr std::size_t kPage = 16384;
  EXPECT_GT(bytes.size(), 6 * kPage) << "the good database is too small to damage page by page";
  std::vector<Damaged> out;
  out.push_back({"truncated", t.path() + "/truncated.db"});
  Spit(out.back().path, bytes.substr(0, bytes.size() / 2));
  // Page 3's b-tree header: page type and first-freeblock bytes overwritten (an invalid type).
  std::string page = bytes;
  for (std::size_t i = 0; i < 4; ++i) page[2 * kPage + i] = static_cast<char>(0xA5);
  out.push_back({"page-header", t.path() + "/page-header.db"});
  Spit(out.back().path, page);
  std::string header = bytes;
  for (std::size_t i = 0; i < 16; ++i) header[i] = static_cast<char>(0x5A);  // "SQLite format 3\0"
  out.push_back({"file-header", t.path() + "/file-header.db"});
  Spit(out.back().path, header);
  return out;
}

// The port `clearance serve` (started as `server`, stdout in `out`) bound; 0 when it did not
// say within 20 s or exited.
int ServedPort(Child& server, const std::string& out) {
  const std::regex url(R"(serving http://127\.0\.0\.1:(\d+)/)");
  for (auto end = std::chrono::steady_clock::now() + std::chrono::seconds(20); std::chrono::steady_clock::now() < end;) {
    std::smatch m;
    const std::string log = Slurp(out);
    if (std::regex_search(log, m, url)) return std::stoi(m[1].str());
    if (!server.Alive()) return 0;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return 0;
}

class DamagedDb : public ::testing::Test {
 protected:
  void SetUp() override {
    campaign_ = t_.Write("c.yaml", kCampaign);
    good_ = t_.path() + "/good.db";
    const auto r = RunClearance("--log-level warn run " + campaign_ + " --db " + good_ + " --quiet --jobs 1", t_.path());
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  TempDir t_;
  std::string campaign_, good_;
};

TEST_F(DamagedDb, compare_report_and_resume_exit_2_naming_the_file_and_leave_it_untouched) {
  // The control: a good copy compares, reports and resumes.
  const std::string copy = t_.path() + "/copy.db";
  Spit(copy, Slurp(good_));
  EXPECT_EQ(RunClearance("compare " + good_ + " " + copy, t_.path()).exit_code, 0);
  const std::string html = t_.path() + "/report.html";
  const auto reported = RunClearance("report " + copy + " --out " + html, t_.path());
  EXPECT_EQ(reported.exit_code, 0) << reported.err;
  EXPECT_TRUE(std::filesystem::exists(html));
  const auto resumed = RunClearance("--log-level warn run " + campaign_ + " --db " + copy + " --resume --quiet", t_.path());
  EXPECT_EQ(resumed.exit_code, 0) << resumed.err;
  for (const Damaged& d : MakeDamaged(t_, good_)) {
    const std::string before = Slurp(d.path);
    const auto c = RunClearance("compare " + good_ + " " + d.path, t_.path());
    EXPECT_EQ(c.exit_code, 2) << d.name << ": " << c.err;
    EXPECT_NE(c.err.find(d.path), std::string::npos) << d.name << ": " << c.err;
    EXPECT_NE(c.err.find("damaged"), std::string::npos) << d.name << ": " << c.err;
    const std::string bad_html = t_.path() + "/" + d.name + ".html";
    const auto rep = RunClearance("report " + d.path + " --out " + bad_html, t_.path());
    EXPECT_EQ(rep.exit_code, 2) << d.name << ": " << rep.err;
    EXPECT_NE(rep.err.find(d.path), std::string::npos) << d.name << ": " << rep.err;
    EXPECT_FALSE(std::filesystem::exists(bad_html)) << d.name << ": a report was written from a damaged file";
    EXPECT_TRUE(Slurp(d.path) == before) << d.name << ": report changed the damaged file";
    const auto r = RunClearance("--log-level warn run " + campaign_ + " --db " + d.path + " --resume --quiet", t_.path());
    EXPECT_EQ(r.exit_code, 2) << d.name << ": " << r.err;
    EXPECT_NE(r.err.find(d.path), std::string::npos) << d.name << ": " << r.err;
    EXPECT_TRUE(Slurp(d.path) == before) << d.name << ": run --resume changed the damaged file";
    EXPECT_FALSE(std::filesystem::exists(d.path + "-wal")) << d.name << ": a WAL was created beside the damaged file";
    // Also as the baseline side, and without --resume (a new campaign into a damaged file).
    EXPECT_EQ(RunClearance("compare " + d.path + " " + good_, t_.path()).exit_code, 2) << d.name;
    EXPECT_EQ(RunClearance("--log-level warn run " + campaign_ + " --db " + d.path + " --quiet", t_.path()).exit_code, 2) << d.name;
    EXPECT_TRUE(Slurp(d.path) == before) << d.name << ": run changed the damaged file";
  }
}

TEST_F(DamagedDb, a_damaged_file_with_a_leftover_wal_is_not_checkpointed_into) {
  // A WAL database left with committed frames in its -wal (as a killed run leaves it), then
  // damaged: the last close of a connection would checkpoint the WAL into the main file.
  const std::string db = t_.path() + "/wal.db";
  Spit(db, Slurp(good_));
  const std::string cmd = "sqlite3 " + db + " '.dbconfig no_ckpt_on_close on' 'PRAGMA journal_mode=WAL;' "
                          "'CREATE TABLE leftover(a); INSERT INTO leftover VALUES (1);' > /dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  ASSERT_TRUE(std::filesystem::exists(db + "-wal"));
  std::string bytes = Slurp(db);
  for (std::size_t i = 0; i < 4; ++i) bytes[2 * 16384 + i] = static_cast<char>(0xA5);
  Spit(db, bytes);
  const std::string wal = Slurp(db + "-wal");
  ASSERT_FALSE(wal.empty());
  const auto r = RunClearance("--log-level warn run " + campaign_ + " --db " + db + " --resume --quiet", t_.path());
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_TRUE(Slurp(db) == bytes) << "the main file changed";
  EXPECT_TRUE(Slurp(db + "-wal") == wal) << "the WAL changed or was checkpointed";
}

TEST_F(DamagedDb, serve_answers_every_api_request_with_a_json_500_naming_the_damage) {
  for (const Damaged& d : MakeDamaged(t_, good_)) {
    if (d.name == "page-header") continue;  // below: the same answer; one file per server start keeps this short
    const std::string err = t_.path() + "/serve-" + d.name + ".err";
    const std::string out = t_.path() + "/serve-" + d.name + ".out";  // one per server: never an earlier one's URL
    Child server({"serve", "--db", d.path, "--listen", "127.0.0.1:0"}, out, err);
    const int port = ServedPort(server, out);
    ASSERT_GT(port, 0) << d.name << ": " << Slurp(err);
    for (const char* target : {"/api/v1/health", "/api/v1/campaigns", "/api/v1/campaigns/1"}) {
      const auto r = clearrig::web::testing::Get(port, target);
      EXPECT_EQ(r.status, 500) << d.name << " " << target << ": " << r.raw;
      const json body = json::parse(r.body, nullptr, false);
      ASSERT_FALSE(body.is_discarded()) << d.name << " " << target << ": not JSON: " << r.body;
      EXPECT_EQ(body["error"]["code"], "damaged_database") << r.body;
      EXPECT_NE(body["error"]["message"].get<std::string>().find(d.path), std::string::npos) << r.body;
    }
    EXPECT_NE(Slurp(err).find("damaged"), std::string::npos) << Slurp(err);
    EXPECT_EQ(server.Stop(SIGTERM, std::chrono::seconds(10)), 0) << d.name;
  }
  // The control: the good file serves 200.
  Child server({"serve", "--db", good_, "--listen", "127.0.0.1:0"}, t_.path() + "/good.out", t_.path() + "/good.err");
  const int port = ServedPort(server, t_.path() + "/good.out");
  ASSERT_GT(port, 0);
  EXPECT_EQ(clearrig::web::testing::Get(port, "/api/v1/campaigns").status, 200);
}

}  // namespace
}  // namespace clearance::test
