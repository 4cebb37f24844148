#include <gtest/gtest.h>

#include <chrono>

#include "clearance/models/expression_model.h"
#include "clearance/models/modal_summary.h"
#include "clearance/models/pi_rate_scas.h"
#include "clearance/models/static_feedback_scas.h"
#include "clearance/models/tabulated_model.h"

namespace clearance::models {
namespace {

ParameterInfo Param(const std::string& name, double nominal, double lo, double hi) {
  ParameterInfo p;
  p.name = name;
  p.nominal = p.mean = nominal;
  p.lo = lo;
  p.hi = hi;
  return p;
}

// Short-period approximation: x = [alpha q], u = elevator. Z_a = -q S CLa / (m V), M_a = q S c Cma / I.
ExpressionModelConfig ShortPeriodConfig() {
  ExpressionModelConfig c;
  c.name = "sp";
  c.parameters = {Param("qbar", 500, 400, 600), Param("Cma", -0.8, -1.0, -0.6), Param("Cmq", -12, -14, -10)};
  c.state_names = {"alpha", "q"};
  c.input_names = {"de"};
  c.a = {{"-qbar * 0.01", "1"}, {"qbar * 0.2 * Cma", "qbar * 0.001 * Cmq"}};
  c.b = {{"0"}, {"-qbar * 0.05"}};
  return c;
}

TEST(ExpressionModel, MatchesHandWrittenMatrices) {
  const ExpressionModel model(ShortPeriodConfig());
  ParamVector p(3);
  p << 450.0, -0.9, -11.0;
  const StateSpace s = model.Linearize(p);
  Eigen::Matrix2d a;
  a << -450.0 * 0.01, 1.0, 450.0 * 0.2 * -0.9, 450.0 * 0.001 * -11.0;
  EXPECT_LT((s.a - a).cwiseAbs().maxCoeff(), 1e-13);
  EXPECT_DOUBLE_EQ(s.b(1, 0), -22.5);
  EXPECT_EQ(s.c, Eigen::MatrixXd::Identity(2, 2));
  EXPECT_EQ(s.output_names, (std::vector<std::string>{"alpha", "q"}));
  // Evaluated many times from one compilation.
  for (int k = 0; k < 100; ++k) {
    p[0] = 400.0 + k;
    EXPECT_DOUBLE_EQ(model.Linearize(p).a(0, 0), -(400.0 + k) * 0.01);
  }
}

TEST(ExpressionModel, UnknownParameterNamesTheEntry) {
  ExpressionModelConfig c = ShortPeriodConfig();
  c.a[1][0] = "qbar * Cm_alpha";
  try {
    ExpressionModel model(c);
    FAIL() << "unknown parameter accepted";
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("A[1][0]"), std::string::npos) << msg;
    EXPECT_NE(msg.find("qbar * Cm_alpha"), std::string::npos) << msg;
  }
}

TEST(ExpressionModel, ParseErrorNamesTheEntry) {
  ExpressionModelConfig c = ShortPeriodConfig();
  c.b[1][0] = "-qbar * (0.05";
  try {
    ExpressionModel model(c);
    FAIL() << "parse error accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("B[1][0]"), std::string::npos) << e.what();
  }
}

TEST(ExpressionModel, AnExpressionNested10000DeepIsRefusedAndNamedNotEchoed) {
  ExpressionModelConfig c = ShortPeriodConfig();
  c.a[0][1] = std::string(10000, '(') + "qbar" + std::string(10000, ')');
  const auto t0 = std::chrono::steady_clock::now();
  try {
    ExpressionModel model(c);
    FAIL() << "a 10 000-deep expression accepted";
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("A[0][1]"), std::string::npos) << msg.substr(0, 300);
    EXPECT_NE(msg.find("(20004 characters)"), std::string::npos) << msg.substr(0, 300);
    EXPECT_LT(msg.size(), 400u);  // the entry is named, the 20 kB are not repeated
  }
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(1));
}

TEST(ExpressionModel, RejectsBadShapesAndNonFiniteValues) {
  ExpressionModelConfig c = ShortPeriodConfig();
  c.a.pop_back();
  EXPECT_THROW(ExpressionModel{c}, std::invalid_argument);
  c = ShortPeriodConfig();
  c.a[0][0] = "1 / (qbar - 450)";
  const ExpressionModel model(c);
  ParamVector p(3);
  p << 450.0, -0.9, -11.0;
  try {
    model.Linearize(p);
    FAIL() << "inf accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("A[0][0]"), std::string::npos) << e.what();
  }
  c = ShortPeriodConfig();
  c.parameters[0].name = "q bar";
  EXPECT_THROW(ExpressionModel{c}, std::invalid_argument);
}

