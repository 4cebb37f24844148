// The plant emulator's physics against analytic results (no transport).
#include <gtest/gtest.h>

#include <cmath>

#include "rig/plant_emulator.h"

using namespace clearrig;

namespace {

// x' = -2 x + 2 u, y = x: unit command gives x(t) = 1 - exp(-2 t) exactly at the samples (ZOH).
rig::RunConfig FirstOrder() {
  rig::RunConfig c;
  c.model.a = Eigen::MatrixXd::Constant(1, 1, -2.0);
  c.model.b = Eigen::MatrixXd::Constant(1, 1, 2.0);
  c.model.c = Eigen::MatrixXd::Identity(1, 1);
  c.model.d = Eigen::MatrixXd::Zero(1, 1);
  c.model.state_names = {"theta"};
  c.model.input_names = {"u"};
  c.model.output_names = {"theta"};
  c.law.k_rate = {0.0};
  c.law.effector_inputs = {0};
  c.plant_rate_hz = 100.0;
  c.num_steps = 100;
  return c;
}

TEST(PlantEmulator, zoh_step_matches_the_analytic_response) {
  rig::PlantEmulator p;
  p.Configure(FirstOrder());
  p.Command({1.0});
  for (int k = 1; k <= 100; ++k) {
    ASSERT_TRUE(p.Advance());
    EXPECT_NEAR(p.x()(0), 1.0 - std::exp(-2.0 * k * 0.01), 1e-14) << k;
  }
}

TEST(PlantEmulator, saturation_and_rate_limit_bound_the_position) {
  rig::RunConfig c = FirstOrder();
  c.actuators = {{-10.0, 10.0, 100.0}};  // +-10 %, 100 %/s = 1 % per 10 ms step
  rig::PlantEmulator p;
  p.Configure(c);
  p.Command({50.0});
  for (int k = 1; k <= 20; ++k) {
    p.Advance();
    EXPECT_NEAR(p.applied()[0], std::min(10.0, 1.0 * k), 1e-12) << k;
  }
}

TEST(PlantEmulator, sensor_delay_bias_and_quantisation) {
  rig::RunConfig c = FirstOrder();
  c.sensors = {{0.0, 0.5, 0.25, 3}};
  c.x0 = Eigen::VectorXd::Constant(1, 1.0);
  rig::PlantEmulator p;
  p.Configure(c);
  std::vector<double> truth;
  for (int k = 0; k < 10; ++k) {
    rig::SensorSample s;
    p.Measure(s);
    truth.push_back(p.x()(0));
    const double expected_raw = truth[static_cast<size_t>(std::max(0, k - 3))] + 0.5;
    EXPECT_DOUBLE_EQ(s.y[0], 0.25 * std::round(expected_raw / 0.25)) << k;
    p.Advance();
  }
}

TEST(PlantEmulator, noise_has_the_configured_standard_deviation_and_is_seeded) {
  double sum = 0, sum2 = 0;
  const int n = 20000;
  for (int k = 0; k < n; ++k) {
    const double v = rig::NormalVariate(7, static_cast<uint64_t>(k), 0);
    sum += v;
    sum2 += v * v;
  }
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 0.0, 0.03);
  EXPECT_NEAR(sd, 1.0, 0.03);
  EXPECT_EQ(rig::NormalVariate(7, 5, 1), rig::NormalVariate(7, 5, 1));
  EXPECT_NE(rig::NormalVariate(7, 5, 1), rig::NormalVariate(8, 5, 1));
}

TEST(PlantEmulator, manoeuvres_follow_their_definitions) {
  rig::Manoeuvre m;
  m.kind = rig::ManoeuvreKind::kDoublet;
  m.amplitude_rad = 0.1;
  m.start_s = 1.0;
  m.duration_s = 0.5;
  EXPECT_EQ(rig::ManoeuvreCommand(m, 0.99), 0.0);
  EXPECT_EQ(rig::ManoeuvreCommand(m, 1.2), 0.1);
  EXPECT_EQ(rig::ManoeuvreCommand(m, 1.7), -0.1);
  EXPECT_EQ(rig::ManoeuvreCommand(m, 2.1), 0.0);
  m.kind = rig::ManoeuvreKind::kSweep;
  m.f0_hz = 1.0;
  m.f1_hz = 1.0;
  m.duration_s = 10.0;
  EXPECT_NEAR(rig::ManoeuvreCommand(m, 1.25), 0.1, 1e-12);  // sin(2 pi * 0.25)
}

}  // namespace
