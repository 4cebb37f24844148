// The renderer (web/render.h) and the views and report (web/report.h) on the web fixture's
// database (a real SQLite file read through the server's reader pool): figures carry what the
// documents hold, verdicts and not-cleared regions match what the fixture's closed forms say,
// and the report is one self-contained document.
#include <gtest/gtest.h>

#include <cmath>
#include <regex>
#include <string>

#include <nlohmann/json.hpp>

#include "db/sqlite_store.h"
#include "tests/web/http_client.h"
#include "tests/web/web_fixture.h"
#include "web/api.h"
#include "web/http_error.h"
#include "web/reader_pool.h"
#include "web/render.h"
#include "web/report.h"

namespace clearrig::web {
namespace {

using nlohmann::json;

std::size_t Count(const std::string& text, const std::string& needle) {
  std::size_t n = 0;
  for (std::size_t p = text.find(needle); p != std::string::npos; p = text.find(needle, p + 1)) ++n;
  return n;
}

TEST(Render, TextFromTheDatabaseIsEscaped) {
  EXPECT_EQ(render::Esc("<a href=\"x\">'&'</a>"), "&lt;a href=&quot;x&quot;&gt;&#39;&amp;&#39;&lt;/a&gt;");
  const std::string t = render::Table({"<h>"}, {{render::Esc("<script>")}}, "c");
  EXPECT_EQ(t.find("<script>"), std::string::npos);
  EXPECT_NE(t.find("&lt;h&gt;"), std::string::npos);
}

TEST(Render, NumbersPrintAsTheDashboardPrintsThem) {
  EXPECT_EQ(render::Fmt(0.5), "0.5");
  EXPECT_EQ(render::Fmt(1.23456), "1.235");
  EXPECT_EQ(render::Fmt(123456.0), "1.23e+05");
  EXPECT_EQ(render::Fmt(0.0001234), "1.23e-04");
  EXPECT_EQ(render::Fmt(0.0), "0");
  EXPECT_EQ(render::Fmt(std::nan("")), "–");
  EXPECT_EQ(render::Fmt(json(nullptr)), "–");
}

TEST(Render, MarginColoursAreRedBelowZeroGreenFromZeroAndDarkerWithTheMargin) {
  const auto rgb = [](const std::string& c) {
    return std::array<int, 3>{std::stoi(c.substr(1, 2), nullptr, 16), std::stoi(c.substr(3, 2), nullptr, 16),
                              std::stoi(c.substr(5, 2), nullptr, 16)};
  };
  const auto neg = rgb(render::MarginColour(-0.5, 1)), pos = rgb(render::MarginColour(0.5, 1));
  EXPECT_GT(neg[0], neg[1]);  // red dominates
  EXPECT_GT(pos[1], pos[0]);  // green dominates
  // Darker (lower sum) as |margin| grows; clipped at the scale.
  const auto sum = [&](double m) {
    const auto c = rgb(render::MarginColour(m, 2));
    return c[0] + c[1] + c[2];
  };
  EXPECT_GT(sum(0.1), sum(1.0));
  EXPECT_GT(sum(-0.1), sum(-1.0));
  EXPECT_EQ(render::MarginColour(-2, 2), render::MarginColour(-7, 2));
}

TEST(Render, AStoredLabelCannotInjectMarkupIntoAMap) {
  const json map = json::parse(R"({"kind":"boxes","total":1,"counts":{},"at":{},
    "x":{"name":"a<b","lo":0,"hi":1},"y":{"name":"b","lo":0,"hi":1},
    "items":[{"index":0,"label":"</title></rect><img src=x onerror=alert(1)>","margin":1,"x":[0,1],"y":[0,1]}]})");
  const std::string svg = render::MapFigure(map, {});
  EXPECT_EQ(svg.find("<img"), std::string::npos);
  EXPECT_EQ(svg.find("a<b"), std::string::npos);
  EXPECT_NE(svg.find("&lt;img src=x"), std::string::npos);
}

TEST(Render, AFailedEvaluationsSentinelMarginDoesNotFlattenTheColourScale) {
  // A NaN margin is stored as -1e300 (model_evaluator.cc): the scale stays that of the others.
  const json map = json::parse(R"({"kind":"cells","total":2,"counts":{},"at":{},"x":{"name":"a","lo":0,"hi":1},
    "y":{"name":"b","lo":0,"hi":1},"items":[
      {"index":0,"label":"not_cleared","margin":-1e300,"x":[0,0.5],"y":[0,1],"x_value":0.25,"y_value":0.5},
      {"index":1,"label":"cleared","margin":0.5,"x":[0.5,1],"y":[0,1],"x_value":0.75,"y_value":0.5}]})");
  const std::string svg = render::MapFigure(map, {});
  EXPECT_NE(svg.find("fill=\"" + render::MarginColour(0.5, 0.5) + "\""), std::string::npos);
  EXPECT_NE(svg.find("fill=\"" + render::MarginColour(-1, 1) + "\""), std::string::npos);  // darkest red
}

