#pragma once
// The plant emulator's physics, without any transport: exact ZOH discretisation of the linear
// plant, actuator position/rate limits and faults, sensor delay/bias/noise/quantisation/faults,
// and the pilot manoeuvre. rig-plant wraps it in a DDS loop; tests and the offline reference
// use it directly.

#include <array>
#include <cstdint>

#include <Eigen/Dense>

#include "clearance/lti/discretize.h"
#include "rig/rig_types.h"

namespace clearrig::rig {

/// theta command (rad) of manoeuvre `m` at time t_s (s). Pitch step: amplitude from start_s on;
/// doublet: +amplitude for duration_s, then -amplitude for duration_s, then 0; sweep: linear
/// chirp amplitude sin(2 pi (f0 t' + (f1 - f0) t'^2 / (2 duration))) for t' = t - start in
/// [0, duration], else 0. Real-time safe.
double ManoeuvreCommand(const Manoeuvre& m, double t_s) noexcept;

/// Standard normal variate number `k` of stream (seed, channel): counter-based (splitmix64 then
/// Box-Muller), so it does not depend on how many variates were drawn before. Real-time safe.
double NormalVariate(uint64_t seed, uint64_t k, uint64_t channel) noexcept;

/// True when the plant publishes the sensor frame of step `step` of a run flown with `config`
/// (every frame_divider-th step, none while a frame-drop fault is active). Real-time safe.
bool FramePublishedAt(const RunConfig& config, uint64_t step) noexcept;

/// The plant side of one rig run. Setup (Configure) may allocate and throw; every other method
/// is real-time safe: no allocation, no exception. Copyable value type.
class PlantEmulator {
 public:
  /// Discretises the plant at config.plant_rate_hz (exact ZOH) and resets to x0.
  /// Throws std::invalid_argument as ValidateRunConfig / DiscretizeZoh.
  void Configure(const RunConfig& config);

  /// The measured sensor frame at the current step (sensor models and faults applied) and the
  /// pilot command in force. Call once per step before Advance(). Real-time safe.
  void Measure(SensorSample& out) noexcept;
  /// The pilot command in force at the current step; `changed` is set when it differs from the
  /// previous step's (then it should be published with step = current step). Real-time safe.
  PilotSample Pilot(bool& changed) noexcept;
  /// True when the sensor frame of the current step is to be published (frame divider, frame
  /// drop fault). Real-time safe.
  bool PublishesFrame() const noexcept;
  /// Sets the actuator command (%) that answers the current frame; applied from this step on
  /// (subject to the frame-delay fault). Real-time safe.
  void Command(const std::array<double, kMaxInputs>& u_cmd) noexcept;
  /// Integrates one plant step with the actuator model and faults applied. Returns false when
  /// the state left the divergence bound (|x_i| > 1e6): the run ends as diverged. Real-time safe.
  bool Advance() noexcept;

  /// Current plant step k.
  uint64_t step() const { return step_; }
  /// True once step() reached the configured number of steps.
  bool done() const { return step_ >= config_.num_steps; }
  /// Current true state.
  const Eigen::VectorXd& x() const { return x_; }
  /// Actuator positions (%) applied over the last Advance().
  const std::array<double, kMaxInputs>& applied() const { return position_; }
  /// The configuration in use.
  const RunConfig& config() const { return config_; }
  /// The discretised plant.
  const clearance::DiscreteStateSpace& discrete() const { return plant_; }

 private:
  RunConfig config_;
  clearance::DiscreteStateSpace plant_;
  Eigen::VectorXd x_, x_next_, u_eff_, y_true_;
  uint64_t step_ = 0;
  int n_ = 0, m_ = 0, p_ = 0;
  std::array<double, kMaxInputs> command_{};    // latest command received
  std::array<double, kMaxInputs> position_{};   // actuator positions (%)
  std::array<std::array<double, kMaxInputs>, kMaxSensorDelay + 1> command_ring_{};  // frame delay
  std::array<std::array<double, kMaxOutputs>, kMaxSensorDelay + 1> y_ring_{};       // sensor delay
  std::array<double, kMaxOutputs> frozen_{};    // sensor freeze values
  std::array<bool, kMaxOutputs> frozen_set_{};
  std::array<double, kMaxOutputs> last_y_{};    // last measured values
  double last_theta_cmd_ = 0.0;
  bool pilot_started_ = false;
  uint64_t pilot_step_ = 0;
};

}  // namespace clearrig::rig
