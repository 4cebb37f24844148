// The clearance regression gate (`clearance compare`): runs filled directly through the SQLite
// store with known verdicts, so every expected change is written down, not recomputed.
// The end-to-end gate on real campaigns (identical, detuned, different) is at the bottom; it
// runs the `clearance` executable when it was built with the compare subcommand.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "clearance/compare/compare.h"
#include "clearance/campaign/campaign_hash.h"
#include "clearance/results/records.h"
#include "db/sqlite_store.h"
#include "tests/support/temp_dir.h"

namespace clearance::compare {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

const char* kText = R"(campaign: gate
model: {builtin: qtw}
scas: baseline
parameters:
  - {name: x, range: [0, 1]}
  - {name: y, range: [0, 1]}
criteria:
  - {name: stable, type: d_region, region: [{half_plane: {sigma: 0.0}}]}
  - {name: damped, type: d_region, region: [{sector: {zeta_min: 0.3}}]}
stages:
  - {name: grid, method: grid, axes: [x, y], points: 10}
)";

using TempDir = clearrig::test_support::TempDir;

/// One stage to store: its record plus what to write into it.
struct StageFill {
  StageRecord record;
  std::vector<SampleRecord> samples;
  std::vector<BoxRecord> boxes;
  std::vector<ProbabilityRecord> probabilities;
  std::vector<MuPointRecord> mu;
  std::vector<HilRunRecord> hil;
  StageStatus status = StageStatus::kCompleted;
};

/// Stores a campaign with `stages` into `db`; returns its id.
std::int64_t Store(const std::string& db, const std::string& text, std::vector<StageFill> stages,
                   const std::string& name = "gate") {
  clearrig::db::SqliteStore store(db);
  CampaignRecord c;
  c.name = name;
  c.text = text;
  c.text_hash = HashCampaignText(text);
  const std::int64_t id = store.BeginCampaign(c);
  for (std::size_t i = 0; i < stages.size(); ++i) {
    StageFill& f = stages[i];
    f.record.campaign_id = id;
    f.record.index = static_cast<int>(i);
    const std::int64_t sid = store.BeginStage(f.record);
    if (!f.samples.empty()) store.WriteSamples(sid, f.samples);
    if (!f.boxes.empty()) store.WriteBoxes(sid, f.boxes);
    if (!f.probabilities.empty()) store.WriteProbabilities(sid, f.probabilities);
    if (!f.mu.empty()) store.WriteMu(sid, f.mu);
    for (auto& h : f.hil) store.WriteHilRun(sid, h);
    store.FinishStage(sid, f.status, "{}", static_cast<std::int64_t>(f.samples.size()));
  }
  store.FinishCampaign(id, CampaignStatus::kCompleted);
  return id;
}

StageRecord Stage(const std::string& name, MethodKind kind, std::vector<std::string> params,
                  std::vector<std::string> criteria, const std::string& settings = "{}") {
  StageRecord s;
  s.name = name;
  s.method = kind;
  s.settings_json = settings;
  s.parameter_names = params;
  s.parameter_nominal.assign(params.size(), 0.5);
  s.parameter_lo.assign(params.size(), 0.0);
  s.parameter_hi.assign(params.size(), 1.0);
  s.criterion_names = criteria;
  return s;
}

/// A 10x10 grid on [0,1]^2 (first axis fastest); `fails(i, k)` says whether node i fails criterion k.
StageFill Grid(const std::function<bool(int, int)>& fails, int nodes = 100) {
  StageFill f;
  f.record = Stage("grid", MethodKind::kGrid, {"x", "y"}, {"stable", "damped"}, R"({"points":10})");
  for (int i = 0; i < nodes; ++i) {
    SampleRecord s;
    s.index = i;
    s.params = std::vector<double>{(i % 10) / 9.0, (i / 10) / 9.0};
    s.pass = true;
    s.min_margin = INFINITY;
    for (int k = 0; k < 2; ++k) {
      const bool bad = fails(i, k);
      const double m = bad ? -0.01 * (i + 1) : 0.5;
      s.verdicts.push_back({!bad, m});
      s.pass = s.pass && !bad;
      s.min_margin = std::min(s.min_margin, m);
    }
    f.samples.push_back(s);
  }
  return f;
}

const json* Criterion(const json& report, const std::string& stage, const std::string& crit) {
  for (const auto& st : report["stages"])
    if (st["name"] == stage)
      for (const auto& c : st["criteria"])
        if (c["criterion"] == crit) return &c;
  return nullptr;
}

json Compare(const std::string& a, const std::string& b, CompareOptions o = {}) {
  return CompareRuns(LoadRun(ParseRunRef(a)), LoadRun(ParseRunRef(b)), o);
}