TEST(Render, AMapDrawsEveryItemWithItsMarginAndLabel) {
  const json map = json::parse(R"({"kind":"cells","total":3,"counts":{"cleared":2,"not_cleared":1},"at":{},
    "x":{"name":"a","lo":0,"hi":2},"y":{"name":"b","lo":0,"hi":1},
    "items":[{"index":0,"label":"cleared","margin":1.0,"x":[-0.5,0.5],"y":[0,1],"x_value":0,"y_value":0.5},
             {"index":1,"label":"cleared","margin":0.25,"x":[0.5,1.5],"y":[0,1],"x_value":1,"y_value":0.5},
             {"index":2,"label":"not_cleared","margin":-0.5,"x":[1.5,2.5],"y":[0,1],"x_value":2,"y_value":0.5}]})");
  render::MapStyle style;
  style.criterion = "stab";
  style.stage_id = 7;
  const std::string svg = render::MapFigure(map, style);
  EXPECT_EQ(Count(svg, "<rect class=\"box cleared\""), 2u);
  EXPECT_EQ(Count(svg, "<rect class=\"box not_cleared\""), 1u);
  // Colours on the scale of the largest |margin| drawn (1.0).
  EXPECT_NE(svg.find("fill=\"" + render::MarginColour(-0.5, 1.0) + "\""), std::string::npos);
  EXPECT_NE(svg.find("fill=\"" + render::MarginColour(0.25, 1.0) + "\""), std::string::npos);
  EXPECT_NE(svg.find("data-box-count=\"3\""), std::string::npos);
  EXPECT_NE(svg.find("data-criterion=\"stab\""), std::string::npos);
  EXPECT_NE(svg.find("data-stage=\"7\""), std::string::npos);
  EXPECT_NE(svg.find("<title>#2 not_cleared"), std::string::npos);
  // The nominal stage: the same item as a point, not as the box.
  style.nominal_as_point = true;
  const std::string pts = render::MapFigure(map, style);
  EXPECT_EQ(Count(pts, "<rect class=\"box"), 0u);
  EXPECT_EQ(Count(pts, "<circle class=\"pt"), 3u);
}

