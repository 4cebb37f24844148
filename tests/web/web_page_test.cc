// The dashboard in headless Chromium against a real server: load the page, let it fetch and draw,
// then check in the dumped DOM that each map drew as many boxes as the API returned, and save a
// screenshot into the build tree (tests/web/dashboard.png).

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>

#include "db/sqlite_store.h"
#include "tests/support/run_shell.h"
#include "tests/web/http_client.h"
#include "tests/web/web_fixture.h"
#include "web/server.h"

namespace clearrig::web {
namespace {

using nlohmann::json;

constexpr const char* kChromium = "/usr/bin/chromium";

using test_support::RunShell;

std::string ChromiumCommand(const std::string& profile) {
  return std::string("timeout 90 ") + kChromium +
         " --headless --no-sandbox --disable-gpu --no-first-run --disable-background-networking"
         " --disable-component-update --disable-sync --disable-extensions"
         " --disable-default-apps --mute-audio --user-data-dir=" + profile;
}

TEST(WebPageTest, DashboardDrawsTheBoxesTheApiReturned) {
  if (!std::filesystem::exists(kChromium)) GTEST_SKIP() << "chromium not installed";
  testing::TempDir dir;
  const std::string path = dir.File("page.db");
  testing::DemoIds ids;
  {
    db::SqliteStore store(path);
    ids = testing::FillDemo(store);
  }
  ServerOptions o;
  o.listen = "127.0.0.1:0";
  o.db_path = path;
  Server server(o);
  server.Start();
  const std::string url = server.url() + "#campaign=" + std::to_string(ids.campaign);

  // What the API returns for the two maps the page draws by default (x, y = first parameters).
  const auto map_count = [&](std::int64_t stage) {
    const auto r = testing::Get(server.port(), "/api/v1/campaigns/" + std::to_string(ids.campaign) +
                                                   "/methods/" + std::to_string(stage) + "/map?x=a&y=b");
    return json::parse(r.body)["items"].size();
  };
  const std::size_t poly_boxes = map_count(ids.poly);
  const std::size_t grid_cells = map_count(ids.grid);
  const std::size_t prob_points = map_count(ids.prob);
  ASSERT_EQ(poly_boxes, 8u);
  ASSERT_EQ(grid_cells, 20u);

  int code = 0;
  const std::string dom =
      RunShell(ChromiumCommand(dir.File("profile")) + " --virtual-time-budget=15000 --dump-dom '" + url +
              "' 2>/dev/null",
          &code);
  ASSERT_EQ(code, 0) << "chromium failed";
  ASSERT_NE(dom.find("data-ready=\"1\""), std::string::npos) << dom.substr(0, 2000);

  // Each map element carries data-stage and data-box-count; compare with the API.
  std::map<std::int64_t, std::size_t> drawn;
  const std::regex map_re("<svg[^>]*class=\"plot map\"[^>]*>");
  for (auto it = std::sregex_iterator(dom.begin(), dom.end(), map_re); it != std::sregex_iterator(); ++it) {
    const std::string tag = it->str();
    std::smatch s, c;
    ASSERT_TRUE(std::regex_search(tag, s, std::regex("data-stage=\"(\\d+)\""))) << tag;
    ASSERT_TRUE(std::regex_search(tag, c, std::regex("data-box-count=\"(\\d+)\""))) << tag;
    drawn[std::stoll(s[1])] = std::stoul(c[1]);
  }
  EXPECT_EQ(drawn[ids.poly], poly_boxes);
  EXPECT_EQ(drawn[ids.grid], grid_cells);
  EXPECT_EQ(drawn[ids.prob], prob_points);
  // The rects are really there: one per drawn box of each kind of label.
  const auto count = [&](const std::string& needle) {
    std::size_t n = 0;
    for (std::size_t p = dom.find(needle); p != std::string::npos; p = dom.find(needle, p + 1)) ++n;
    return n;
  };
  EXPECT_EQ(count("class=\"box undetermined\""), 2u);  // only the polynomial map has them
  EXPECT_EQ(count("class=\"box cleared\"") + count("class=\"box not_cleared\"") +
                count("class=\"box undetermined\""),
            poly_boxes + grid_cells);
  // The other views drew: the degradation curve, the mu curves and the HIL traces (one plot
  // per unit: theta_rad and q_rad_s), and the tables (verdicts, summaries, HIL runs) instead of
  // raw JSON.
  EXPECT_TRUE(std::regex_search(dom, std::regex("class=\"plot prob\"[^>]*data-curve-count=\"1\"")));
  EXPECT_TRUE(std::regex_search(dom, std::regex("class=\"plot mu\"[^>]*data-curve-count=\"2\"")));
  EXPECT_TRUE(std::regex_search(dom, std::regex("class=\"plot trace\"[^>]*data-run=\"" +
                                                std::to_string(ids.hil_run) + "\" data-unit=\"rad\"")));
  EXPECT_TRUE(std::regex_search(dom, std::regex("class=\"plot trace\"[^>]*data-unit=\"rad_s\"")));
  EXPECT_NE(dom.find("<table class=\"verdicts\">"), std::string::npos);
  EXPECT_EQ(count("<table class=\"summary\">"), 5u);
  EXPECT_EQ(dom.find("<pre"), std::string::npos);
  EXPECT_EQ(dom.find("class=\"error\""), std::string::npos) << "a view or request failed";
  EXPECT_NE(dom.find("demo"), std::string::npos);
  // Every map stage has a criterion selector.
  EXPECT_EQ(count("<select class=\"criterion\">"), 3u);
  // The HIL table names the station of each point.
  EXPECT_NE(dom.find("<td>bench-a</td>"), std::string::npos);
  EXPECT_NE(dom.find("<td>bench-b</td>"), std::string::npos);
  // Layout at 1400 x 900: the first map of every mapped stage within two screen heights (1800
  // px) of its stage title (the page measures it after drawing, data-map-offset).
  const std::string laid =
      RunShell(ChromiumCommand(dir.File("profile3")) + " --virtual-time-budget=15000 --window-size=1400,900 --dump-dom '" +
                   url + "' 2>/dev/null",
               &code);
  ASSERT_EQ(code, 0);
  std::size_t measured = 0;
  const std::regex off_re("data-map-offset=\"(-?[0-9.]+)\"");
  for (auto it = std::sregex_iterator(laid.begin(), laid.end(), off_re); it != std::sregex_iterator(); ++it) {
    ++measured;
    EXPECT_LE(std::stod((*it)[1].str()), 1800.0);
    EXPECT_GT(std::stod((*it)[1].str()), 0.0);
  }
  EXPECT_EQ(measured, 3u) << "poly, grid and prob each have a map";

  // Screenshot for a person to look at.
  const char* bin = std::getenv("CLEARRIG_BINARY_DIR");
  const std::string shot = std::string(bin ? bin : ".") + "/tests/web/dashboard.png";
  std::filesystem::create_directories(std::filesystem::path(shot).parent_path());
  std::filesystem::remove(shot);
  RunShell(ChromiumCommand(dir.File("profile2")) + " --virtual-time-budget=15000 --hide-scrollbars"
          " --window-size=1400,3200 --screenshot=" + shot + " '" + url + "' >/dev/null 2>&1",
      &code);
  EXPECT_EQ(code, 0);
  ASSERT_TRUE(std::filesystem::exists(shot));
  EXPECT_GT(std::filesystem::file_size(shot), 10000u);
}

}  // namespace
}  // namespace clearrig::web
