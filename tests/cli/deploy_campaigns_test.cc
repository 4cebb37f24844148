// Every example campaign in deploy/campaigns/ runs through the real `clearance` executable into
// a fresh SQLite file: exit code 0, the campaign and every one of its stages stored as completed;
// then `clearance report` writes its report (docs/report.md): a section per stage, a verdict line
// per stage and criterion, a map per criterion on grid stages, traces for hil stages; the demo's
// QTW report is also rendered by headless Chromium.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>
#include <thread>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "web/json_reader.h"
#include "tests/cli/cli_test_util.h"

namespace clearance::test {
namespace {

std::size_t Count(const std::string& text, const std::string& needle) {
  std::size_t n = 0;
  for (std::size_t p = text.find(needle); p != std::string::npos; p = text.find(needle, p + 1)) ++n;
  return n;
}

// The report of `db` against what the stored campaign holds.
void CheckReport(const std::string& db, const nlohmann::json& campaign, const std::string& dir, bool in_chromium) {
  const std::string html = dir + "/report.html";
  const CommandResult r = RunClearance("report " + db + " --out " + html, dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream in(html, std::ios::binary);
  const std::string doc((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(doc.find("<script"), std::string::npos);
  EXPECT_EQ(doc.find(" src="), std::string::npos);
  EXPECT_EQ(Count(doc, "<section class=\"stage\""), campaign["stages"].size());
  const std::size_t v0 = doc.find("<table class=\"verdicts\">");
  ASSERT_NE(v0, std::string::npos);
  const std::string verdicts = doc.substr(v0, doc.find("</table>", v0) - v0);
  EXPECT_EQ(Count(verdicts, "verdict incomplete"), 0u);  // every stage completed
  std::size_t maps = 0;
  for (const auto& s : campaign["stages"]) {
    EXPECT_NE(verdicts.find("href=\"#stage-" + std::to_string(s["id"].get<std::int64_t>()) + "\""), std::string::npos)
        << s["name"] << ": no verdict line";
    const std::string section = doc.substr(doc.find("id=\"stage-" + std::to_string(s["id"].get<std::int64_t>()) + "\""));
    const std::string own = section.substr(0, section.find("<section class=\"stage\"", 1));
    if (s["method"] == "grid" && s["parameters"].size() == 1) {
      EXPECT_EQ(Count(own, "class=\"plot margins-1d\""), 1u) << s["name"];
    } else if (s["method"] == "grid") {
      for (const auto& c : s["criteria"]) {
        if (s["criteria"].size() > 1) {
          EXPECT_EQ(Count(own, "data-criterion=\"" + c.get<std::string>() + "\""), 1u) << s["name"] << " " << c;
        }
      }
      EXPECT_EQ(Count(own, "data-criterion=\"all\""), 1u) << s["name"];
    }
    if (s["method"] == "hil") {
      EXPECT_GE(Count(own, "class=\"plot trace\""), 1u) << s["name"];
    }
    maps += Count(own, "class=\"plot map\"");
  }
  if (!in_chromium || !std::filesystem::exists("/usr/bin/chromium")) return;
  // Chromium renders the file as written (nothing to fetch): the same maps in its DOM.
  const std::string dom = dir + "/dom.html";
  const std::string cmd = "timeout 120 /usr/bin/chromium --headless --no-sandbox --disable-gpu --no-first-run --user-data-dir=" +
                          dir + "/profile --dump-dom 'file://" + html + "' > " + dom + " 2>/dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  std::ifstream din(dom, std::ios::binary);
  const std::string rendered((std::istreambuf_iterator<char>(din)), std::istreambuf_iterator<char>());
  EXPECT_EQ(Count(rendered, "class=\"plot map\""), maps);
  EXPECT_NE(rendered.find("<table class=\"verdicts\">"), std::string::npos);
  // The QTW demo has a grid and a polynomial map on the same axes: drawn side by side.
  EXPECT_NE(doc.find("class=\"group side-by-side\""), std::string::npos);

  // The dashboard on the same database: every view answered (no error shown), one map per
  // mapped stage, a criterion selector on each, the HIL traces drawn.
  Child server({"serve", "--db", db, "--listen", "127.0.0.1:0"}, dir + "/serve.out", dir + "/serve.err");
  int port = 0;
  const std::regex url(R"(serving http://127\.0\.0\.1:(\d+)/)");
  for (auto end = std::chrono::steady_clock::now() + std::chrono::seconds(20);
       port == 0 && std::chrono::steady_clock::now() < end && server.Alive();) {
    std::ifstream so(dir + "/serve.out");
    const std::string log((std::istreambuf_iterator<char>(so)), std::istreambuf_iterator<char>());
    std::smatch m;
    if (std::regex_search(log, m, url)) port = std::stoi(m[1].str());
    else std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_GT(port, 0) << "clearance serve did not start";
  const std::string page = dir + "/page.html";
  const std::string load = "timeout 120 /usr/bin/chromium --headless --no-sandbox --disable-gpu --no-first-run --user-data-dir=" +
                           dir + "/profile2 --window-size=1400,900 --virtual-time-budget=20000 --dump-dom 'http://127.0.0.1:" +
                           std::to_string(port) + "/#campaign=" + std::to_string(campaign["id"].get<std::int64_t>()) + "' > " +
                           page + " 2>/dev/null";
  ASSERT_EQ(std::system(load.c_str()), 0) << load;
  std::ifstream pin(page, std::ios::binary);
  const std::string dash((std::istreambuf_iterator<char>(pin)), std::istreambuf_iterator<char>());
  EXPECT_NE(dash.find("data-ready=\"1\""), std::string::npos);
  EXPECT_EQ(dash.find("class=\"error\""), std::string::npos) << "a view failed";
  std::size_t mapped = 0;
  for (const auto& s : campaign["stages"])
    mapped += s["method"] == "grid" || s["method"] == "polynomial" || s["method"] == "nominal";
  EXPECT_EQ(Count(dash, "class=\"plot map\""), mapped);
  EXPECT_EQ(Count(dash, "<select class=\"criterion\">"), mapped);
  EXPECT_GE(Count(dash, "class=\"plot trace"), 1u);
  EXPECT_NE(dash.find("<table class=\"mu-table\""), std::string::npos);
}

std::vector<std::filesystem::path> DeployCampaigns() {
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(std::string(CLEARRIG_SOURCE) + "/deploy/campaigns"))
    if (e.is_regular_file() && e.path().extension() == ".yaml") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

TEST(DeployCampaigns, EveryExampleRunsToCompletion) {
  const auto files = DeployCampaigns();
  // The examples the docs promise (and this test's own subject) are there.
  for (const char* must : {"qtw-grid.yaml", "mh1000-demo.yaml", "user-model-expression.yaml", "user-model-tabulated.yaml"})
    EXPECT_TRUE(std::any_of(files.begin(), files.end(), [&](const auto& f) { return f.filename() == must; })) << must;
  TempDir t;
  for (const auto& file : files) {
    SCOPED_TRACE(file.filename().string());
    const std::string db = t.path() + "/" + file.stem().string() + ".sqlite";
    const auto start = std::chrono::steady_clock::now();
    const CommandResult r = RunClearance("run " + file.string() + " --db " + db + " --quiet --jobs 2", t.path());
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("%-36s exit %d in %6.1f s\n", file.filename().c_str(), r.exit_code, seconds);
    ASSERT_EQ(r.exit_code, 0) << r.err;

    const std::size_t stages_in_file = YAML::LoadFile(file.string())["stages"].size();
    clearrig::web::JsonReader reader(db);
    const auto list = reader.ListCampaigns(10, 0);
    ASSERT_EQ(list["items"].size(), 1u);
    const auto campaign = reader.Campaign(list["items"][0]["id"].get<std::int64_t>());
    ASSERT_TRUE(campaign);
    EXPECT_EQ((*campaign)["status"], "completed");
    ASSERT_EQ((*campaign)["stages"].size(), stages_in_file);
    for (const auto& s : (*campaign)["stages"]) {
      EXPECT_EQ(s["status"], "completed") << s["name"];
      EXPECT_GT(s["evaluation_count"].get<std::int64_t>(), 0) << s["name"];
    }
    const std::string dir = t.path() + "/" + file.stem().string();
    std::filesystem::create_directories(dir);
    CheckReport(db, *campaign, dir, file.filename() == "qtw-demo.yaml");
  }
}

}  // namespace
}  // namespace clearance::test