TEST(Render, ALinePlotLeavesGapsAtMissingValuesAndSkipsNonPositiveOnLogAxes) {
  render::Series s;
  s.label = "c";
  s.x = {1, 2, 3, 4, 5};
  s.y = {1, 2, std::nan(""), 4, 5};
  render::PlotSpec spec;
  const std::string lin = render::LinePlot(spec, {s});
  // Two sub-paths: M..L, then M..L after the gap.
  const std::smatch m = [&] {
    std::smatch r;
    std::regex_search(lin, r, std::regex("<path class=\"curve\"[^>]* d=\"([^\"]*)\""));
    return r;
  }();
  ASSERT_FALSE(m.empty());
  EXPECT_EQ(Count(m[1].str(), "M"), 2u);
  EXPECT_EQ(Count(m[1].str(), "L"), 2u);
  spec.log_y = true;
  s.y = {1, -2, 3, 0, 5};
  const std::string lg = render::LinePlot(spec, {s});
  std::smatch m2;
  ASSERT_TRUE(std::regex_search(lg, m2, std::regex("<path class=\"curve\"[^>]* d=\"([^\"]*)\"")));
  EXPECT_EQ(Count(m2[1].str(), "M"), 3u);  // 1 | 3 | 5
  EXPECT_EQ(Count(m2[1].str(), "L"), 0u);
}

TEST(Render, AHilRunIsDrawnRigAgainstModelWithTheModelAtEachRunsOnset) {
  // Two runs in one trace: the second starts at 10 s; onsets 0.5 s after each run's start.
  json run = json::parse(R"({"id":7,"point_label":"p","verdict":"pass","station":"","fault":"","params":{"a":1},
    "model":{"pass":true,"margin":0.5},"verdicts":[],
    "trace":{"channels":["theta_cmd_rad","theta_rad","d_elv_cmd_pct"],"time_s":[0,5,10,15],
             "values":{"theta_cmd_rad":[0,0.05,0,0.05],"theta_rad":[0,0.04,0,0.04],"d_elv_cmd_pct":[0,10,0,10]}},
    "details":{"start_s":0.5,"trace_from_s":[0,10],
      "runs":[{"manoeuvre":{"kind":"pitch_step"},"verdicts":{"c":{"pass":true,"margin":0.2}},"metrics":{"c":{"overshoot_pct":3}}},
              {"manoeuvre":{"kind":"doublet"},"verdicts":{"c":{"pass":false,"margin":-0.1}}}],
      "model_runs":[{"verdicts":{"c":{"pass":true,"margin":0.3}},
                     "trace":{"command":"theta_cmd","response":"theta","time_s":[0,1,2],"command_values":[0.05,0.05,0.05],"response_values":[0,0.03,0.05],
                              "effectors":{"d_elv":[0,8,9]}}},
                    {"verdicts":{"c":{"pass":true,"margin":0.1}},
                     "trace":{"command":"theta_cmd","response":"theta","time_s":[0,1],"command_values":[0,0],"response_values":[0,0.01]}}],
      "nodes":[{"name":"rig-plant","state":"ready","loops":100,"late_loops":2,"overruns":0,"jitter_p50_ns":1000,"jitter_p99_ns":9000}]}})");
  const std::string v = HilRunView(run);
  EXPECT_NE(v.find("data-unit=\"rig-vs-model\""), std::string::npos);
  EXPECT_NE(v.find("<title>theta_rad (rig)</title>"), std::string::npos);
  EXPECT_NE(v.find("<title>theta (model)</title>"), std::string::npos);
  // The effector: the rig's d_elv_cmd_pct against the model's d_elv (first run only has it).
  EXPECT_NE(v.find("data-unit=\"effectors-rig-vs-model\""), std::string::npos);
  EXPECT_NE(v.find("<title>d_elv_cmd_pct (rig)</title>"), std::string::npos);
  EXPECT_NE(v.find("<title>d_elv (model)</title>"), std::string::npos);
  // One plot per unit besides: rad (2 channels) and pct (1).
  EXPECT_NE(v.find("data-unit=\"rad\""), std::string::npos);
  EXPECT_NE(v.find("data-unit=\"pct\""), std::string::npos);
  // The model curve: two sub-paths (one per run), 3 + 2 points, the gap between them.
  std::smatch m;
  ASSERT_TRUE(std::regex_search(v, m, std::regex("stroke-dasharray=\"5 3\" d=\"([^\"]*)\"")));
  EXPECT_EQ(Count(m[1].str(), "M"), 2u);
  EXPECT_EQ(Count(m[1].str(), "L"), 3u);
  // Criteria per run with the rig's metrics, the model's verdict, and the node statistics.
  EXPECT_NE(v.find("overshoot_pct 3"), std::string::npos);
  EXPECT_NE(v.find("<td>rig-plant</td>"), std::string::npos);
  EXPECT_NE(v.find("<td>9000</td>"), std::string::npos);
  // The same run without details or trace still renders.
  EXPECT_NE(HilRunView(json::parse(R"({"id":8,"model":{}})")).find("HIL run 8"), std::string::npos);
}