TEST(CompareRef, SplitsDatabaseAndCampaign) {
  TempDir t;
  EXPECT_EQ(ParseRunRef("runs.db").db, "runs.db");
  EXPECT_EQ(ParseRunRef("runs.db").campaign, "");
  EXPECT_EQ(ParseRunRef("out/runs.db:7").db, "out/runs.db");
  EXPECT_EQ(ParseRunRef("out/runs.db:7").campaign, "7");
  EXPECT_EQ(ParseRunRef("runs.db:qtw-grid").campaign, "qtw-grid");
  EXPECT_EQ(ParseRunRef("c:/x/runs.db").db, "c:/x/runs.db");  // a ':' before a '/' is part of the path
  const std::string odd = t.File("odd:name.db");
  std::ofstream(odd) << "";
  EXPECT_EQ(ParseRunRef(odd).db, odd);  // an existing file is taken whole
  EXPECT_THROW(ParseRunRef(":3"), std::invalid_argument);
}

TEST(CompareLoad, SelectsNewestByDefaultThenByIdOrName) {
  TempDir t;
  const std::string db = t.File("r.db");
  Store(db, kText, {Grid([](int, int) { return false; })}, "first");
  const std::int64_t second = Store(db, std::string(kText) + "# two\n", {Grid([](int, int) { return false; })}, "second");
  EXPECT_EQ(LoadRun(ParseRunRef(db)).id, second);
  EXPECT_EQ(LoadRun(ParseRunRef(db + ":first")).name, "first");
  EXPECT_EQ(LoadRun(ParseRunRef(db + ":1")).name, "first");
  try {
    LoadRun(ParseRunRef(db + ":nope"));
    FAIL() << "expected invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no campaign 'nope'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("2 'second'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(LoadRun(ParseRunRef(t.File("missing.db"))), std::invalid_argument);
  const StoredRun r = LoadRun(ParseRunRef(db));
  ASSERT_EQ(r.stages.size(), 1u);
  EXPECT_EQ(r.stages[0].samples.size(), 100u);
  EXPECT_EQ(r.stages[0].samples[37].index, 37);
}

TEST(CompareGrid, IdenticalRunsHaveNoRegression) {
  TempDir t;
  auto fails = [](int i, int k) { return k == 0 && i >= 90; };
  Store(t.File("a.db"), kText, {Grid(fails)});
  Store(t.File("b.db"), kText, {Grid(fails)});
  const json r = Compare(t.File("a.db"), t.File("b.db"));
  EXPECT_TRUE(r["campaign"]["same_text"].get<bool>());
  EXPECT_FALSE(r["regression"].get<bool>()) << r.dump(2);
  EXPECT_EQ(CompareExitCode(r, true), 0);
  const json* c = Criterion(r, "grid", "stable");
  ASSERT_NE(c, nullptr);
  EXPECT_EQ((*c)["baseline"]["cleared"], 90);
  EXPECT_EQ((*c)["candidate"]["cleared"], 90);
  EXPECT_EQ((*c)["lost"], 0);
  EXPECT_NE(FormatCompareReport(r).find("no regression"), std::string::npos);
}

TEST(CompareGrid, LostNodesAreARegressionNamedWorstFirst) {
  TempDir t;
  Store(t.File("a.db"), kText, {Grid([](int i, int k) { return k == 0 && i == 99; })});
  // GIVEN a candidate that loses nodes 5 and 42 on 'stable' and gains node 99 back
  Store(t.File("b.db"), kText, {Grid([](int i, int k) { return k == 0 && (i == 5 || i == 42); })});
  const json r = Compare(t.File("a.db"), t.File("b.db"));
  EXPECT_TRUE(r["regression"].get<bool>());
  EXPECT_EQ(CompareExitCode(r, true), 3);
  EXPECT_EQ(CompareExitCode(r, false), 0);
  const json* c = Criterion(r, "grid", "stable");
  ASSERT_NE(c, nullptr);
  EXPECT_EQ((*c)["lost"], 2);
  EXPECT_EQ((*c)["gained"], 1);
  EXPECT_NEAR((*c)["delta_fraction"].get<double>(), -0.01, 1e-12);
  // Worst candidate margin first: node 42 has margin -0.43, node 5 -0.06.
  ASSERT_EQ((*c)["lost_points"].size(), 2u);
  EXPECT_EQ((*c)["lost_points"][0]["index"], 42);
  EXPECT_EQ((*c)["lost_points"][1]["index"], 5);
  EXPECT_DOUBLE_EQ((*c)["lost_points"][0]["params"]["x"].get<double>(), 2 / 9.0);
  EXPECT_DOUBLE_EQ((*c)["lost_points"][0]["params"]["y"].get<double>(), 4 / 9.0);
  EXPECT_DOUBLE_EQ((*c)["lost_points"][0]["candidate_margin"].get<double>(), -0.43);
  EXPECT_EQ((*c)["gained_points"][0]["index"], 99);
  const json* d = Criterion(r, "grid", "damped");
  ASSERT_NE(d, nullptr);
  EXPECT_FALSE((*d)["regression"].get<bool>());
  const json* all = Criterion(r, "grid", "all");
  ASSERT_NE(all, nullptr);
  EXPECT_EQ((*all)["lost"], 2);
  EXPECT_FALSE((*all)["gated"].get<bool>());  // reported; the per-criterion entry gates
  EXPECT_EQ(r["regressions"].size(), 1u) << r["regressions"].dump(2);
  const std::string text = FormatCompareReport(r);
  EXPECT_NE(text.find("REGRESSION"), std::string::npos) << text;
  EXPECT_NE(text.find("lost   #42 x=0.222222 y=0.444444"), std::string::npos) << text;
  EXPECT_NE(r["regressions"][0].get<std::string>().find("#42 [x=0.222222 y=0.444444]"), std::string::npos)
      << r["regressions"][0];
}

TEST(CompareGrid, AreaToleranceAllowsSmallLosses) {
  TempDir t;
  Store(t.File("a.db"), kText, {Grid([](int, int) { return false; })});
  Store(t.File("b.db"), kText, {Grid([](int i, int k) { return k == 1 && i == 3; })});  // 1 % lost
  CompareOptions o;
  o.tolerance_area = 0.02;
  EXPECT_FALSE(Compare(t.File("a.db"), t.File("b.db"), o)["regression"].get<bool>());
  o.tolerance_area = 0.005;
  EXPECT_TRUE(Compare(t.File("a.db"), t.File("b.db"), o)["regression"].get<bool>());
  o.tolerance_area = 0.01;  // exactly at the tolerance: allowed
  EXPECT_FALSE(Compare(t.File("a.db"), t.File("b.db"), o)["regression"].get<bool>());
}

TEST(CompareGrid, InterruptedCandidateLosesItsMissingNodes) {
  TempDir t;
  Store(t.File("a.db"), kText, {Grid([](int, int) { return false; })});
  StageFill partial = Grid([](int, int) { return false; }, 60);
  partial.status = StageStatus::kInterrupted;
  Store(t.File("b.db"), kText, {partial});
  const json r = Compare(t.File("a.db"), t.File("b.db"));
  const json* c = Criterion(r, "grid", "stable");
  ASSERT_NE(c, nullptr);
  EXPECT_EQ((*c)["lost"], 40);
  EXPECT_EQ((*c)["missing"], 40);
  EXPECT_TRUE((*c)["lost_points"][0]["missing"].get<bool>());
  bool names_status = false;
  for (const auto& s : r["regressions"]) names_status |= s.get<std::string>().find("is interrupted in the candidate") != std::string::npos;
  EXPECT_TRUE(names_status) << r["regressions"].dump(2);
}

TEST(CompareGrid, DifferentNodesAtTheSameIndexAreNotCompared) {
  TempDir t;
  Store(t.File("a.db"), kText, {Grid([](int, int) { return false; })});
  StageFill moved = Grid([](int, int) { return false; });
  moved.samples[7].params[0] = 0.55;
  Store(t.File("b.db"), kText, {moved});
  const json r = Compare(t.File("a.db"), t.File("b.db"));
  ASSERT_EQ(r["stages"].size(), 1u);
  EXPECT_FALSE(r["stages"][0]["comparable"].get<bool>());
  EXPECT_NE(r["stages"][0]["reason"].get<std::string>().find("#7"), std::string::npos);
}

BoxRecord Box(std::int64_t index, double x0, double x1, double y0, double y1, BoxLabel label) {
  BoxRecord b;
  b.index = index;
  b.lo = std::vector<double>{x0, y0, 0.5};  // the third parameter is not an axis: lo = hi = nominal
  b.hi = std::vector<double>{x1, y1, 0.5};
  b.label = label;
  b.margin = label == BoxLabel::kCleared ? 0.1 : -0.1;
  return b;
}

StageFill Poly(std::vector<BoxRecord> boxes) {
  StageFill f;
  f.record = Stage("poly", MethodKind::kPolynomial, {"x", "y", "z"}, {"stable"}, R"({"axes":["x","y"]})");
  f.boxes = std::move(boxes);
  return f;
}

TEST(CompareBoxes, LostVolumeByGeometricOverlapOfDifferentPartitions) {
  using L = BoxLabel;
  TempDir t;
  // Baseline: four cleared quadrants. Candidate: x < 0.75 cleared (one box, another partition),
  // x > 0.75 undetermined. Lost: the strip 0.75 < x < 1, a quarter of the box; each right-hand
  // quadrant loses half of itself.
  Store(t.File("a.db"), kText,
        {Poly({Box(0, 0, .5, 0, .5, L::kCleared), Box(1, .5, 1, 0, .5, L::kCleared),
               Box(2, 0, .5, .5, 1, L::kCleared), Box(3, .5, 1, .5, 1, L::kCleared)})});
  Store(t.File("b.db"), kText,
        {Poly({Box(0, 0, .75, 0, 1, L::kCleared), Box(1, .75, 1, 0, 1, L::kUndetermined)})});
  const json r = Compare(t.File("a.db"), t.File("b.db"));
  const json* c = Criterion(r, "poly", "stable");
  ASSERT_NE(c, nullptr) << r.dump(2);
  EXPECT_EQ((*c)["kind"], "boxes");
  EXPECT_EQ((*c)["axes"], json({"x", "y"}));
  EXPECT_NEAR((*c)["baseline"]["cleared"].get<double>(), 1.0, 1e-12);
  EXPECT_NEAR((*c)["candidate"]["cleared"].get<double>(), 0.75, 1e-12);
  EXPECT_NEAR((*c)["candidate"]["undetermined"].get<double>(), 0.25, 1e-12);
  EXPECT_NEAR((*c)["lost_volume_fraction"].get<double>(), 0.25, 1e-12);
  EXPECT_NEAR((*c)["gained_volume_fraction"].get<double>(), 0.0, 1e-12);
  ASSERT_EQ((*c)["lost_boxes"].size(), 2u);
  for (const auto& b : (*c)["lost_boxes"]) {
    EXPECT_TRUE(b["index"] == 1 || b["index"] == 3) << b;
    EXPECT_NEAR(b["changed_fraction_of_box"].get<double>(), 0.5, 1e-12);
    EXPECT_EQ(b["candidate_labels"], json({"undetermined"}));
    EXPECT_EQ(b["bounds"]["x"], json({0.5, 1.0}));
  }
  EXPECT_TRUE((*c)["regression"].get<bool>());
  CompareOptions o;
  o.tolerance_area = 0.3;
  EXPECT_FALSE(Compare(t.File("a.db"), t.File("b.db"), o)["regression"].get<bool>());
}

TEST(CompareBoxes, SameClearedRegionInAnotherPartitionIsNoChange) {
  using L = BoxLabel;
  TempDir t;
  Store(t.File("a.db"), kText, {Poly({Box(0, 0, .5, 0, 1, L::kCleared), Box(1, .5, 1, 0, 1, L::kNotCleared)})});
  Store(t.File("b.db"), kText,
        {Poly({Box(0, 0, .5, 0, .5, L::kCleared), Box(1, 0, .5, .5, 1, L::kCleared),
               Box(2, .5, 1, 0, 1, L::kNotCleared)})});
  const json r = Compare(t.File("a.db"), t.File("b.db"));
  const json* c = Criterion(r, "poly", "stable");
  ASSERT_NE(c, nullptr);
  EXPECT_NEAR((*c)["lost_volume_fraction"].get<double>(), 0.0, 1e-12);
  EXPECT_FALSE(r["regression"].get<bool>()) << r.dump(2);
  // The reverse direction gains nothing either; a candidate with a gap loses the gap.
  Store(t.File("c.db"), kText, {Poly({Box(0, 0, .5, 0, .5, L::kCleared)})});
  const json g = Compare(t.File("a.db"), t.File("c.db"));
  EXPECT_NEAR((*Criterion(g, "poly", "stable"))["lost_volume_fraction"].get<double>(), 0.25, 1e-12);
  EXPECT_EQ((*Criterion(g, "poly", "stable"))["lost_boxes"][0]["candidate_labels"], json({"no box"}));
}

ProbabilityRecord P(const std::string& crit, double p, double lo, double hi, double rho = 1.0) {
  ProbabilityRecord r;
  r.criterion = crit;
  r.rho = rho;
  r.n = 1000;
  r.passes = static_cast<std::int64_t>(std::lround(p * 1000));
  r.p_hat = p;
  r.ci_lo = lo;
  r.ci_hi = hi;
  r.confidence = 0.95;
  return r;
}

StageFill Prob(std::vector<ProbabilityRecord> p) {
  StageFill f;
  f.record = Stage("prob", MethodKind::kProbabilistic, {"x", "y"}, {"stable", "damped"}, R"({"samples":1000})");
  f.probabilities = std::move(p);
  return f;
}

const json* Probability(const json& r, const std::string& crit, double rho = 1.0) {
  for (const auto& st : r["stages"])
    if (st.contains("probabilities"))
      for (const auto& p : st["probabilities"])
        if (p["criterion"] == crit && std::abs(p["rho"].get<double>() - rho) < 1e-12) return &p;
  return nullptr;
}

TEST(CompareProbabilities, SignificantOnlyWhenClopperPearsonIntervalsSeparate) {
  TempDir t;
  Store(t.File("a.db"), kText, {Prob({P("stable", 0.99, 0.9817, 0.9952), P("damped", 0.99, 0.9817, 0.9952),
                                      P("all", 0.95, 0.9346, 0.9626, 2.0)})});
  // stable: lower but overlapping; damped: intervals disjoint (0.9613 < 0.9817); all at rho 2: higher.
  Store(t.File("b.db"), kText, {Prob({P("stable", 0.985, 0.9753, 0.9916), P("damped", 0.95, 0.9346, 0.9626),
                                      P("all", 0.99, 0.9817, 0.9952, 2.0)})});
  const json r = Compare(t.File("a.db"), t.File("b.db"));
  ASSERT_NE(Probability(r, "stable"), nullptr) << r.dump(2);
  EXPECT_FALSE((*Probability(r, "stable"))["significant"].get<bool>());
  EXPECT_FALSE((*Probability(r, "stable"))["regression"].get<bool>());
  EXPECT_TRUE((*Probability(r, "damped"))["significant"].get<bool>());
  EXPECT_TRUE((*Probability(r, "damped"))["regression"].get<bool>());
  EXPECT_NEAR((*Probability(r, "damped"))["delta"].get<double>(), -0.04, 1e-12);
  EXPECT_TRUE((*Probability(r, "all", 2.0))["significant"].get<bool>());
  EXPECT_FALSE((*Probability(r, "all", 2.0))["regression"].get<bool>());
  EXPECT_EQ(r["regressions"].size(), 1u) << r["regressions"].dump(2);
  EXPECT_EQ(r["improvements"].size(), 1u);
  CompareOptions o;
  o.tolerance_probability = 0.05;  // the 0.04 drop is tolerated
  EXPECT_FALSE(Compare(t.File("a.db"), t.File("b.db"), o)["regression"].get<bool>());
}

StageFill Mu(double j_rp, double s_wc, double j_rs) {
  StageFill f;
  f.record = Stage("mu", MethodKind::kMu, {"x", "y"}, {"j_rs", "j_np", "j_rp"}, R"({"study":"qtw_robustness"})");
  for (double w : {0.1, 1.0, 10.0}) {
    const double shape = w == 1.0 ? 1.0 : 0.5;
    f.mu.push_back({"tilt_15/baseline/WP0", "j_rp", w, j_rp * shape, NAN});
    f.mu.push_back({"tilt_15/baseline/WP0", "s_wc", w, s_wc * shape, NAN});
    f.mu.push_back({"tilt_15/baseline/WP0", "j_rs", w, j_rs * shape, NAN});
  }
  return f;
}

TEST(CompareMu, RobustnessPeakCrossingOneIsARegression) {
  TempDir t;
  Store(t.File("a.db"), kText, {Mu(0.9, 2.0, 0.5)});
  Store(t.File("b.db"), kText, {Mu(1.1, 2.5, 0.5)});
  const json r = Compare(t.File("a.db"), t.File("b.db"));
  ASSERT_EQ(r["stages"].size(), 1u);
  const json& peaks = r["stages"][0]["mu_peaks"];
  ASSERT_EQ(peaks.size(), 2u) << peaks.dump(2);  // j_rs unchanged
  EXPECT_EQ(r["stages"][0]["mu_peaks_unchanged"], 1);
  for (const auto& p : peaks) {
    if (p["curve"] == "j_rp") {
      EXPECT_TRUE(p["regression"].get<bool>());
      EXPECT_NEAR(p["delta"].get<double>(), 0.2, 1e-12);
      EXPECT_DOUBLE_EQ(p["candidate"]["frequency_rad_s"].get<double>(), 1.0);
    } else {
      EXPECT_EQ(p["curve"], "s_wc");
      EXPECT_FALSE(p["regression"].get<bool>());  // a magnitude, not a robustness test
    }
  }
  EXPECT_EQ(CompareExitCode(r, true), 3);
  // Rising but staying below 1 is a change, not a regression.
  Store(t.File("c.db"), kText, {Mu(0.95, 2.0, 0.5)});
  EXPECT_FALSE(Compare(t.File("a.db"), t.File("c.db"))["regression"].get<bool>());
}

HilRunRecord Hil(std::int64_t point, double x, HilVerdict v, double margin) {
  HilRunRecord h;
  h.point_index = point;
  h.point_label = "worst:grid#" + std::to_string(point);
  h.params = std::vector<double>{x, 0.5};
  h.verdict = v;
  h.margin = margin;
  h.verdicts = {{v == HilVerdict::kPass, margin}};
  h.model_pass = true;
  h.model_margin = 0.2;
  if (v == HilVerdict::kRigFault) h.fault = "deadline miss";
  return h;
}

StageFill HilStage(std::vector<HilRunRecord> runs) {
  StageFill f;
  f.record = Stage("hil", MethodKind::kHil, {"x", "y"}, {"stable"});
  f.hil = std::move(runs);
  return f;
}

TEST(CompareHil, VerdictChangesAtTheSamePointAreRegressions) {
  TempDir t;
  Store(t.File("a.db"), kText, {HilStage({Hil(0, 0.1, HilVerdict::kPass, 0.3), Hil(1, 0.2, HilVerdict::kPass, 0.2),
                                          Hil(2, 0.3, HilVerdict::kFail, -0.1), Hil(3, 0.4, HilVerdict::kPass, 0.1)})});
  // Point at x=0.2 now fails, x=0.3 passes, x=0.4 is a rig fault, x=0.1 is flown under another index.
  Store(t.File("b.db"), kText, {HilStage({Hil(5, 0.1, HilVerdict::kPass, 0.3), Hil(1, 0.2, HilVerdict::kFail, -0.05),
                                          Hil(2, 0.3, HilVerdict::kPass, 0.01), Hil(3, 0.4, HilVerdict::kRigFault, NAN),
                                          Hil(4, 0.9, HilVerdict::kFail, -0.3)})});
  const json r = Compare(t.File("a.db"), t.File("b.db"));
  const json& hil = r["stages"][0]["hil"];
  ASSERT_EQ(hil.size(), 4u) << r.dump(2);
  EXPECT_FALSE(hil[0]["changed"].get<bool>());
  EXPECT_EQ(hil[0]["candidate_point_index"], 5);
  EXPECT_TRUE(hil[1]["regression"].get<bool>());
  EXPECT_FALSE(hil[2]["regression"].get<bool>());
  EXPECT_TRUE(hil[3]["regression"].get<bool>());
  EXPECT_EQ(r["stages"][0]["hil_unmatched"]["candidate_only"].size(), 1u);
  EXPECT_EQ(r["regressions"].size(), 2u) << r["regressions"].dump(2);
  EXPECT_NE(r["regressions"][1].get<std::string>().find("deadline miss"), std::string::npos);
}

TEST(CompareHil, StationsAreProvenanceNotADifference) {
  // GIVEN the same hil points, flown on one rig and on two stations (other rig.stations and
  // domain in the text, other station names in the records)
  TempDir t;
  const std::string one = std::string(kText) + "rig:\n  mode: local\n  domain: 30\n  plant_rate_hz: 200\n";
  const std::string two = std::string(kText) +
                          "rig:\n  mode: local\n  plant_rate_hz: 200\n  stations:\n    - {name: a}\n    - {name: b}\n";
  const std::string faster = std::string(kText) + "rig:\n  mode: local\n  plant_rate_hz: 400\n  stations: [{name: a}]\n";
  auto points = [](const std::string& sa, const std::string& sb) {
    std::vector<HilRunRecord> v = {Hil(0, 0.1, HilVerdict::kPass, 0.3), Hil(1, 0.2, HilVerdict::kFail, -0.1)};
    v[0].station = sa;
    v[1].station = sb;
    return v;
  };
  Store(t.File("one.db"), one, {HilStage(points("rig", "rig"))});
  Store(t.File("two.db"), two, {HilStage(points("b", "a"))});
  Store(t.File("faster.db"), faster, {HilStage(points("a", "a"))});
  // WHEN they are compared
  json r = Compare(t.File("one.db"), t.File("two.db"));
  // THEN they are the same campaign, the stations listed as provenance, no regression
  EXPECT_TRUE(r["comparable"].get<bool>()) << r["campaign"].dump(2);
  ASSERT_EQ(r["campaign"]["differences"].size(), 2u) << r["campaign"].dump(2);
  for (const auto& d : r["campaign"]["differences"]) EXPECT_TRUE(d.value("provenance", false)) << d.dump();
  EXPECT_EQ(r["campaign"]["differences"][0]["key"], "rig.stations");
  EXPECT_EQ(r["campaign"]["differences"][1]["key"], "rig.domain");
  EXPECT_NE(r["campaign"]["message"].get<std::string>().find("flown on other rig stations"), std::string::npos);
  EXPECT_TRUE(r["regressions"].empty()) << r["regressions"].dump(2);
  EXPECT_EQ(CompareExitCode(r, true), 0);
  // and a rig that flies differently (another plant rate) is still another campaign
  r = Compare(t.File("two.db"), t.File("faster.db"));
  EXPECT_FALSE(r["comparable"].get<bool>());
  EXPECT_EQ(r["campaign"]["differences"][0]["key"], "rig");
}

TEST(CompareCampaigns, OnlyTheControlLawMayDiffer) {
  TempDir t;
  std::string law = kText;
  law.replace(law.find("scas: baseline"), 14, "scas: A");
  std::string reformatted = kText;  // same content, block style and a comment
  reformatted.replace(reformatted.find("model: {builtin: qtw}"), 21, "model:\n  builtin: qtw   # the QTW\n");
  std::string other = kText;
  other.replace(other.find("range: [0, 1]}"), 14, "range: [0, 2]}");
  Store(t.File("a.db"), kText, {Grid([](int, int) { return false; })});
  Store(t.File("law.db"), law, {Grid([](int i, int) { return i == 11; })});
  Store(t.File("fmt.db"), reformatted, {Grid([](int, int) { return false; })});
  Store(t.File("other.db"), other, {Grid([](int, int) { return false; })});

  json r = Compare(t.File("a.db"), t.File("law.db"));
  EXPECT_FALSE(r["campaign"]["same_text"].get<bool>());
  EXPECT_TRUE(r["comparable"].get<bool>());
  ASSERT_EQ(r["campaign"]["differences"].size(), 1u);
  EXPECT_EQ(r["campaign"]["differences"][0]["key"], "scas");
  EXPECT_EQ(r["campaign"]["differences"][0]["candidate"], "A");
  EXPECT_NE(r["campaign"]["message"].get<std::string>().find("control law differs (scas baseline -> A)"), std::string::npos);
  EXPECT_EQ(CompareExitCode(r, true), 3);

  r = Compare(t.File("a.db"), t.File("fmt.db"));
  EXPECT_TRUE(r["comparable"].get<bool>());
  EXPECT_TRUE(r["campaign"]["differences"].empty());

  r = Compare(t.File("a.db"), t.File("other.db"));
  EXPECT_FALSE(r["comparable"].get<bool>());
  EXPECT_TRUE(r["stages"].empty());
  EXPECT_EQ(r["campaign"]["differences"][0]["key"], "parameters");
  EXPECT_EQ(CompareExitCode(r, false), 2);
  EXPECT_NE(FormatCompareReport(r).find("NOT COMPARABLE"), std::string::npos);
  EXPECT_NE(r["campaign"]["message"].get<std::string>().find("not comparable"), std::string::npos);

  CompareOptions o;
  o.allow_different = true;  // stage 'grid' has the same settings and box: compared
  r = Compare(t.File("a.db"), t.File("other.db"), o);
  EXPECT_TRUE(r["comparable"].get<bool>());
  ASSERT_EQ(r["stages"].size(), 1u);
  EXPECT_TRUE(r["stages"][0]["comparable"].get<bool>());
  EXPECT_EQ(CompareExitCode(r, true), 0);
}

TEST(CompareCampaigns, LawNameEchoedInSettingsAndDesignPointsIsMatched) {
  // The mu study runs the campaign's schedule: its settings and design point names carry the
  // law's name. With only `scas` differing they are matched under the baseline's name.
  TempDir t;
  std::string law = kText;
  law.replace(law.find("scas: baseline"), 14, "scas: A");
  auto mu = [](const std::string& sched, double j_rp) {
    StageFill f = Mu(j_rp, 2.0, 0.5);
    f.record.settings_json = R"({"study":"qtw_robustness","schedules":[")" + sched + R"("]})";
    for (auto& p : f.mu) p.design_point = "tilt_15/" + sched + "/WP0";
    return f;
  };
  Store(t.File("a.db"), kText, {mu("baseline", 0.9)});
  Store(t.File("b.db"), law, {mu("A", 1.2)});
  const json r = Compare(t.File("a.db"), t.File("b.db"));
  ASSERT_EQ(r["stages"].size(), 1u);
  ASSERT_TRUE(r["stages"][0]["comparable"].get<bool>()) << r.dump(2);
  bool found = false;
  for (const auto& p : r["stages"][0]["mu_peaks"])
    if (p["curve"] == "j_rp") {
      found = true;
      EXPECT_EQ(p["design_point"], "tilt_15/baseline/WP0");
      EXPECT_NEAR(p["candidate"]["upper"].get<double>(), 1.2, 1e-12);
      EXPECT_TRUE(p["regression"].get<bool>());
    }
  EXPECT_TRUE(found) << r.dump(2);
  EXPECT_EQ(r["regressions"].size(), 1u) << r["regressions"].dump(2);
}

TEST(CompareCampaigns, StageMissingInTheCandidateIsARegression) {
  TempDir t;
  StageFill g = Grid([](int, int) { return false; });
  StageFill n = Grid([](int, int) { return false; }, 1);
  n.record.name = "nominal";
  n.record.method = MethodKind::kNominal;
  Store(t.File("a.db"), kText, {n, g});
  Store(t.File("b.db"), kText, {n});
  const json r = Compare(t.File("a.db"), t.File("b.db"));
  EXPECT_TRUE(r["regression"].get<bool>());
  EXPECT_NE(r["regressions"][0].get<std::string>().find("stage 'grid' (grid) is missing"), std::string::npos);
}

// ---------------------------------------------------------------------------------------------
// End to end with the real executable and the regression campaigns of deploy/campaigns/.
// ---------------------------------------------------------------------------------------------
#ifdef CLEARANCE_EXE
struct Cmd {
  int code = -1;
  std::string out, err;
};

Cmd Exec(const std::string& args, const TempDir& t) {
  const std::string o = t.File("out.txt"), e = t.File("err.txt");
  const int status = std::system((std::string(CLEARANCE_EXE) + " " + args + " >" + o + " 2>" + e).c_str());
  auto slurp = [](const std::string& p) {
    std::ifstream in(p);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  };
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(o), slurp(e)};
}

