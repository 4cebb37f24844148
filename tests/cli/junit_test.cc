// JUnit XML of campaign runs: one case per criterion per stage and per HIL point, failure
// messages naming the worst points with their margins, timings, and a file that validates
// against the Ant/Jenkins JUnit schema (tests/cli/junit.xsd, checked with xmllint).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

#include "clearance/cli/junit.h"
#include "tests/support/temp_dir.h"
#include "clearance/lti/modal.h"
#include "clearance/runner/runner.h"
#include "db/sqlite_store.h"

namespace clearance::cli {
namespace {

namespace fs = std::filesystem;

const char* kGrid = R"(campaign: junit-grid
model: {builtin: qtw}
scas: baseline
parameters:
  - {name: tilt_deg, range: [0, 90], nominal: 15}
  - {name: M_w_scale, range: [0.0, 3.0], nominal: 1.0}
criteria:
  - {name: stable, type: d_region, region: [{half_plane: {sigma: 0.0}}]}
  - {name: damped, type: d_region, region: [{sector: {zeta_min: 0.3}}]}
stages:
  - {name: nominal, method: nominal}
  - {name: grid, method: grid, axes: [tilt_deg, M_w_scale], points: 9, batch: 9}
  - {name: grid-fine, method: grid, axes: [tilt_deg, M_w_scale], points: 12}
)";

using TempDir = clearrig::test_support::TempDir;

/// xmllint --schema exit code for `file` (0 = valid); the messages go to `log`.
int Validate(const std::string& file, const std::string& log) {
  const std::string cmd = std::string(XMLLINT) + " --noout --schema " + JUNIT_XSD + " " + file + " >" + log + " 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string Slurp(const std::string& p) {
  std::ifstream in(p);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

/// The <testcase ...>...</testcase> (or self-closed) element of suite.name, "" if absent.
std::string CaseXml(const std::string& xml, const std::string& suite, const std::string& name) {
  const std::string open = "<testcase classname=\"" + suite + "\" name=\"" + name + "\"";
  const std::size_t a = xml.find(open);
  if (a == std::string::npos) return "";
  const std::size_t self = xml.find("/>", a), tag_end = xml.find('>', a);
  if (self != std::string::npos && self + 1 == tag_end) return xml.substr(a, self + 2 - a);
  const std::size_t b = xml.find("</testcase>", a);
  return xml.substr(a, b + 11 - a);
}

TEST(JUnit, SchemaRejectsMalformedReports) {
  // The check must be able to fail: a testcase without a name and a negative time are invalid.
  TempDir t;
  const std::string f = t.File("bad.xml");
  std::ofstream(f) << "<testsuites><testsuite name=\"s\" tests=\"1\"><testcase classname=\"c\" time=\"-1\"/>"
                      "</testsuite></testsuites>\n";
  EXPECT_NE(Validate(f, t.File("log")), 0);
  std::ofstream(f) << "<testsuites><testsuite name=\"s\" tests=\"1\"><testcase name=\"n\" time=\"0.5\"/>"
                      "</testsuite></testsuites>\n";
  EXPECT_EQ(Validate(f, t.File("log")), 0) << Slurp(t.File("log"));
}

TEST(JUnit, EscapesMarkupAndForbiddenCharacters) {
  EXPECT_EQ(compare::XmlEscape("a<b & \"c\" 'd'>\x01\n"), "a&lt;b &amp; &quot;c&quot; &apos;d&apos;&gt;?&#10;");
}

TEST(JUnit, GridRunCasesPerCriterionWithWorstNodesAndTimes) {
  TempDir t;
  const std::string db = t.File("r.db");
  const CampaignSpec spec = ParseCampaign(kGrid, "junit-grid.yaml");
  const auto methods = BuildMethods(spec);
  StageClock clock;
  RunOptions o;
  o.jobs = 2;
  o.progress = clock.Wrap(nullptr);
  RunResult result;
  {
    clearrig::db::SqliteStore store(db);
    result = RunCampaign(spec, methods, store, o);
  }
  const JUnitTimings timings = clock.Finish(result);
  ASSERT_EQ(result.stages.size(), 3u);
  double sum = 0;
  for (const auto& kv : timings.stage_seconds) {
    EXPECT_GE(kv.second, 0.0);
    sum += kv.second;
  }
  EXPECT_NEAR(sum, timings.total_seconds, 1e-6);

  const std::string file = t.File("report.xml");
  WriteJUnit(file, spec, result, timings, db);
  EXPECT_EQ(Validate(file, t.File("log")), 0) << Slurp(t.File("log"));
  const std::string xml = Slurp(file);

  // Independent check: the 9x9 grid's poles from the closed loop built directly.
  int failing_stable = 0;
  double worst = INFINITY;
  int worst_index = -1;
  for (int index = 0; index < 81; ++index) {
    Eigen::VectorXd u(2);
    u << 90.0 * (index % 9) / 8, 3.0 * (index / 9) / 8;
    const auto loop = models::Close(*spec.model, *spec.scas, spec.ToModel(u));
    const Eigen::VectorXcd poles = Eigenvalues(loop.system.a);
    double abscissa = -1e300;
    for (Eigen::Index k = 0; k < poles.size(); ++k) abscissa = std::max(abscissa, poles(k).real());
    if (abscissa >= 0) {
      ++failing_stable;
      if (-abscissa < worst) worst = -abscissa, worst_index = index;
    }
  }
  ASSERT_GT(failing_stable, 0) << "the grid must have unstable nodes for the test to mean anything";
  const std::string stable = CaseXml(xml, "junit-grid.grid", "stable");
  ASSERT_FALSE(stable.empty()) << xml;
  EXPECT_NE(stable.find("<failure type=\"ClearanceCriterionFailed\""), std::string::npos) << stable;
  EXPECT_NE(stable.find(std::to_string(failing_stable) + " of 81 points fail &apos;stable&apos;"), std::string::npos) << stable;
  char buf[64];
  std::snprintf(buf, sizeof buf, "worst margin %.4g at #%d (tilt_deg=", worst, worst_index);
  EXPECT_NE(stable.find(buf), std::string::npos) << buf << "\n" << stable;
  EXPECT_NE(stable.find(" deg, M_w_scale="), std::string::npos) << "parameter units in the message";

  // One case per criterion per stage; cases share their stage's time.
  for (const char* st : {"nominal", "grid", "grid-fine"})
    for (const char* c : {"stable", "damped"})
      EXPECT_FALSE(CaseXml(xml, std::string("junit-grid.") + st, c).empty()) << st << "/" << c;
  const std::regex suite_re("<testsuite name=\"junit-grid.grid\" tests=\"2\" failures=\"([0-9])\" errors=\"0\" skipped=\"0\" time=\"([0-9.]+)\"");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(xml, m, suite_re)) << xml.substr(0, 2000);
  const double suite_time = std::stod(m[2]);
  EXPECT_NEAR(suite_time, timings.stage_seconds.at("grid"), 1e-3);
  EXPECT_NE(stable.find("time=\""), std::string::npos);
  EXPECT_NE(xml.find("<property name=\"campaign_hash\" value=\"" + spec.hash + "\"/>"), std::string::npos);
  EXPECT_NE(xml.find("<testsuites name=\"clearance junit-grid\" tests=\"6\""), std::string::npos) << xml.substr(0, 300);
}

TEST(JUnit, InterruptedRunGivesErrorsAndSkippedStages) {
  TempDir t;
  const std::string db = t.File("r.db");
  const CampaignSpec spec = ParseCampaign(kGrid, "junit-grid.yaml");
  const auto methods = BuildMethods(spec);
  std::atomic<bool> stop{false};
  StageClock clock;
  RunOptions o;
  o.jobs = 1;
  o.stop = &stop;
  o.progress = clock.Wrap([&](const std::string& stage, std::int64_t done, std::int64_t) {
    if (stage == "grid" && done >= 9) stop = true;  // after the first batch of the grid
  });
  RunResult result;
  {
    clearrig::db::SqliteStore store(db);
    result = RunCampaign(spec, methods, store, o);
  }
  ASSERT_EQ(result.status, CampaignStatus::kInterrupted);
  const std::string file = t.File("report.xml");
  WriteJUnit(file, spec, result, clock.Finish(result), db);
  EXPECT_EQ(Validate(file, t.File("log")), 0) << Slurp(t.File("log"));
  const std::string xml = Slurp(file);
  const std::string grid = CaseXml(xml, "junit-grid.grid", "stable");
  EXPECT_NE(grid.find("<error type=\"StageNotCompleted\""), std::string::npos) << grid;
  const std::string fine = CaseXml(xml, "junit-grid.grid-fine", "stage");
  EXPECT_NE(fine.find("<skipped message=\"not run: the campaign was interrupted before this stage\"/>"), std::string::npos) << xml;
}

/// A campaign stored by hand with one stage of `kind`, for the stage types a fast test cannot run.
struct HandRun {
  CampaignSpec spec;
  RunResult result;
  std::int64_t stage_id = 0;
};

HandRun StoreHand(clearrig::db::SqliteStore& store, MethodKind kind, const std::vector<std::string>& criteria) {
  HandRun h;
  h.spec = ParseCampaign(kGrid, "junit-grid.yaml");
  h.spec.stages.erase(h.spec.stages.begin() + 1, h.spec.stages.end());
  CampaignRecord c;
  c.name = h.spec.name;
  c.text = h.spec.text;
  c.text_hash = h.spec.hash;
  h.result.campaign_id = store.BeginCampaign(c);
  StageRecord s;
  s.campaign_id = h.result.campaign_id;
  s.name = ToString(kind);
  s.method = kind;
  s.parameter_names = {"tilt_deg", "M_w_scale"};
  s.parameter_nominal = {15, 1};
  s.parameter_lo = {0, 0};
  s.parameter_hi = {90, 3};
  s.criterion_names = criteria;
  h.stage_id = store.BeginStage(s);
  StageOutcome out;
  out.name = s.name;
  out.kind = kind;
  out.stage_id = h.stage_id;
  h.result.stages.push_back(out);
  return h;
}

TEST(JUnit, HilStageHasACasePerFlownPoint) {
  TempDir t;
  const std::string db = t.File("r.db");
  HandRun h;
  {
    clearrig::db::SqliteStore store(db);
    h = StoreHand(store, MethodKind::kHil, {"stable"});
    auto run = [&](std::int64_t i, double tilt, HilVerdict v, double margin, const std::string& fault) {
      HilRunRecord r;
      r.point_index = i;
      r.point_label = "worst:grid#" + std::to_string(10 + i);
      r.params = {tilt, 2.5};
      r.verdict = v;
      r.margin = margin;
      r.verdicts = {{v == HilVerdict::kPass, margin}};
      r.model_pass = false;
      r.model_margin = -0.125;
      r.fault = fault;
      r.station = i == 2 ? "bench-b" : "bench-a";
      store.WriteHilRun(h.stage_id, r);
    };
    run(0, 30, HilVerdict::kPass, 0.25, "");
    run(1, 45, HilVerdict::kFail, -0.5, "");
    run(2, 60, HilVerdict::kRigFault, NAN, "plant deadline missed 3 times");
    store.FinishStage(h.stage_id, StageStatus::kCompleted, "{}", 3);
  }
  h.result.stages[0].criteria_pass = {{"stable", false}};
  JUnitTimings tm;
  tm.stage_seconds["hil"] = 4.0;
  tm.total_seconds = 4.0;
  const std::string file = t.File("report.xml");
  WriteJUnit(file, h.spec, h.result, tm, db);
  EXPECT_EQ(Validate(file, t.File("log")), 0) << Slurp(t.File("log"));
  const std::string xml = Slurp(file);
  // The station is provenance (system-out), not part of the case name.
  EXPECT_EQ(CaseXml(xml, "junit-grid.hil", "point 0 worst:grid#10"),
            "<testcase classname=\"junit-grid.hil\" name=\"point 0 worst:grid#10\" time=\"1.000\">\n"
            "      <system-out>station: bench-a</system-out>\n    </testcase>");
  const std::string fail = CaseXml(xml, "junit-grid.hil", "point 1 worst:grid#11");
  EXPECT_NE(fail.find("message=\"fails on the rig with margin -0.5 (linear model: fail, margin -0.125) at "
                      "tilt_deg=45 deg, M_w_scale=2.5 (station bench-a)\""), std::string::npos) << fail;
  const std::string fault = CaseXml(xml, "junit-grid.hil", "point 2 worst:grid#12");
  EXPECT_NE(fault.find("<error type=\"RigFault\" message=\"rig fault: plant deadline missed 3 times"), std::string::npos) << fault;
  EXPECT_NE(fault.find("(station bench-b)"), std::string::npos) << fault;
  EXPECT_NE(fault.find("<system-out>station: bench-b</system-out>"), std::string::npos) << fault;
  const std::string crit = CaseXml(xml, "junit-grid.hil", "stable");
  EXPECT_NE(crit.find("1 of 3 points fail on the rig: point 1"), std::string::npos) << crit;
}

TEST(JUnit, PolynomialAndMuFailuresNameBoxesAndDesignPoints) {
  TempDir t;
  const std::string db = t.File("r.db");
  HandRun poly, mu;
  {
    clearrig::db::SqliteStore store(db);
    poly = StoreHand(store, MethodKind::kPolynomial, {"stable"});
    auto box = [](std::int64_t i, double t0, double t1, BoxLabel l, double margin) {
      BoxRecord b;
      b.index = i;
      b.lo = {t0, 0};
      b.hi = {t1, 3};
      b.label = l;
      b.margin = margin;
      return b;
    };
    store.WriteBoxes(poly.stage_id, {box(0, 0, 45, BoxLabel::kCleared, 0.3), box(1, 45, 67.5, BoxLabel::kNotCleared, -0.2),
                                     box(2, 67.5, 90, BoxLabel::kUndetermined, NAN)});
    store.FinishStage(poly.stage_id, StageStatus::kCompleted, "{}", 3);
    mu = StoreHand(store, MethodKind::kMu, {"j_rs", "j_np", "j_rp"});
    store.WriteMu(mu.stage_id, {{"tilt_15/baseline/WP0", "j_rp", 2.0, 1.25, 1.2},
                                {"tilt_15/baseline/WP0", "j_rp", 3.0, 0.5, 0.4},
                                {"tilt_30/baseline/WP0", "j_rp", 2.0, 0.75, 0.7}});
    store.FinishStage(mu.stage_id, StageStatus::kCompleted, "{}", 2);
  }
  poly.result.stages[0].criteria_pass = {{"stable", false}};
  JUnitTimings tm;
  std::string file = t.File("poly.xml");
  WriteJUnit(file, poly.spec, poly.result, tm, db);
  EXPECT_EQ(Validate(file, t.File("log")), 0) << Slurp(t.File("log"));
  std::string c = CaseXml(Slurp(file), "junit-grid.polynomial", "stable");
  EXPECT_NE(c.find("message=\"cleared 50.00% of the box (not cleared 25.00%, undetermined 25.00%) in 2 boxes: "
                   "#1 not_cleared (tilt_deg in [45, 67.5], M_w_scale in [0, 3]); #2 undetermined"),
            std::string::npos) << c;

  mu.result.stages[0].criteria_pass = {{"j_rs", true}, {"j_np", true}, {"j_rp", false}};
  file = t.File("mu.xml");
  WriteJUnit(file, mu.spec, mu.result, tm, db);
  EXPECT_EQ(Validate(file, t.File("log")), 0) << Slurp(t.File("log"));
  const std::string xml = Slurp(file);
  c = CaseXml(xml, "junit-grid.mu", "j_rp");
  EXPECT_NE(c.find("message=\"1 of 2 design points have a j_rp peak &gt;= 1: tilt_15/baseline/WP0 1.25 at 2 rad/s\""),
            std::string::npos) << c;
  EXPECT_EQ(CaseXml(xml, "junit-grid.mu", "j_rs"), "<testcase classname=\"junit-grid.mu\" name=\"j_rs\" time=\"0.000\"/>");
}

}  // namespace
}  // namespace clearance::cli