class ReportViews : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = dir_.File("views.db");
    {
      db::SqliteStore store(path_);
      ids_ = testing::FillDemo(store);
    }
    data_ = MakeReaderPool(path_, 2);
    campaign_ = *data_->Campaign(ids_.campaign);
  }
  const json& Stage(std::int64_t id) const {
    for (const json& s : campaign_["stages"])
      if (s["id"] == id) return s;
    throw std::runtime_error("no stage");
  }
  testing::TempDir dir_;
  std::string path_;
  testing::DemoIds ids_;
  std::shared_ptr<DataSource> data_;
  json campaign_;
};

TEST_F(ReportViews, AStageWithoutEvidenceIsUndeterminedAndPartialPolynomialClearanceIsNotCleared) {
  // The fixture's polynomial summary says only cleared_fraction 0.5: not all cleared, nothing
  // said about the rest -> undetermined, never cleared.
  const auto poly = StageVerdicts(*data_, campaign_, Stage(ids_.poly));
  ASSERT_EQ(poly.size(), 1u);
  EXPECT_EQ(poly[0].status, "undetermined");
  // A completed grid stage that stored no node: no evidence, no verdict either way.
  const std::string path = dir_.File("empty-stage.db");
  std::int64_t cid = 0, sid = 0;
  {
    db::SqliteStore store(path);
    clearance::CampaignRecord c;
    c.name = "empty";
    c.text = "name: empty\n";
    c.text_hash = clearance::HashCampaignText(c.text);
    cid = store.BeginCampaign(c);
    sid = store.BeginStage(testing::DemoStage(cid, 0, "grid", clearance::MethodKind::kGrid, {"a", "b"}));
    store.FinishStage(sid, clearance::StageStatus::kCompleted, "{}", 0);
    store.FinishCampaign(cid, clearance::CampaignStatus::kCompleted);
  }
  auto data = MakeReaderPool(path, 1);
  const json campaign = *data->Campaign(cid);
  const auto lines = StageVerdicts(*data, campaign, campaign["stages"][0]);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0].status, "undetermined");
}

