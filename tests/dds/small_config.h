#pragma once
// A small valid rig configuration (2 states, 1 input, every field set) shared by the conversion
// tests (tests/dds/convert_test.cc) and the DDS message fuzzer's seeds (tests/fuzz/).
#include <Eigen/Dense>

#include "rig/rig_types.h"

namespace clearrig::test {

inline rig::RunConfig SmallConfig() {
  rig::RunConfig c;
  c.run_id = 77;
  c.model_name = "qtw";
  c.point_name = "15";
  c.schedule_name = "baseline";
  c.tilt_deg = 15.0;
  c.params = {{"tilt_deg", 15.0}, {"clean", 0.0}};
  c.model.a = Eigen::MatrixXd{{-1.0, 0.5}, {0.25, -2.0}};
  c.model.b = Eigen::MatrixXd{{0.0}, {3.0}};
  c.model.c = Eigen::MatrixXd::Identity(2, 2);
  c.model.d = Eigen::MatrixXd::Zero(2, 1);
  c.model.state_names = {"q", "theta"};
  c.model.input_names = {"d_pwelv_CP"};
  c.model.output_names = {"q", "theta"};
  c.x0 = Eigen::Vector2d(0.01, -0.02);
  c.plant_rate_hz = 500.0;
  c.frame_divider = 2;
  c.num_steps = 1234;
  c.noise_seed = 99;
  c.sensors = {{0.001, 0.002, 0.0001, 3}, {0.0, 0.0, 0.0, 0}};
  c.actuators = {{-30.0, 40.0, 200.0}};
  c.faults = {{rig::FaultKind::kSensorBiasStep, 1, 100, 200, 0.05},
              {rig::FaultKind::kActuatorLoss, 0, 10, 0, 0.5}};
  c.manoeuvre = {rig::ManoeuvreKind::kDoublet, 0.04, 0.2, 0.7, 0.1, 3.0, 12.0};
  c.law.k_p = -150.0;
  c.law.k_i = -100.0;
  c.law.k_rate = {86.0};
  c.law.effector_inputs = {0};
  c.law.gain_names = {"k_ptheta", "k_itheta", "k_pwelv"};
  c.law.integrator_limit = 2.5;
  c.theta_output = 1;
  c.q_output = 0;
  return c;
}

}  // namespace clearrig::test