TEST(ExpressionModel, ClosesWithAUserStaticFeedback) {
  auto model = std::make_shared<ExpressionModel>(ShortPeriodConfig());
  StaticFeedbackConfig k;
  k.name = "sas";
  k.measured_outputs = {"q"};
  k.controlled_inputs = {"de"};
  k.gain = Eigen::MatrixXd::Constant(1, 1, -0.5);
  const StaticFeedbackScas scas(k);
  const ClosedLoop cl = Close(*model, scas, model->Nominal());
  const StateSpace s = model->Linearize(model->Nominal());
  // u = -K q = 0.5 q  ->  A_cl(:,1) = A(:,1) + 0.5 B
  EXPECT_NEAR(cl.system.a(1, 1), s.a(1, 1) + 0.5 * s.b(1, 0), 1e-13);
  EXPECT_EQ(cl.system.a(0, 1), 1.0);
}

TabulatedModelConfig TwoPointTable() {
  TabulatedModelConfig c;
  c.name = "table";
  c.schedule_parameter = "airspeed_mps";
  c.schedule_unit = "m/s";
  c.state_names = {"alpha", "q"};
  c.input_names = {"de"};
  TabulatedPoint p0, p1;
  p0.name = "V20";
  p0.schedule = 20;
  p0.a = (Eigen::MatrixXd(2, 2) << -1, 1, -4, -2).finished();
  p0.b = (Eigen::MatrixXd(2, 1) << 0, -10).finished();
  p1.name = "V40";
  p1.schedule = 40;
  p1.a = (Eigen::MatrixXd(2, 2) << -2, 1, -16, -4).finished();
  p1.b = (Eigen::MatrixXd(2, 1) << 0, -40).finished();
  c.points = {p0, p1};
  return c;
}

TEST(TabulatedModel, InterpolatesBetweenPoints) {
  const TabulatedModel model(TwoPointTable());
  EXPECT_EQ(model.parameters()[0].name, "airspeed_mps");
  EXPECT_EQ(model.Linearize(model.OperatingPoint("V40")).a(1, 0), -16.0);
  const StateSpace s = model.Linearize(ParamVector::Constant(1, 25.0));
  EXPECT_DOUBLE_EQ(s.a(1, 0), 0.75 * -4 + 0.25 * -16);
  EXPECT_DOUBLE_EQ(s.b(1, 0), 0.75 * -10 + 0.25 * -40);
  EXPECT_THROW(model.Linearize(ParamVector::Constant(1, 45.0)), std::invalid_argument);
}

TEST(TabulatedModel, RejectsInconsistentTables) {
  TabulatedModelConfig c = TwoPointTable();
  c.points[1].schedule = 10;
  EXPECT_THROW(TabulatedModel{c}, std::invalid_argument);
  c = TwoPointTable();
  c.points[1].b = Eigen::MatrixXd::Zero(3, 1);
  try {
    TabulatedModel model(c);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("V40"), std::string::npos) << e.what();
  }
}

TEST(TabulatedModel, ClosesWithAUserScheduledPiRateLaw) {
  // A user PI+rate law on a tabulated model: pitch attitude is needed, so add theta.
  TabulatedModelConfig c;
  c.name = "pitch";
  c.schedule_parameter = "V";
  c.state_names = {"alpha", "q", "theta"};
  c.input_names = {"de"};
  for (double v : {20.0, 40.0}) {
    TabulatedPoint p;
    p.name = "V" + std::to_string(static_cast<int>(v));
    p.schedule = v;
    const double k = v / 20.0;
    p.a = (Eigen::MatrixXd(3, 3) << -k, 1, 0, -4 * k * k, -2 * k, 0, 0, 1, 0).finished();
    p.b = (Eigen::MatrixXd(3, 1) << 0, -0.1 * k * k, 0).finished();
    c.points.push_back(p);
  }
  auto model = std::make_shared<TabulatedModel>(c);
  PiRateScasConfig law;
  law.name = "user_pi";
  law.effectors = {"de"};
  law.schedule_parameter = "V";
  law.breakpoints = {20, 40};
  PiRateGains g20, g40;
  g20.k_p = -20; g20.k_i = -10; g20.k_rate[0] = 5;
  g40.k_p = -10; g40.k_i = -5; g40.k_rate[0] = 2;
  law.gains = {g20, g40};
  const PiRateScas scas(law);
  for (double v : {20.0, 30.0, 40.0}) {
    const ClosedLoop cl = Close(*model, scas, ParamVector::Constant(1, v));
    EXPECT_EQ(cl.system.num_states(), 4);
    const LongitudinalModes m = ClassifyLongitudinal(Eigen::EigenSolver<Eigen::MatrixXd>(cl.system.a).eigenvalues());
    EXPECT_TRUE(m.stable()) << v;
  }
  EXPECT_DOUBLE_EQ(scas.GainsAt(*model, ParamVector::Constant(1, 30.0)).k_p, -15.0);
}

}  // namespace
}  // namespace clearance::models