TEST_F(ReportViews, TheMuStudyIsTabulatedAsSeed002Table14) {
  // Two weight sets, two schedules, two design points: a table per weight set, a row per design
  // point, J_RS / J_NP / J_RP [lower] per schedule, exact-l figures in parentheses; peaks >= 1 marked.
  json points = json::array();
  for (const char* w : {"WP0", "WP1"})
    for (const char* sched : {"A", "B"})
      for (const char* pt : {"70", "CLEAN"}) {
        const double base = (w[2] == '1' ? 0.5 : 0.0) + (sched[0] == 'B' ? 0.25 : 0.0) + (pt[0] == '7' ? 0.1 : 0.0);
        points.push_back({{"point", pt}, {"schedule", sched}, {"weights", w}, {"j_rs", 0.5 + base}, {"j_np", 0.3 + base},
                          {"j_rp", 0.8 + base}, {"j_rp_lower", 0.79 + base}, {"nominally_stable", true}});
        if (sched[0] == 'A') {  // B: a stage stored before issue 16
          points.back()["j_rs_exact_l"] = 0.45 + base;
          points.back()["j_rp_certified"] = 0.8005 + base;
        }
      }
  const json stage = {{"id", 99}, {"index", 0}, {"name", "robustness"}, {"method", "mu"}, {"status", "completed"},
                      {"parameters", json::array()}, {"criteria", {"j_rs", "j_np", "j_rp"}}, {"settings", json::object()},
                      {"counts", {{"samples", 0}, {"boxes", 0}, {"probabilities", 0}, {"mu_points", 0}, {"hil_runs", 0},
                                  {"failing_samples", 0}}},
                      {"summary", {{"points", points}}}};
  const std::string v = StageView(*data_, campaign_, stage, {});
  EXPECT_EQ(Count(v, "<table class=\"mu-table\""), 2u);
  EXPECT_NE(v.find("data-weights=\"WP1\""), std::string::npos);
  EXPECT_EQ(Count(v, "<th colspan=\"3\">A</th>"), 2u);
  EXPECT_EQ(Count(v, "<th>J_RP [lower, certified] <span class=\"muted\">(exact l)</span></th>"), 4u);
  // The exact-l J_RS beside the fitted one where stored (4 schedule-A cells), nothing elsewhere.
  EXPECT_EQ(Count(v, "class=\"muted exact-l\""), 4u);
  // The J_RP certificate beside the lower bound where stored: WP0 / A / CLEAN 0.8005.
  EXPECT_EQ(Count(v, ", ≤ "), 4u);
  EXPECT_NE(v.find("[0.79, ≤ 0.8005]"), std::string::npos);
  // WP1 / A / 70: J_RS 0.5 + 0.6 = 1.1, exact l 1.05: both marked.
  EXPECT_NE(v.find("<td><b class=\"over\">1.1</b> <span class=\"muted exact-l\">(<b class=\"over\">1.05</b>)</span></td>"), std::string::npos);
  EXPECT_EQ(Count(v, "class=\"mu-point\""), 8u);
  // WP1 / B / 70: J_RP = 0.8 + 0.5 + 0.25 + 0.1 = 1.65 >= 1, marked; WP0 / A / CLEAN: 0.8, not.
  EXPECT_NE(v.find("data-design-point=\"70/B/WP1\" href=\"#mu-70/B/WP1\"><b class=\"over\">1.65</b>"), std::string::npos);
  EXPECT_NE(v.find("data-design-point=\"CLEAN/A/WP0\" href=\"#mu-CLEAN/A/WP0\">0.8</a>"), std::string::npos);
  // The verdict on J_RP: the design points below 1, counted here from the inputs.
  int below = 0;
  for (const json& p : points) below += p["j_rp"].get<double>() < 1;
  const auto lines = StageVerdicts(*data_, campaign_, stage);
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[2].criterion, "j_rp");
  EXPECT_EQ(lines[2].result.rfind("peak < 1 at " + std::to_string(below) + " of 8", 0), 0u) << lines[2].result;
  EXPECT_DOUBLE_EQ(*lines[2].worst_margin, 1.0 - (0.8 + 0.5 + 0.25 + 0.1));
}

