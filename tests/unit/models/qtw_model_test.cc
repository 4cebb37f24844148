#include <cmath>
#include <map>

#include <gtest/gtest.h>

#include "clearance/models/model_registry.h"
#include "clearance/models/modal_summary.h"
#include "clearance/models/pi_rate_scas.h"
#include "clearance/models/qtw_model.h"
#include "tests/unit/models/test_util.h"

namespace clearance::models {
namespace {

TEST(QtwModel, HasTwelveOperatingPointsInFileOrder) {
  QtwModel model;
  const auto names = model.OperatingPointNames();
  EXPECT_EQ(names, (std::vector<std::string>{"90", "80", "70", "60", "50", "40", "30", "20", "15", "10", "0", "CLEAN"}));
}

TEST(QtwModel, ReproducesEveryTabulatedPointExactly) {
  QtwModel model;
  for (const auto& op : model.data().points) {
    const StateSpace s = model.Linearize(model.OperatingPoint(op.name));
    EXPECT_EQ(Eigen::MatrixXd(op.a), s.a) << op.name;
    EXPECT_EQ(Eigen::MatrixXd(op.b), s.b) << op.name;
  }
  // Spot values straight from the seed 002 appendix (tilt 90: A(3,2) = 0.755; CLEAN: A(2,3) = 22.922).
  EXPECT_EQ(model.Linearize(model.OperatingPoint("90")).a(2, 0), 0.755);
  EXPECT_EQ(model.Linearize(model.OperatingPoint("CLEAN")).a(1, 2), 22.922);
}

TEST(QtwModel, InterpolatesPiecewiseLinearlyInTilt) {
  QtwModel model;
  ParamVector p = model.Nominal();
  p[QtwModel::kTilt] = 12.5;  // between 10 and 15, t = 0.5
  const StateSpace s = model.Linearize(p);
  const StateSpace s10 = model.Linearize(model.OperatingPoint("10"));
  const StateSpace s15 = model.Linearize(model.OperatingPoint("15"));
  EXPECT_LT((s.a - 0.5 * (s10.a + s15.a)).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT((s.b - 0.5 * (s10.b + s15.b)).cwiseAbs().maxCoeff(), 1e-15);
  p[QtwModel::kTilt] = 84.0;  // between 80 and 90, t = 0.4
  const StateSpace s84 = model.Linearize(p);
  const StateSpace s80 = model.Linearize(model.OperatingPoint("80"));
  const StateSpace s90 = model.Linearize(model.OperatingPoint("90"));
  EXPECT_NEAR(s84.a(1, 2), 0.6 * s80.a(1, 2) + 0.4 * s90.a(1, 2), 1e-14);
  EXPECT_NEAR(s84.a(1, 2), 0.6 * 2.445 + 0.4 * 1.0, 1e-14);
}

TEST(QtwModel, PitchingMomentScalingsActOnTheQRowOnly) {
  QtwModel model;
  ParamVector p = model.OperatingPoint("30");
  const StateSpace s0 = model.Linearize(p);
  p[QtwModel::kMwScale] = 1.2;
  p[QtwModel::kMdeltaScale] = 0.5;
  const StateSpace s = model.Linearize(p);
  EXPECT_DOUBLE_EQ(s.a(2, 1), 1.2 * 0.081);
  EXPECT_DOUBLE_EQ(s.a(2, 4), 0.5 * -0.3043);
  EXPECT_DOUBLE_EQ(s.a(2, 5), 0.5 * -0.3845);
  EXPECT_EQ(s.a(2, 0), s0.a(2, 0));
  EXPECT_EQ(s.a.topRows(2), s0.a.topRows(2));
  EXPECT_EQ(s.a.bottomRows(4), s0.a.bottomRows(4));
}

TEST(QtwModel, RejectsBadParameters) {
  QtwModel model;
  ParamVector p = model.Nominal();
  p[QtwModel::kTilt] = 95.0;
  try {
    model.Linearize(p);
    FAIL() << "tilt 95 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("tilt_deg"), std::string::npos) << e.what();
  }
  p = model.Nominal();
  p[QtwModel::kClean] = 1.0;
  p[QtwModel::kTilt] = 10.0;
  EXPECT_THROW(model.Linearize(p), std::invalid_argument);
  p[QtwModel::kClean] = 0.5;
  p[QtwModel::kTilt] = 0.0;
  EXPECT_THROW(model.Linearize(p), std::invalid_argument);
  p = model.Nominal();
  p[QtwModel::kMqScale] = std::numeric_limits<double>::infinity();
  EXPECT_THROW(model.Linearize(p), std::invalid_argument);
  EXPECT_THROW(model.OperatingPoint("45"), std::invalid_argument);
}

// Seed 002 Fig. 3: the number of unstable longitudinal poles changes with tilt, with a tendency
// to increased stability from helicopter (90) to airplane mode (0, CLEAN). Counts are checked
// against an independent Routh-Hurwitz count of det(sI - A).
TEST(QtwModel, OpenLoopUnstablePoleCountsFollowFig3Trend) {
  QtwModel model;
  std::map<std::string, int> count;
  for (const auto& name : model.OperatingPointNames()) {
    const StateSpace s = model.Linearize(model.OperatingPoint(name));
    const LongitudinalModes m = ClassifyLongitudinal(testing::Poles(s.a));
    const int routh = testing::RouthUnstableCount(testing::CharPoly(s.a));
    if (routh >= 0) {
      EXPECT_EQ(m.num_unstable, routh) << "point " << name;
    }
    count[name] = m.num_unstable;
  }
  const std::map<std::string, int> expected = {{"90", 3}, {"80", 2}, {"70", 2}, {"60", 1}, {"50", 1}, {"40", 1},
                                               {"30", 1}, {"20", 1}, {"15", 1}, {"10", 1}, {"0", 1}, {"CLEAN", 0}};
  for (const auto& [name, n] : expected) EXPECT_EQ(count[name], n) << "point " << name;
  // Trend: the count never increases from helicopter to airplane mode (file order 90 .. 0, CLEAN).
  const auto names = model.OperatingPointNames();
  for (std::size_t i = 1; i < names.size(); ++i) EXPECT_LE(count[names[i]], count[names[i - 1]]) << names[i];
}

// Closed-loop assembly checked against matrices written out by hand from DESIGN.md.
TEST(QtwClosedLoop, MatchesHandAssembly) {
  auto model = MakeBuiltinModel("qtw");
  auto scas = MakeBuiltinScas("qtw", "baseline");
  const ParamVector p = model->OperatingPoint("30");
  const ClosedLoop cl = Close(*model, *scas, p);
  const double kfl = 86, kpw = 69, kp = -150, ki = -100;
  const Eigen::MatrixXd a = cl.plant.a, b = cl.plant.b;
  Eigen::MatrixXd acl = Eigen::MatrixXd::Zero(8, 8);
  acl.topLeftCorner(7, 7) = a;
  for (int i = 0; i < 7; ++i) {
    acl(i, 2) += b(i, 0) * kfl + b(i, 1) * kpw;          // rate feedback to each elevator
    acl(i, 3) += -kp * (b(i, 0) + b(i, 1));              // u_CAS = kp (theta_cmd - theta) + ...
    acl(i, 7) = ki * (b(i, 0) + b(i, 1));                // ... + ki xi
  }
  acl(7, 3) = -1.0;                                      // xi' = theta_cmd - theta
  EXPECT_LT((cl.system.a - acl).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(cl.system.num_states(), 8);
  EXPECT_EQ(cl.system.input_names, (std::vector<std::string>{"theta_cmd", "d_th_CP", "u_cas_dist"}));
  const int e = cl.system.OutputIndex("e_theta");
  EXPECT_EQ(cl.system.d(e, 0), 1.0);  // S_theta(inf) = 1
  // The loop broken at u_CAS closes (negative unity feedback) to the same dynamics.
  EXPECT_LT((cl.loop.a - cl.loop.b * cl.loop.c - cl.system.a).cwiseAbs().maxCoeff(), 1e-12);
  // u_CAS -> q with no feedback: B column sum, C = e_q.
  EXPECT_LT((cl.control_to_rate.b - (b.col(0) + b.col(1))).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_EQ(cl.control_to_rate.c(0, 2), 1.0);
}

TEST(QtwClosedLoop, BaselineStabilisesItsDesignPoints) {
  auto model = MakeBuiltinModel("qtw");
  auto scas = MakeBuiltinScas("qtw", "baseline");
  // Tilt 90 is not stabilisable by attitude and rate feedback alone (seed 002, Section VI.A).
  for (const std::string point : {"70", "50", "30", "15", "0", "CLEAN"}) {
    const ClosedLoop cl = Close(*model, *scas, model->OperatingPoint(point));
    const LongitudinalModes m = ClassifyLongitudinal(testing::Poles(cl.system.a));
    EXPECT_TRUE(m.stable()) << "point " << point << " max Re " << m.max_real;
    EXPECT_EQ(testing::RouthUnstableCount(testing::CharPoly(cl.system.a)), 0) << "point " << point;
  }
}

TEST(QtwClosedLoop, ControllersAbcStabiliseTheirDesignPoints) {
  auto model = MakeBuiltinModel("qtw");
  for (const std::string law : {"A", "B", "C"}) {
    auto scas = MakeBuiltinScas("qtw", law);
    for (const std::string point : {"70", "50", "30", "15", "0", "CLEAN"}) {
      const ClosedLoop cl = Close(*model, *scas, model->OperatingPoint(point));
      EXPECT_TRUE(ClassifyLongitudinal(testing::Poles(cl.system.a)).stable()) << law << " at " << point;
    }
  }
}

TEST(QtwScas, GainScheduleInterpolatesAndHoldsBeyondTheTable) {
  auto model = MakeBuiltinModel("qtw");
  const PiRateScas scas(QtwScasConfig("baseline"));
  ParamVector p = model->Nominal();
  p[QtwModel::kTilt] = 40.0;  // between 30 (-150, -100) and 50 (-100, -70)
  PiRateGains g = scas.GainsAt(*model, p);
  EXPECT_DOUBLE_EQ(g.k_p, -125.0);
  EXPECT_DOUBLE_EQ(g.k_i, -85.0);
  EXPECT_DOUBLE_EQ(g.k_rate[0], 86.0);
  p[QtwModel::kTilt] = 80.0;  // 70 (86, 69) .. 90 (0, 69)
  EXPECT_DOUBLE_EQ(scas.GainsAt(*model, p).k_rate[0], 43.0);
  const PiRateScas a(QtwScasConfig("A"));
  p[QtwModel::kTilt] = 90.0;  // no tilt-90 gains in A: tilt-70 gains held
  EXPECT_DOUBLE_EQ(a.GainsAt(*model, p).k_i, -29.08);
  p = model->OperatingPoint("CLEAN");
  EXPECT_DOUBLE_EQ(a.GainsAt(*model, p).k_i, -14.53);
  EXPECT_THROW(QtwScasConfig("D"), std::invalid_argument);
}

TEST(QtwData, WeightsAndBoundsAreAvailable) {
  const PerformanceWeight w = QtwWeight("WP0", "CLEAN");
  EXPECT_EQ(w.k_hf, 0.815);
  EXPECT_EQ(w.z, 0.6997);
  EXPECT_EQ(w.p, 0.0064);
  const StateSpace ws = WeightStateSpace(w);
  // W_S(0) = k_hf z / p, W_S(inf) = k_hf.
  EXPECT_NEAR(ws.d(0, 0) - ws.c(0, 0) * ws.b(0, 0) / ws.a(0, 0), 0.815 * 0.6997 / 0.0064, 1e-9);
  EXPECT_EQ(ws.d(0, 0), 0.815);
  EXPECT_THROW(QtwWeight("WP0", "90"), std::invalid_argument);
  EXPECT_THROW(QtwWeight("WP9", "0"), std::invalid_argument);
  const auto& b = QtwReferenceData().bounds_bnd0;
  EXPECT_EQ(b.at("k_ptheta").at("30").min, -150.0);
  EXPECT_EQ(b.at("k_flelv").at("CLEAN").max, 57.0);
}

TEST(QtwModel, performance_weights_are_the_design_points_and_interpolate_linearly_in_tilt_between_them) {
  const ModelPtr model = MakeBuiltinModel("qtw");
  ASSERT_TRUE(model->HasPerformanceWeights());
  // At a design point the weight is that point's (W_S = k_hf (s + z) / (s + p): D = k_hf, A = -p)
  ParamVector p = model->OperatingPoint("15");
  StateSpace ws = model->PerformanceWeightAt("WP0", p);
  const PerformanceWeight w15 = QtwWeight("WP0", "15"), w30 = QtwWeight("WP0", "30");
  EXPECT_DOUBLE_EQ(ws.d(0, 0), w15.k_hf);
  EXPECT_DOUBLE_EQ(ws.a(0, 0), -w15.p);
  // Half-way between 15 and 30 deg: the mean of the two points' K_HF and p
  p(QtwModel::kTilt) = 22.5;
  ws = model->PerformanceWeightAt("WP0", p);
  EXPECT_NEAR(ws.d(0, 0), 0.5 * (w15.k_hf + w30.k_hf), 1e-12);
  EXPECT_NEAR(ws.a(0, 0), -0.5 * (w15.p + w30.p), 1e-12);
  // Beyond 70 deg it is held at 70; the clean configuration has its own
  p(QtwModel::kTilt) = 90.0;
  EXPECT_DOUBLE_EQ(model->PerformanceWeightAt("WP1", p).d(0, 0), QtwWeight("WP1", "70").k_hf);
  EXPECT_DOUBLE_EQ(model->PerformanceWeightAt("WP0", model->OperatingPoint("CLEAN")).d(0, 0), 0.815);
  EXPECT_THROW(model->PerformanceWeightAt("WP9", p), std::invalid_argument);
  // A model without weight sets says so
  const ModelPtr mh = MakeBuiltinModel("mh1000");
  EXPECT_FALSE(mh->HasPerformanceWeights());
  EXPECT_THROW(mh->PerformanceWeightAt("WP0", mh->Nominal()), std::logic_error);
}

}  // namespace
}  // namespace clearance::models