std::string Source(const std::string& rel) { return std::string(CLEARRIG_SOURCE) + "/" + rel; }

class GateCli : public ::testing::Test {
 protected:
  void SetUp() override {
    if (Exec("compare --help", t_).code != 0)
      GTEST_SKIP() << "this clearance build has no compare subcommand (RegisterCompareCommand not called)";
  }
  void RunYaml(const std::string& yaml, const std::string& db) {
    const Cmd c = Exec("run " + Source("deploy/campaigns/" + yaml) + " --db " + db + " --quiet", t_);
    ASSERT_EQ(c.code, 0) << yaml << "\n" << c.err;
  }
  TempDir t_;
};

TEST_F(GateCli, IdenticalRunsPassDetunedFailsDifferentIsNotComparable) {
  const std::string a = t_.File("a.db"), b = t_.File("b.db"), d = t_.File("d.db"), m = t_.File("m.db");
  RunYaml("regression-qtw.yaml", a);
  RunYaml("regression-qtw.yaml", b);
  RunYaml("regression-qtw-detuned.yaml", d);
  RunYaml("regression-mh1000.yaml", m);

  Cmd c = Exec("compare " + a + " " + b + " --fail-on-regression", t_);
  EXPECT_EQ(c.code, 0) << c.out << c.err;
  EXPECT_NE(c.out.find("same campaign text"), std::string::npos) << c.out;
  EXPECT_NE(c.out.find("no regression"), std::string::npos) << c.out;

  // GIVEN the detuned gain schedule WHEN gated THEN exit 3 naming the changed nodes and boxes.
  c = Exec("compare " + a + " " + d + " --fail-on-regression", t_);
  EXPECT_EQ(c.code, 3) << c.out << c.err;
  EXPECT_NE(c.out.find("control law differs"), std::string::npos) << c.out;
  EXPECT_NE(c.out.find("lost   #"), std::string::npos) << c.out;
  EXPECT_NE(c.out.find("lost   box #"), std::string::npos) << c.out;
  c = Exec("compare " + a + " " + d, t_);  // without the flag: report only
  EXPECT_EQ(c.code, 0);
  c = Exec("compare " + a + " " + d + " --json", t_);
  const json r = json::parse(c.out);
  EXPECT_TRUE(r["regression"].get<bool>());
  EXPECT_FALSE(r["regressions"].empty());

  c = Exec("compare " + a + " " + m + " --fail-on-regression", t_);
  EXPECT_EQ(c.code, 2) << c.out << c.err;
  EXPECT_NE(c.out.find("NOT COMPARABLE"), std::string::npos) << c.out;
  EXPECT_NE(c.err.find("not comparable"), std::string::npos) << c.err;

  c = Exec("compare " + a + ":no-such-campaign " + b, t_);
  EXPECT_EQ(c.code, 2);
  EXPECT_NE(c.err.find("no campaign 'no-such-campaign'"), std::string::npos) << c.err;
}
#endif

}  // namespace
}  // namespace clearance::compare