TEST_F(ReportViews, MuVerdictsRestOnTheCertifiedFigures) {
  // QTW: J_RP 0.99 at both points, but the second one's certificate over the band is 1.002 (a peak
  // between grid points) and a third point is unstable: J_RP is cleared at 1 of 3.
  json points = json::array();
  points.push_back({{"point", "70"}, {"schedule", "A"}, {"weights", "WP0"}, {"j_rs", 0.5}, {"j_np", 0.3}, {"j_rp", 0.99},
                    {"j_rp_lower", 0.99}, {"j_rp_certified", 0.9905}, {"nominally_stable", true}});
  points.push_back({{"point", "50"}, {"schedule", "A"}, {"weights", "WP0"}, {"j_rs", 0.5}, {"j_np", 0.3}, {"j_rp", 0.99},
                    {"j_rp_lower", 0.99}, {"j_rp_certified", 1.002}, {"nominally_stable", true}});
  points.push_back({{"point", "30"}, {"schedule", "A"}, {"weights", "WP0"}, {"j_rs", 0.5}, {"j_np", 0.3}, {"j_rp", 0.9},
                    {"j_rp_lower", 0.9}, {"j_rp_certified", nullptr}, {"nominally_stable", false}});
  json stage = {{"id", 98}, {"index", 0}, {"name", "robustness"}, {"method", "mu"}, {"status", "completed"},
                {"parameters", json::array()}, {"criteria", {"j_rs", "j_np", "j_rp"}}, {"settings", json::object()},
                {"counts", {{"samples", 0}, {"boxes", 0}, {"probabilities", 0}, {"mu_points", 0}, {"hil_runs", 0},
                            {"failing_samples", 0}}},
                {"summary", {{"points", points}}}};
  auto lines = StageVerdicts(*data_, campaign_, stage);
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0].result.rfind("peak < 1 at 2 of 3", 0), 0u) << lines[0].result;  // J_RS: unstable 30 fails
  EXPECT_EQ(lines[2].result.rfind("peak < 1 at 1 of 3", 0), 0u) << lines[2].result;
  EXPECT_EQ(lines[2].status, "not cleared");
  EXPECT_DOUBLE_EQ(*lines[2].worst_margin, 1.0 - 1.002);
  // Parametric (MH1000): grid peak 0.9 < 1 but certified 1.02 -> not cleared; an older stage
  // without the certificate is judged on its grid peak; a null certificate is undetermined.
  json par = {{"gain", "K4"}, {"parameters", json::array()}, {"sensitivity", json::array()}, {"mu_upper", 0.9},
              {"mu_lower", 0.89}, {"peak_rad_s", 1.7}, {"stability_margin", 1 / 1.02}, {"mu_upper_certified", 1.02}};
  stage["criteria"] = {"mu"};
  stage["summary"] = par;
  lines = StageVerdicts(*data_, campaign_, stage);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0].status, "not cleared");
  EXPECT_NE(lines[0].interval.find("<= 1.02 at every frequency of the band"), std::string::npos) << lines[0].interval;
  par.erase("mu_upper_certified");
  stage["summary"] = par;
  EXPECT_EQ(StageVerdicts(*data_, campaign_, stage)[0].status, "cleared");
  par["mu_upper_certified"] = nullptr;
  stage["summary"] = par;
  EXPECT_EQ(StageVerdicts(*data_, campaign_, stage)[0].status, "undetermined");
}

TEST_F(ReportViews, GridVerdictCountsTheClearedNodesAndFindsTheWorstOne) {
  // The fixture's grid: margin 4.5 - a - b on a in 0..4, b in 0..3; cleared iff a + b < 4.5.
  int cleared = 0;
  for (int a = 0; a <= 4; ++a)
    for (int b = 0; b <= 3; ++b) cleared += a + b < 4.5;
  const auto lines = StageVerdicts(*data_, campaign_, Stage(ids_.grid));
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0].criterion, "stab");
  EXPECT_EQ(lines[0].result.rfind(std::to_string(cleared) + " of 20", 0), 0u) << lines[0].result;
  ASSERT_TRUE(lines[0].worst_margin.has_value());
  EXPECT_DOUBLE_EQ(*lines[0].worst_margin, 4.5 - 4 - 3);
  EXPECT_EQ(lines[0].where, "a=4, b=3");
  // The stage is completed (its campaign still runs): its verdict stands.
  EXPECT_EQ(lines[0].status, "not cleared");
}

