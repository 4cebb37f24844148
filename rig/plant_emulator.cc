#include "rig/plant_emulator.h"

#include "clearance/criteria/manoeuvre.h"
#include "clearance/util/random.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace clearrig::rig {

double ManoeuvreCommand(const Manoeuvre& m, double t_s) noexcept {
  // The core's profiles (clearance/criteria/manoeuvre.h): the model side of a hil stage judges
  // the same command the rig's pilot flies.
  clearance::ManoeuvreSpec spec;
  switch (m.kind) {
    case ManoeuvreKind::kNone:
      return 0.0;
    case ManoeuvreKind::kPitchStep:
      spec.kind = clearance::ManoeuvreKind::kPitchStep;
      break;
    case ManoeuvreKind::kDoublet:
      spec.kind = clearance::ManoeuvreKind::kDoublet;
      spec.half_period_s = m.duration_s;
      break;
    case ManoeuvreKind::kSweep:
      spec.kind = clearance::ManoeuvreKind::kSweep;
      spec.duration_s = m.duration_s;
      spec.f0_hz = m.f0_hz;
      spec.f1_hz = m.f1_hz;
      break;
  }
  spec.amplitude_rad = m.amplitude_rad;
  return clearance::ManoeuvreCommand(spec, t_s - m.start_s);
}

double NormalVariate(uint64_t seed, uint64_t k, uint64_t channel) noexcept {
  // Box-Muller on two SplitMix64 draws of (seed, step, channel) (clearance/util/random.h).
  using clearance::SplitMix64;
  const uint64_t base = SplitMix64(seed ^ SplitMix64(k * 64 + channel));
  const uint64_t a = SplitMix64(base), b = SplitMix64(base + 1);
  const double u1 = (static_cast<double>(a >> 11) + 1.0) * 0x1.0p-53;  // (0, 1]
  const double u2 = static_cast<double>(b >> 11) * 0x1.0p-53;          // [0, 1)
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
}

void PlantEmulator::Configure(const RunConfig& config) {
  config_ = config;
  ValidateRunConfig(config_);
  plant_ = clearance::DiscretizeZoh(config_.model, config_.dt_s());
  n_ = config_.model.num_states();
  m_ = config_.model.num_inputs();
  p_ = config_.model.num_outputs();
  x_ = config_.x0;
  x_next_ = Eigen::VectorXd::Zero(n_);
  u_eff_ = Eigen::VectorXd::Zero(m_);
  y_true_ = Eigen::VectorXd::Zero(p_);
  step_ = 0;
  command_.fill(0.0);
  position_.fill(0.0);
  for (auto& r : command_ring_) r.fill(0.0);
  for (auto& r : y_ring_) r.fill(0.0);
  frozen_.fill(0.0);
  frozen_set_.fill(false);
  last_y_.fill(0.0);
  last_theta_cmd_ = 0.0;
  pilot_started_ = false;
  pilot_step_ = 0;
}

PilotSample PlantEmulator::Pilot(bool& changed) noexcept {
  const double t = static_cast<double>(step_) * config_.dt_s();
  const double cmd = ManoeuvreCommand(config_.manoeuvre, t);
  changed = !pilot_started_ || cmd != last_theta_cmd_;
  if (changed) {
    pilot_started_ = true;
    last_theta_cmd_ = cmd;
    pilot_step_ = step_;
  }
  PilotSample s;
  s.run_id = config_.run_id;
  s.step = pilot_step_;
  s.theta_cmd_rad = last_theta_cmd_;
  s.throttle_pct = config_.manoeuvre.throttle_pct;
  return s;
}

bool FramePublishedAt(const RunConfig& config, uint64_t step) noexcept {
  if (step % static_cast<uint64_t>(config.frame_divider) != 0) return false;
  for (const auto& f : config.faults) {
    if (f.kind == FaultKind::kFrameDrop && f.ActiveAt(step)) return false;
  }
  return true;
}

bool PlantEmulator::PublishesFrame() const noexcept { return FramePublishedAt(config_, step_); }

