// Stage findings (clearance/compare/findings.h) and mu peaks (db/rows.h) on hand-made stages
// whose answers follow from the geometry by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "clearance/compare/findings.h"
#include "db/rows.h"

namespace clearance::compare {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Stage box a in [0, 4], b in [0, 2], c fixed at 1 (an inactive dimension).
StoredStage BoxStage() {
  StoredStage s;
  s.parameters = {"a", "b", "c"};
  s.lo = {0.0, 0.0, 1.0};
  s.hi = {4.0, 2.0, 1.0};
  s.nominal = {2.0, 1.0, 1.0};
  // Left half cleared (volume 1/2), [2,3] x [0,2] not cleared (1/4), [3,4] x [0,1]
  // undetermined (1/8); [3,4] x [1,2] is not covered.
  s.boxes = {{0, {0, 0, 1}, {2, 2, 1}, BoxLabel::kCleared, 0.5, 0, 1},
             {1, {2, 0, 1}, {3, 2, 1}, BoxLabel::kNotCleared, -0.1, 0, 2},
             {2, {3, 0, 1}, {4, 1, 1}, BoxLabel::kUndetermined, kNaN, 0, 3},
             {3, {3, 1}, {4, 2}, BoxLabel::kNotCleared, -0.9, 0, 3}};  // misfit: 2 of 3 bounds
  return s;
}

TEST(Findings, ActiveDimsSkipADimensionWithAnEmptyRange) {
  const StoredStage s = BoxStage();
  EXPECT_EQ(ActiveDims(s, s), (std::vector<std::size_t>{0, 1}));
}

TEST(Findings, LabelFractionsAreTheBoxAreasOverTheStageArea) {
  const StoredStage s = BoxStage();
  const auto f = LabelFractions(s, s, ActiveDims(s, s));
  EXPECT_DOUBLE_EQ(f[0], 0.5);
  EXPECT_DOUBLE_EQ(f[1], 0.25);   // the misfit box 3 is not counted
  EXPECT_DOUBLE_EQ(f[2], 0.125);
}

TEST(Findings, BoxVolumeOfAnIntersection) {
  const StoredStage s = BoxStage();
  const auto dims = ActiveDims(s, s);
  const BoxRecord probe{9, {1, 0.5, 1}, {2.5, 1.5, 1}, BoxLabel::kCleared, 0, 0, 0};
  // [1,2]x[0.5,1.5] = 1 of box 0, over the stage area 8.
  EXPECT_DOUBLE_EQ(BoxVolume(s.boxes[0], &probe, s, dims), 1.0 / 8.0);
  EXPECT_DOUBLE_EQ(BoxVolume(s.boxes[1], &probe, s, dims), 0.5 / 8.0);
  EXPECT_DOUBLE_EQ(BoxVolume(s.boxes[2], &probe, s, dims), 0.0);  // disjoint
}

TEST(Findings, UnclearedBoxesNotClearedFirstThenByMarginNaNLast) {
  const StoredStage s = BoxStage();
  const auto bad = UnclearedBoxes(s);
  ASSERT_EQ(bad.size(), 2u);  // box 3 does not fit the stage's parameters
  EXPECT_EQ(bad[0]->index, 1);
  EXPECT_EQ(bad[1]->index, 2);
}

TEST(Findings, FailingSamplesWorstFirstWithNaNAsWorst) {
  StoredStage s;
  s.parameters = {"a", "b"};
  s.criteria = {"stab", "damp"};
  const double m[5][2] = {{1, -0.5}, {-2, 0.1}, {-0.5, kNaN}, {0.3, -3}, {-2, 1}};
  for (int i = 0; i < 5; ++i) {
    SampleRecord r;
    r.index = i;
    r.params = {double(i), 0.0};
    r.verdicts = {{m[i][0] > 0, m[i][0]}, {m[i][1] > 0, m[i][1]}};
    s.samples.push_back(r);
  }
  auto idx = [](const std::vector<const SampleRecord*>& v) {
    std::vector<std::int64_t> out;
    for (const auto* r : v) out.push_back(r->index);
    return out;
  };
  EXPECT_EQ(idx(FailingSamples(s, 0)), (std::vector<std::int64_t>{1, 4, 2}));  // tie keeps order
  EXPECT_EQ(idx(FailingSamples(s, 1)), (std::vector<std::int64_t>{2, 3, 0}));  // NaN = -inf
  EXPECT_EQ(VaryingDims(s), (std::vector<std::size_t>{0}));  // b is 0 everywhere
}

TEST(Findings, MuPeaksAreTheLargestFiniteUpperPerCurve) {
  using clearrig::db::MuPointRow;
  const std::vector<MuPointRow> rows = {
      {"P2", "j_rs", 1.0, 0.8, 0.7}, {"P2", "j_rs", 0.5, 0.9, 0.85},
      {"P2", "j_rs", 2.0, kNaN, kNaN}, {"P1", "j_rs", 3.0, 1.2, 1.1},
      {"P1", "j_rs", 0.1, 1.2, 1.0},  {"P1", "s_wc", 1.0, 2.0, kNaN},
      {"P2", "mu_peak", 1.0, kNaN, kNaN}};
  const auto peaks = clearrig::db::MuPeaks(rows);
  ASSERT_EQ(peaks.size(), 3u);  // P2/mu_peak has no finite value
  EXPECT_EQ(peaks[0].design_point, "P2");  // first stored
  EXPECT_DOUBLE_EQ(peaks[0].upper, 0.9);
  EXPECT_DOUBLE_EQ(peaks[0].frequency_rad_s, 0.5);
  EXPECT_EQ(peaks[1].design_point, "P1");
  EXPECT_EQ(peaks[1].curve, "j_rs");
  EXPECT_DOUBLE_EQ(peaks[1].frequency_rad_s, 0.1);  // of equal peaks, the lowest frequency
  EXPECT_EQ(peaks[2].curve, "s_wc");

  StoredStage st;
  st.mu_peaks = peaks;
  std::size_t total = 0;
  const auto bad = MuPeaksNotBelowOne(st, "j_rs", &total);
  EXPECT_EQ(total, 2u);
  ASSERT_EQ(bad.size(), 1u);
  EXPECT_EQ(bad[0]->design_point, "P1");
}

TEST(Findings, FailedHilRunsLowestMarginFirst) {
  StoredStage st;
  st.hil_runs = {{1, 0, "a", {}, "fail", -0.1, false, 0, "", "rig"},
                 {2, 1, "b", {}, "rig_fault", kNaN, true, 0, "silent", "rig"},
                 {3, 2, "c", {}, "fail", -0.7, false, 0, "", "rig"},
                 {4, 3, "d", {}, "pass", 0.2, true, 0, "", "rig"}};
  const auto bad = FailedHilRuns(st);
  ASSERT_EQ(bad.size(), 2u);
  EXPECT_EQ(bad[0]->id, 3);
  EXPECT_EQ(bad[1]->id, 1);
}

}  // namespace
}  // namespace clearance::compare