TEST_F(ReportViews, NotClearedCellsThatShareAnEdgeAreOneRegionDescribedByItsBounds) {
  // Failing nodes a + b >= 4.5: (2,3) (3,2) (3,3) (4,1) (4,2) (4,3), edge-connected; cells reach
  // halfway to the neighbouring grid values, and the words keep to the range a, b in [0, 4].
  double a0 = 1e9, a1 = -1e9, b0 = 1e9, b1 = -1e9, worst = 1e9;
  int n = 0;
  for (int a = 0; a <= 4; ++a)
    for (int b = 0; b <= 3; ++b)
      if (a + b >= 4.5) {
        ++n;
        a0 = std::min(a0, std::max(0.0, a - 0.5)), a1 = std::max(a1, std::min(4.0, a + 0.5));
        b0 = std::min(b0, std::max(0.0, b - 0.5)), b1 = std::max(b1, std::min(4.0, b + 0.5));
        worst = std::min(worst, 4.5 - a - b);
      }
  const auto regions = NotClearedRegions(*data_, campaign_, Stage(ids_.grid));
  ASSERT_EQ(regions.size(), 1u);
  const std::string expected = "grid: a " + render::Fmt(a0, 3) + "–" + render::Fmt(a1, 3) + " × b " +
                               render::Fmt(b0, 3) + "–" + render::Fmt(b1, 3) + ": stab not met (" +
                               std::to_string(n) + " nodes, worst margin " + render::Fmt(worst) + ")";
  EXPECT_EQ(regions[0], expected);
}

TEST_F(ReportViews, PolynomialBoxesAreDescribedOnTheSliceAtTheNominal) {
  // Boxes 1 and 4 (labels i % 3 == 1) are not cleared and span all of c; box 7 (c in [-1,-0.5])
  // does not hold the nominal c = 0. Box 1: a 1-2, b 0-2; box 4: a 0-1, b 2-4: they touch only
  // at the corner (1, 2), so they are two regions.
  const auto regions = NotClearedRegions(*data_, campaign_, Stage(ids_.poly));
  ASSERT_EQ(regions.size(), 2u);
  EXPECT_NE(regions[0].find("a 1–2 × b 0–2: not cleared (1 boxes, worst margin 0.1)"), std::string::npos) << regions[0];
  EXPECT_NE(regions[1].find("a 0–1 × b 2–4: not cleared (1 boxes, worst margin 0.4)"), std::string::npos) << regions[1];
  EXPECT_NE(regions[0].find("[slice at c=0]"), std::string::npos);
}

TEST_F(ReportViews, StageViewDrawsAMapPerCriterionAskedAndTheReportDrawsTheHilTraces) {
  StageViewOptions o;
  const std::string grid = StageView(*data_, campaign_, Stage(ids_.grid), o);
  // One criterion: one map ("all"); asking for the criterion gives its own map.
  EXPECT_EQ(Count(grid, "class=\"plot map\""), 1u);
  o.criteria = {"stab"};
  const std::string one = StageView(*data_, campaign_, Stage(ids_.grid), o);
  EXPECT_NE(one.find("data-criterion=\"stab\""), std::string::npos);
  EXPECT_EQ(Count(one, "<rect class=\"box"), 20u);
  // The HIL stage lists both runs with links to their traces; the report draws the traces.
  StageViewOptions r;
  r.report = true;
  const std::string hil = StageView(*data_, campaign_, Stage(ids_.hil), r);
  EXPECT_EQ(Count(hil, "class=\"hil-run\""), 2u);
  EXPECT_EQ(Count(hil, "class=\"hil-run-view\""), 2u);
  EXPECT_NE(hil.find("class=\"plot trace\" viewBox"), std::string::npos);
}