void PlantEmulator::Measure(SensorSample& out) noexcept {
  // True outputs y = C x + D u (u: positions applied over the previous step).
  for (int i = 0; i < m_; ++i) u_eff_(i) = position_[static_cast<size_t>(i)];
  y_true_.noalias() = plant_.c * x_;
  y_true_.noalias() += plant_.d * u_eff_;
  auto& slot = y_ring_[step_ % (kMaxSensorDelay + 1)];
  for (int i = 0; i < p_; ++i) slot[static_cast<size_t>(i)] = y_true_(i);
  out.run_id = config_.run_id;
  out.step = step_;
  out.timestamp_sample_ns = static_cast<uint64_t>(std::llround(static_cast<double>(step_) * 1e9 / config_.plant_rate_hz));
  out.pilot_step = pilot_step_;
  out.num_outputs = p_;
  out.valid_mask = 0;
  out.y.fill(0.0);
  for (int i = 0; i < p_; ++i) {
    const auto ui = static_cast<size_t>(i);
    const auto& s = config_.sensors[ui];
    const uint64_t d = std::min<uint64_t>(static_cast<uint64_t>(s.delay_steps), step_);
    double y = y_ring_[(step_ - d) % (kMaxSensorDelay + 1)][ui] + s.bias;
    if (s.noise_std > 0.0) y += s.noise_std * NormalVariate(config_.noise_seed, step_, ui);
    if (s.quantum > 0.0) y = s.quantum * std::round(y / s.quantum);
    bool valid = true;
    for (const auto& f : config_.faults) {
      if (f.channel != i || !f.ActiveAt(step_)) continue;
      switch (f.kind) {
        case FaultKind::kSensorBiasStep: y += f.value; break;
        case FaultKind::kSensorDropout: y = 0.0; valid = false; break;
        case FaultKind::kSensorNonfinite: y = std::numeric_limits<double>::quiet_NaN(); break;
        case FaultKind::kSensorFreeze:
          if (!frozen_set_[ui]) {
            frozen_[ui] = last_y_[ui];
            frozen_set_[ui] = true;
          }
          y = frozen_[ui];
          break;
        default: break;
      }
    }
    out.y[ui] = y;
    if (valid) out.valid_mask |= (1u << i);
    last_y_[ui] = y;
  }
  out.x.fill(0.0);
  for (int i = 0; i < n_; ++i) out.x[static_cast<size_t>(i)] = x_(i);
  out.u_applied = position_;
}

void PlantEmulator::Command(const std::array<double, kMaxInputs>& u_cmd) noexcept { command_ = u_cmd; }

bool PlantEmulator::Advance() noexcept {
  const double dt = config_.dt_s();
  // Frame-delay fault: the command used is the one received `delay` steps ago.
  command_ring_[step_ % (kMaxSensorDelay + 1)] = command_;
  uint64_t delay = 0;
  for (const auto& f : config_.faults) {
    if (f.kind == FaultKind::kFrameDelay && f.ActiveAt(step_)) delay = static_cast<uint64_t>(f.value);
  }
  delay = std::min(delay, step_);
  const auto& cmd = command_ring_[(step_ - delay) % (kMaxSensorDelay + 1)];
  for (int i = 0; i < m_; ++i) {
    const auto ui = static_cast<size_t>(i);
    const auto& a = config_.actuators[ui];
    bool stuck = false;
    double effectiveness = 1.0;
    for (const auto& f : config_.faults) {
      if (f.channel != i || !f.ActiveAt(step_)) continue;
      if (f.kind == FaultKind::kActuatorStuck) stuck = true;
      if (f.kind == FaultKind::kActuatorLoss) effectiveness *= f.value;
    }
    if (!stuck) {
      double target = std::clamp(cmd[ui], a.min_pct, a.max_pct);
      if (a.rate_limit > 0.0) {
        const double max_delta = a.rate_limit * dt;
        target = std::clamp(target, position_[ui] - max_delta, position_[ui] + max_delta);
      }
      position_[ui] = target;
    }
    u_eff_(i) = effectiveness * position_[ui];
  }
  x_next_.noalias() = plant_.a * x_;
  x_next_.noalias() += plant_.b * u_eff_;
  x_.swap(x_next_);
  ++step_;
  return x_.allFinite() && x_.cwiseAbs().maxCoeff() <= 1e6;
}

}  // namespace clearrig::rig
