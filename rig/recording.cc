#include "rig/recording.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <stdexcept>

#include "rig/node_lifecycle.h"
#include "rig/plant_emulator.h"
#include "rig/scas_stepper.h"

namespace clearrig::rig {

const char* RunOutcomeName(RunOutcome o) {
  switch (o) {
    case RunOutcome::kCompleted: return "completed";
    case RunOutcome::kDiverged: return "diverged";
    case RunOutcome::kRigFault: return "rig_fault";
  }
  return "?";
}

std::string TraceGaps(const Recording& rec, uint64_t steps, bool final_answer) {
  const RunConfig& c = rec.config;
  const auto range = [](uint64_t a, uint64_t b) {
    return a == b ? "step " + std::to_string(a) : "steps " + std::to_string(a) + ".." + std::to_string(b);
  };
  // Sensor frames: exactly the published steps below `steps`, increasing.
  uint64_t expected = 0;
  for (uint64_t k = 0; k < steps; ++k) expected += FramePublishedAt(c, k) ? 1 : 0;
  const std::string present = " (" + std::to_string(rec.sensors.size()) + " of " + std::to_string(expected) + " present)";
  std::size_t i = 0;
  for (uint64_t k = 0; k < steps; ++k) {
    if (!FramePublishedAt(c, k)) continue;
    if (i < rec.sensors.size() && rec.sensors[i].step == k) {
      ++i;
      continue;
    }
    // Frame k missing: up to the next frame present (or the end of the run).
    const uint64_t next = i < rec.sensors.size() ? rec.sensors[i].step : steps;
    if (next <= k) return "sensor frame of step " + std::to_string(next) + " out of order or repeated" + present;
    uint64_t last = k;
    for (uint64_t j = k; j < next && j < steps; ++j) last = FramePublishedAt(c, j) ? j : last;
    return "sensor frames of " + range(k, last) + " missing" + present;
  }
  if (i < rec.sensors.size()) {
    return "sensor frame of step " + std::to_string(rec.sensors[i].step) + " beyond the " + std::to_string(steps) +
           " steps flown or repeated" + present;
  }
  // Actuator frames: one answer per sensor frame, same order.
  const std::size_t answers = rec.sensors.size() - (final_answer || rec.sensors.empty() ? 0 : 1);
  for (std::size_t j = 0; j < answers; ++j) {
    if (j < rec.actuators.size() && rec.actuators[j].step == rec.sensors[j].step) continue;
    std::size_t e = j;  // the missing run of answers ends before the frame the next answer answers
    const uint64_t next = j < rec.actuators.size() ? rec.actuators[j].step : UINT64_MAX;
    while (e + 1 < answers && rec.sensors[e + 1].step < next) ++e;
    return "actuator frames answering " + range(rec.sensors[j].step, rec.sensors[e].step) + " missing (" +
           std::to_string(std::min(rec.actuators.size(), answers)) + " of " + std::to_string(answers) + " answers present)";
  }
  if (rec.actuators.size() > rec.sensors.size() ||
      (rec.actuators.size() > answers && rec.actuators[answers].step != rec.sensors[answers].step)) {
    return "an actuator frame answers no sensor frame of the run (" + std::to_string(rec.actuators.size()) + " answers, " +
           std::to_string(rec.sensors.size()) + " frames)";
  }
  // Pilot commands: the one each frame names.
  std::size_t p = 0;
  for (const SensorSample& s : rec.sensors) {
    while (p < rec.pilots.size() && rec.pilots[p].step < s.pilot_step) ++p;
    if (p == rec.pilots.size() || rec.pilots[p].step != s.pilot_step) {
      return "pilot command of step " + std::to_string(s.pilot_step) + " (named by the sensor frame of step " +
             std::to_string(s.step) + ") missing";
    }
  }
  return "";
}

std::string JudgeRunEnd(Recording& rec, uint32_t plant_code, const std::string& plant_msg, uint64_t traced_steps) {
  // Plant fault codes other than diverged: no verdict, whatever arrived.
  if (plant_code != kFaultNone && plant_code != kFaultDiverged) return plant_msg;
  const bool diverged = plant_code == kFaultDiverged;
  if (!diverged && traced_steps != rec.config.num_steps) {
    return "trace incomplete: the plant's last block covers " + std::to_string(traced_steps) + " of " +
           std::to_string(rec.config.num_steps) + " steps";
  }
  if (const std::string gaps = TraceGaps(rec, traced_steps, !diverged); !gaps.empty()) {
    return "trace incomplete: " + gaps;
  }
  rec.outcome = diverged ? RunOutcome::kDiverged : RunOutcome::kCompleted;
  if (diverged) rec.message = plant_msg;
  return "";
}

Recording SimulateOffline(const RunConfig& config) {
  Recording rec;
  rec.config = config;
  ValidateRunConfig(rec.config);
  PlantEmulator plant;
  plant.Configure(rec.config);
  ScasStepper scas;
  scas.Configure(rec.config);
  PilotSample pilot;
  while (!plant.done()) {
    bool changed = false;
    pilot = plant.Pilot(changed);
    if (changed) rec.pilots.push_back(pilot);
    if (plant.PublishesFrame()) {
      SensorSample s;
      plant.Measure(s);
      rec.sensors.push_back(s);
      const ActuatorSample a = scas.Step(s, pilot);
      rec.actuators.push_back(a);
      plant.Command(a.u_cmd);
    } else {
      SensorSample unused;
      plant.Measure(unused);  // keeps the sensor delay line and freeze state identical
    }
    if (!plant.Advance()) {
      rec.outcome = RunOutcome::kDiverged;
      rec.message = "plant state diverged at step " + std::to_string(plant.step());
      break;
    }
  }
  return rec;
}

std::vector<ActuatorSample> ReplayScas(const Recording& rec) {
  ScasStepper scas;
  scas.Configure(rec.config);
  std::vector<ActuatorSample> out;
  out.reserve(rec.sensors.size());
  for (const auto& s : rec.sensors) {
    const PilotSample* pilot = nullptr;
    for (const auto& p : rec.pilots) {
      if (p.step == s.pilot_step) pilot = &p;
    }
    if (pilot == nullptr) {
      throw std::invalid_argument("recording: no pilot command for step " + std::to_string(s.pilot_step));
    }
    out.push_back(scas.Step(s, *pilot));
  }
  return out;
}

double MaxTraceDifference(const Recording& a, const Recording& b) {
  if (a.sensors.size() != b.sensors.size() || a.actuators.size() != b.actuators.size()) {
    return std::numeric_limits<double>::infinity();
  }
  double d = 0.0;
  for (size_t k = 0; k < a.sensors.size(); ++k) {
    const auto &s = a.sensors[k], &t = b.sensors[k];
    if (s.step != t.step) return std::numeric_limits<double>::infinity();
    for (int i = 0; i < kMaxStates; ++i) d = std::max(d, std::abs(s.x[static_cast<size_t>(i)] - t.x[static_cast<size_t>(i)]));
    for (int i = 0; i < kMaxOutputs; ++i) d = std::max(d, std::abs(s.y[static_cast<size_t>(i)] - t.y[static_cast<size_t>(i)]));
    for (int i = 0; i < kMaxInputs; ++i) d = std::max(d, std::abs(s.u_applied[static_cast<size_t>(i)] - t.u_applied[static_cast<size_t>(i)]));
  }
  for (size_t k = 0; k < a.actuators.size(); ++k) {
    if (a.actuators[k].step != b.actuators[k].step) return std::numeric_limits<double>::infinity();
    for (int i = 0; i < kMaxInputs; ++i) {
      d = std::max(d, std::abs(a.actuators[k].u_cmd[static_cast<size_t>(i)] - b.actuators[k].u_cmd[static_cast<size_t>(i)]));
    }
  }
  return d;
}

namespace {
template <class T>
bool SameBits(const T& a, const T& b) { return std::memcmp(&a, &b, sizeof(T)) == 0; }  // no padding in T
}  // namespace

bool BitIdentical(const Recording& a, const Recording& b) {
  if (a.sensors.size() != b.sensors.size() || a.actuators.size() != b.actuators.size()) return false;
  for (size_t k = 0; k < a.sensors.size(); ++k) {
    const SensorSample &s = a.sensors[k], &t = b.sensors[k];
    if (s.step != t.step || s.timestamp_sample_ns != t.timestamp_sample_ns ||
        s.pilot_step != t.pilot_step || s.num_outputs != t.num_outputs || s.valid_mask != t.valid_mask ||
        !SameBits(s.y, t.y) || !SameBits(s.x, t.x) || !SameBits(s.u_applied, t.u_applied)) {
      return false;
    }
  }
  for (size_t k = 0; k < a.actuators.size(); ++k) {
    const ActuatorSample &s = a.actuators[k], &t = b.actuators[k];
    if (s.step != t.step || s.num_inputs != t.num_inputs ||
        !SameBits(s.u_cmd, t.u_cmd) || !SameBits(s.e_theta, t.e_theta) ||
        !SameBits(s.integrator, t.integrator)) {
      return false;
    }
  }
  return true;
}

ClockOffsetBounds ClockOffset(const Recording& rec) {
  ClockOffsetBounds b;
  const bool lockstep = rec.config.mode == StepMode::kLockstep;
  const auto diff = [](uint64_t a, uint64_t s) { return static_cast<int64_t>(a - s); };  // modular: any order
  std::size_t si = 0;
  for (const ActuatorSample& a : rec.actuators) {
    while (si < rec.sensors.size() && rec.sensors[si].step < a.step) ++si;
    if (si == rec.sensors.size()) break;
    if (rec.sensors[si].step != a.step) continue;  // an answer to no recorded frame: no bound
    const int64_t up = diff(a.timestamp_ns, rec.sensors[si].timestamp_ns);
    b.hi_ns = b.valid ? std::min(b.hi_ns, up) : up;
    b.valid = true;
    if (lockstep && si + 1 < rec.sensors.size()) {
      const int64_t down = diff(a.timestamp_ns, rec.sensors[si + 1].timestamp_ns);
      b.lo_ns = b.has_lower ? std::max(b.lo_ns, down) : down;
      b.has_lower = true;
    }
  }
  return b;
}

}  // namespace clearrig::rig
