// `clearance report` through the real executable (docs/report.md): a grid-only campaign run by
// the CLI, a campaign still running (the web fixture's) and an empty database each give a
// report; headless Chromium renders it as written (no script, nothing fetched) and prints the
// PDF with the pages pdfinfo expects; bad input exits 2 and writes nothing.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

#include "db/sqlite_store.h"
#include "tests/cli/cli_test_util.h"
#include "tests/support/run_shell.h"
#include "tests/web/web_fixture.h"

namespace clearance::test {
namespace {

constexpr const char* kChromium = "/usr/bin/chromium";

const char* kGridOnly = R"yaml(campaign: report-grid
model: {builtin: qtw}
scas: baseline
parameters:
  - {name: tilt_deg, range: [0, 90], nominal: 15}
  - {name: M_w_scale, range: [0.0, 3.0], nominal: 1.0}
criteria:
  - {name: stable, type: d_region, region: [{half_plane: {sigma: 0.0}}]}
  - {name: damped, type: d_region, region: [{sector: {zeta_min: 0.3}}]}
stages:
  - {name: grid, method: grid, axes: [tilt_deg, M_w_scale], points: 12}
)yaml";

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

std::size_t Count(const std::string& text, const std::string& needle) {
  std::size_t n = 0;
  for (std::size_t p = text.find(needle); p != std::string::npos; p = text.find(needle, p + 1)) ++n;
  return n;
}

// What a report must always hold, whatever the database.
void ExpectSelfContained(const std::string& html) {
  EXPECT_EQ(html.rfind("<!doctype html>", 0), 0u);
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_EQ(html.find(" src="), std::string::npos);
  EXPECT_EQ(html.find("<link"), std::string::npos);
  EXPECT_EQ(html.find("href=\"http"), std::string::npos);
  EXPECT_EQ(html.find("url(http"), std::string::npos);
}

TEST(Report, AGridOnlyCampaignGetsAVerdictLineAndAMapPerCriterion) {
  TempDir t;
  const std::string campaign = t.Write("grid.yaml", kGridOnly), db = t.path() + "/grid.db";
  ASSERT_EQ(RunClearance("--log-level warn run " + campaign + " --db " + db + " --quiet", t.path()).exit_code, 0);
  const std::string html = t.path() + "/grid.html";
  const auto r = RunClearance("report " + db + " --out " + html, t.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string doc = Slurp(html);
  ExpectSelfContained(doc);
  // One verdict line per criterion, a map for all criteria and one per criterion.
  const std::size_t v0 = doc.find("<table class=\"verdicts\">");
  ASSERT_NE(v0, std::string::npos);
  const std::string verdicts = doc.substr(v0, doc.find("</table>", v0) - v0);
  EXPECT_EQ(Count(verdicts, "<td>stable</td>"), 1u);
  EXPECT_EQ(Count(verdicts, "<td>damped</td>"), 1u);
  EXPECT_EQ(Count(verdicts, "<tr><td>"), 2u);
  EXPECT_EQ(Count(doc, "class=\"plot map\""), 3u);
  EXPECT_EQ(Count(doc, "data-criterion=\"stable\""), 1u);
  EXPECT_EQ(Count(doc, "data-criterion=\"damped\""), 1u);
  // 12 x 12 nodes drawn on each map.
  EXPECT_EQ(Count(doc, "data-box-count=\"144\""), 3u);
  EXPECT_NE(doc.find("campaign: report-grid"), std::string::npos);  // the text, appendix

  if (!std::filesystem::exists(kChromium)) GTEST_SKIP() << "chromium not installed";
  // Chromium renders the file as written: the same maps, and nothing was fetched.
  int rc = 0;
  const std::string dom = clearrig::test_support::RunShell(std::string("timeout 90 ") + kChromium +
                                    " --headless --no-sandbox --disable-gpu --no-first-run --user-data-dir=" + t.path() +
                                    "/profile --dump-dom 'file://" + html + "' 2>/dev/null",
                                &rc);
  ASSERT_EQ(rc, 0);
  EXPECT_EQ(Count(dom, "class=\"plot map\""), 3u);
  EXPECT_NE(dom.find("<table class=\"verdicts\">"), std::string::npos);
}

TEST(Report, ARunningCampaignAndAnEmptyDatabaseRenderAndThePdfHasPages) {
  TempDir t;
  const std::string db = t.path() + "/demo.db", empty = t.path() + "/empty.db";
  {
    clearrig::db::SqliteStore store(db);
    const auto ids = clearrig::web::testing::FillDemo(store);
    // A sixth stage still running: some samples stored, not finished.
    const std::int64_t running = store.BeginStage(
        clearrig::web::testing::DemoStage(ids.campaign, 5, "grid-running", clearance::MethodKind::kGrid, {"a", "b"}));
    std::vector<clearance::SampleRecord> cells;
    for (int a = 0; a < 3; ++a) {
      clearance::SampleRecord s;
      s.index = a;
      s.params = {double(a), 0.0};
      s.min_margin = 1.0 - a;
      s.pass = s.min_margin > 0;
      s.verdicts = {{s.pass, s.min_margin}};
      cells.push_back(s);
    }
    store.WriteSamples(running, cells);
  }
  { clearrig::db::SqliteStore store(empty); }
  const std::string html = t.path() + "/demo.html";
  const bool pdf = std::filesystem::exists(kChromium) && std::system("command -v pdfinfo >/dev/null") == 0;
  const auto r = RunClearance("report " + db + " --all --out " + html + (pdf ? " --pdf " + t.path() + "/demo.pdf" : ""),
                              t.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string doc = Slurp(html);
  ExpectSelfContained(doc);
  EXPECT_EQ(Count(doc, "<section class=\"campaign\""), 2u);  // "older" (no stages) and "demo"
  EXPECT_NE(doc.find("class=\"warning\""), std::string::npos);  // demo is still running
  // The running stage has no verdict: "incomplete", never cleared or not cleared.
  const std::size_t v0 = doc.find("<table class=\"verdicts\">", doc.find("id=\"campaign-2\""));
  ASSERT_NE(v0, std::string::npos);
  const std::string verdicts = doc.substr(v0, doc.find("</table>", v0) - v0);
  EXPECT_EQ(Count(verdicts, "<span class=\"verdict incomplete\">incomplete</span>"), 1u) << verdicts;
  EXPECT_NE(verdicts.find("grid-running"), std::string::npos);
  EXPECT_NE(doc.find("class=\"plot trace\""), std::string::npos);
  const auto e = RunClearance("report " + empty + " --out " + t.path() + "/empty.html", t.path());
  ASSERT_EQ(e.exit_code, 0) << e.err;
  ExpectSelfContained(Slurp(t.path() + "/empty.html"));
  if (!pdf) GTEST_SKIP() << "chromium or pdfinfo (poppler-utils) not installed";
  int rc = 0;
  const std::string info = clearrig::test_support::RunShell("pdfinfo " + t.path() + "/demo.pdf", &rc);
  ASSERT_EQ(rc, 0) << info;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(info, m, std::regex(R"(Pages:\s+(\d+))"))) << info;
  // The first page (provenance and verdicts), then six stages with maps, curves and traces.
  EXPECT_GE(std::stoi(m[1].str()), 3) << info;
}

TEST(Report, BadInputExitsTwoAndWritesNothing) {
  TempDir t;
  const std::string db = t.path() + "/demo.db";
  {
    clearrig::db::SqliteStore store(db);
    clearrig::web::testing::FillDemo(store);
  }
  const std::string out = t.path() + "/x.html";
  auto r = RunClearance("report " + t.path() + "/missing.db --out " + out, t.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("missing.db"), std::string::npos) << r.err;
  r = RunClearance("report " + db + " --campaign nosuch --out " + out, t.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("nosuch"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("'demo'"), std::string::npos) << r.err;  // names what the file holds
  r = RunClearance("report " + db + " --all --baseline " + db + " --out " + out, t.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_FALSE(std::filesystem::exists(out));
  // By name, the one campaign, against itself as the baseline: the comparison is in it.
  r = RunClearance("report " + db + " --campaign demo --baseline " + db + ":demo --out " + out, t.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(Slurp(out).find("Against the baseline"), std::string::npos);
  EXPECT_NE(Slurp(out).find("no regression"), std::string::npos);
}

}  // namespace
}  // namespace clearance::test