TEST_F(ReportViews, TheReportIsOneSelfContainedDocumentWithEveryStage) {
  ReportProvenance p;
  p.database = path_;
  p.version = "test";
  const std::string doc = ReportDocument(*data_, {ids_.campaign, ids_.older}, p, {}, "body{}");
  EXPECT_EQ(doc.rfind("<!doctype html>", 0), 0u);
  EXPECT_EQ(doc.find("<script"), std::string::npos);
  EXPECT_EQ(doc.find(" src="), std::string::npos);
  EXPECT_EQ(doc.find("href=\"http"), std::string::npos);
  EXPECT_EQ(doc.find("<link"), std::string::npos);
  EXPECT_EQ(Count(doc, "<section class=\"stage\""), 5u);
  EXPECT_EQ(Count(doc, "<section class=\"campaign\""), 2u);
  for (std::int64_t s : {ids_.poly, ids_.grid, ids_.prob, ids_.mu, ids_.hil})
    EXPECT_NE(doc.find("id=\"stage-" + std::to_string(s) + "\""), std::string::npos) << s;
  EXPECT_NE(doc.find("name: demo\nseed: 7"), std::string::npos);  // the campaign text, appendix
  EXPECT_NE(doc.find("class=\"plot prob\""), std::string::npos);
  EXPECT_NE(doc.find("class=\"plot mu\""), std::string::npos);
  EXPECT_NE(doc.find(path_), std::string::npos);
  EXPECT_NE(doc.find("incomplete"), std::string::npos);  // the running campaign's stages
  // An unknown campaign is an error, not an empty chapter.
  EXPECT_THROW(ReportDocument(*data_, {999}, p, {}, ""), HttpError);
}

TEST_F(ReportViews, TheApiServesTheViewsAsHtmlAndRefusesBadQueriesAsJson) {
  Api api(*data_, "", "test");
  const std::string base = "/api/v1/campaigns/" + std::to_string(ids_.campaign);
  auto get = [&](const std::string& path, const std::string& query = "") {
    Request r;
    r.method = "GET";
    r.path = path;
    r.query = query;
    return api.Handle(r);
  };
  const Response cv = get(base + "/view");
  EXPECT_EQ(cv.status, 200);
  EXPECT_EQ(cv.content_type, "text/html; charset=utf-8");
  EXPECT_NE(cv.body.find("<table class=\"verdicts\">"), std::string::npos);
  const Response sv = get(base + "/methods/" + std::to_string(ids_.grid) + "/view", "criterion=stab");
  EXPECT_EQ(sv.status, 200);
  EXPECT_EQ(sv.body, StageView(*data_, campaign_, Stage(ids_.grid), [] {
              StageViewOptions o;
              o.criteria = {"stab"};
              return o;
            }()));
  const Response bad = get(base + "/methods/" + std::to_string(ids_.grid) + "/view", "criterion=nope");
  EXPECT_EQ(bad.status, 400);
  EXPECT_NE(json::parse(bad.body)["error"]["message"].get<std::string>().find("nope"), std::string::npos);
  EXPECT_EQ(get(base + "/methods/999/view").status, 404);
  const Response mu = get(base + "/methods/" + std::to_string(ids_.mu) + "/mu-view", "design_point=tilt_15%2Fbaseline%2FWP0");
  EXPECT_EQ(mu.status, 200);
  EXPECT_NE(mu.body.find("class=\"plot mu\""), std::string::npos);
  const Response run = get("/api/v1/hil-runs/" + std::to_string(ids_.hil_run) + "/view");
  EXPECT_EQ(run.status, 200);
  EXPECT_NE(run.body.find("data-unit=\"rad\""), std::string::npos);
  EXPECT_NE(run.body.find("data-unit=\"rad_s\""), std::string::npos);
  // The map document names its criterion, and filters by it.
  const Response map = get(base + "/methods/" + std::to_string(ids_.grid) + "/map", "x=a&y=b&criterion=stab");
  EXPECT_EQ(map.status, 200);
  EXPECT_EQ(json::parse(map.body)["criterion"], "stab");
  EXPECT_TRUE(json::parse(get(base + "/methods/" + std::to_string(ids_.grid) + "/map", "x=a&y=b").body)["criterion"].is_null());
}

}  // namespace
}  // namespace clearrig::web
