#include <cmath>
#include <cstdio>
#include <functional>

#include <gtest/gtest.h>

#include "clearance/models/discrete_scas.h"
#include "clearance/models/model_registry.h"
#include "clearance/models/qtw_model.h"

namespace clearance::models {
namespace {

using Deriv = std::function<Eigen::VectorXd(const Eigen::VectorXd&)>;

// Classical fourth-order Runge-Kutta step.
Eigen::VectorXd Rk4(const Deriv& f, const Eigen::VectorXd& x, double h) {
  const Eigen::VectorXd k1 = f(x), k2 = f(x + 0.5 * h * k1), k3 = f(x + 0.5 * h * k2), k4 = f(x + h * k3);
  return x + h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
}

// Max |theta_discrete - theta_continuous| over a theta_cmd step of `step_rad` at QTW point `point`
// with the discrete law at rate_hz (plant integrated by RK4 at 1 kHz, commands held between samples).
double StepResponseError(const std::string& point, double rate_hz, double step_rad, double t_end_s) {
  auto model = MakeBuiltinModel("qtw");
  auto scas = MakeBuiltinScas("qtw", "baseline");
  const ParamVector p = model->OperatingPoint(point);
  const ClosedLoop cl = Close(*model, *scas, p);
  const StateSpace plant = model->Linearize(p);
  DiscreteScas law = DiscreteScas::PiRate(QtwScasConfig("baseline"), plant.input_names, rate_hz);
  const double h = 1e-3;
  const int sub = static_cast<int>(std::lround(1.0 / (rate_hz * h)));
  const int theta = plant.StateIndex("theta"), q = plant.StateIndex("q");
  Eigen::VectorXd w = Eigen::VectorXd::Zero(cl.system.num_inputs());
  w[0] = step_rad;
  Eigen::VectorXd xc = Eigen::VectorXd::Zero(cl.system.num_states());
  Eigen::VectorXd xd = Eigen::VectorXd::Zero(plant.num_states());
  const Deriv fc = [&](const Eigen::VectorXd& x) -> Eigen::VectorXd { return cl.system.a * x + cl.system.b * w; };
  double max_err = 0.0;
  const int steps = static_cast<int>(std::lround(t_end_s * rate_hz));
  for (int k = 0; k < steps; ++k) {
    SensorInputs s;
    s.value[0] = xd[theta];
    s.value[1] = xd[q];
    PilotInputs pi;
    pi.value[0] = step_rad;
    pi.value[1] = 0.0;  // throttle
    pi.schedule = p[QtwModel::kTilt];
    const ActuatorOutputs u = law.Step(s, pi);
    EXPECT_EQ(u.status, ScasStatus::kOk);
    Eigen::VectorXd uv(3);
    uv << u.command[0], u.command[1], u.command[2];
    const Deriv fd = [&](const Eigen::VectorXd& x) -> Eigen::VectorXd { return plant.a * x + plant.b * uv; };
    for (int i = 0; i < sub; ++i) {
      xd = Rk4(fd, xd, h);
      xc = Rk4(fc, xc, h);
    }
    max_err = std::max(max_err, std::abs(xd[theta] - xc[theta]));
  }
  return max_err;
}

TEST(DiscreteScas, AgreesWithTheContinuousLawAtHighRate) {
  const double step = 0.05;  // rad; commands stay far from the +/-100 % limits
  for (const std::string point : {"50", "30", "0"}) {
    const double err_1k = StepResponseError(point, 1000.0, step, 8.0);
    const double err_100 = StepResponseError(point, 100.0, step, 8.0);
    std::printf("point %s: max theta error %.3g rad at 1 kHz, %.3g rad at 100 Hz (step %.3g rad)\n", point.c_str(), err_1k, err_100, step);
    EXPECT_LT(err_1k, 0.003 * step) << point;   // within 0.3 % of the step at 1 kHz (measured ~0.1 %)
    EXPECT_LT(err_100, 0.025 * step) << point;  // within 2.5 % at 100 Hz (measured ~1 %)
    EXPECT_GT(err_100 / err_1k, 5.0) << point;  // first-order convergence in the sample period
  }
}

TEST(DiscreteScas, ClampsOutputsAndHoldsTheIntegrator) {
  PiRateScasConfig c = QtwScasConfig("baseline");
  DiscreteScas law = DiscreteScas::PiRate(c, QtwReferenceData().input_names, 100.0);
  EXPECT_EQ(law.sensor_names(), (std::vector<std::string>{"theta", "q"}));
  EXPECT_EQ(law.pilot_names(), (std::vector<std::string>{"theta_cmd", "d_th_CP"}));
  SensorInputs s;  // theta = 0, q = 0
  PilotInputs p;
  p.value[0] = 1.0;  // 1 rad error at tilt 30: u_CAS = -150 %, beyond -100 %
  p.value[1] = 250.0;  // throttle beyond +100 %
  p.schedule = 30.0;
  ActuatorOutputs u = law.Step(s, p);
  EXPECT_EQ(u.status, ScasStatus::kSaturated);
  EXPECT_EQ(u.command[0], -100.0);
  EXPECT_EQ(u.command[1], -100.0);
  EXPECT_EQ(u.command[2], 100.0);
  EXPECT_DOUBLE_EQ(u.u_cas, -150.0);
  EXPECT_TRUE(u.integrator_held);  // k_i e < 0 would push further below -100 %
  EXPECT_EQ(law.integrator(), 0.0);
  // A small error integrates normally: xi = e dt.
  p.value[0] = 0.01;
  p.value[1] = 0.0;
  u = law.Step(s, p);
  EXPECT_EQ(u.status, ScasStatus::kOk);
  EXPECT_FALSE(u.integrator_held);
  EXPECT_DOUBLE_EQ(law.integrator(), 0.01 / 100.0);
  EXPECT_DOUBLE_EQ(u.command[0], -150.0 * 0.01);  // output uses xi before the update
}

TEST(DiscreteScas, InvalidInputHoldsPreviousCommands) {
  DiscreteScas law = DiscreteScas::PiRate(QtwScasConfig("baseline"), QtwReferenceData().input_names, 100.0);
  SensorInputs s;
  PilotInputs p;
  p.value[0] = 0.02;
  p.schedule = 0.0;
  const ActuatorOutputs good = law.Step(s, p);
  const double xi = law.integrator();
  s.value[1] = std::nan("");
  const ActuatorOutputs bad = law.Step(s, p);
  EXPECT_EQ(bad.status, ScasStatus::kInvalidInput);
  EXPECT_EQ(bad.command, good.command);
  EXPECT_EQ(law.integrator(), xi);
  law.Reset();
  EXPECT_EQ(law.integrator(), 0.0);
}

TEST(DiscreteScas, StaticFeedbackIsMinusKxPlusCommand) {
  auto scas = MakeBuiltinScas("mh1000", "K4");
  const auto& cfg = dynamic_cast<const StaticFeedbackScas&>(*scas).config();
  DiscreteScas law = DiscreteScas::StaticFeedback(cfg, {"eta_e"}, 100.0);
  EXPECT_EQ(law.pilot_names(), (std::vector<std::string>{"eta_e_cmd"}));
  SensorInputs s;
  s.value = {1.0, 0.1, -0.2, 0.05};
  PilotInputs p;
  p.value[0] = 0.01;
  const ActuatorOutputs u = law.Step(s, p);
  const double expected = 0.01 - (0.00010855 * 1.0 + 0.091832 * 0.1 + 0.0153 * -0.2 + -0.0040438 * 0.05);
  EXPECT_NEAR(u.command[0], expected, 1e-15);
  EXPECT_EQ(u.status, ScasStatus::kOk);
  p.value[0] = 2.0;  // beyond the +/-30 deg elevon limit
  EXPECT_EQ(law.Step(s, p).status, ScasStatus::kSaturated);
}

TEST(DiscreteScas, RejectsBadConfiguration) {
  EXPECT_THROW(DiscreteScas::PiRate(QtwScasConfig("baseline"), {"a", "b"}, 100.0), std::invalid_argument);
  EXPECT_THROW(DiscreteScas::PiRate(QtwScasConfig("baseline"), QtwReferenceData().input_names, 0.0), std::invalid_argument);
  PiRateScasConfig c = QtwScasConfig("baseline");
  c.output_min = {0.0};
  EXPECT_THROW(DiscreteScas::PiRate(c, QtwReferenceData().input_names, 100.0), std::invalid_argument);
}

}  // namespace
}  // namespace clearance::models
