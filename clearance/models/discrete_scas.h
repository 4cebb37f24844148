#pragma once
// Discrete form of the SCAS laws, the code rig-scas flies. Built from the same configuration
// structs (and the same gain schedule and law functions, pi_rate_law.h) as the continuous
// PiRateScas / StaticFeedbackScas used for analysis.
//
// Typical use in a real-time loop (rate_hz = 100):
//   DiscreteScas law = DiscreteScas::PiRate(QtwScasConfig("baseline"), plant_inputs, 100.0);  // setup: may throw
//   ...
//   SensorInputs s;  s.value[0] = theta_rad;  s.value[1] = q_rad_s;      // sensor_names() order
//   PilotInputs  p;  p.value[0] = theta_cmd_rad; p.value[1] = throttle_pct; // pilot_names() order
//   p.schedule = tilt_deg;  p.flag = clean;
//   ActuatorOutputs u = law.Step(s, p);   // real-time safe: no allocation, no throw, fixed time
//   // u.command[k] for actuator_names()[k] (= plant input k), u.status says what happened.

#include <array>
#include <string>
#include <vector>

#include "clearance/models/pi_rate_law.h"
#include "clearance/models/static_feedback_scas.h"

namespace clearance::models {

inline constexpr int kMaxSensors = 8;       ///< measured signals one law reads
inline constexpr int kMaxPilotInputs = 8;   ///< pilot / exogenous inputs one law reads
inline constexpr int kMaxActuators = 8;     ///< plant inputs one law commands

/// Measured plant outputs for one step, in DiscreteScas::sensor_names() order, plant units
/// (QTW / PI+rate: [theta rad, q rad/s]; static feedback: the measured_outputs).
struct SensorInputs {
  std::array<double, kMaxSensors> value{};  ///< sensor values
};

/// Pilot inputs for one step, in DiscreteScas::pilot_names() order (PI+rate: [command rad,
/// pass-through plant inputs...]; static feedback: ["<u>_cmd"..., pass-through...]).
struct PilotInputs {
  std::array<double, kMaxPilotInputs> value{};  ///< pilot values
  double schedule = 0.0;  ///< value of the schedule parameter (QTW: tilt_deg); ignored without schedule
  bool flag = false;      ///< the flag configuration (QTW: CLEAN); ignored without flag gains
};

/// What Step did.
enum class ScasStatus {
  kOk = 0,            ///< commands computed, none limited
  kSaturated = 1,     ///< at least one command hit its limit
  kInvalidInput = 2,  ///< a used sensor/pilot value was not finite: previous commands held, state frozen
};

/// Returns "ok", "saturated" or "invalid_input".
const char* ScasStatusName(ScasStatus status);

/// Actuator commands of one step, in DiscreteScas::actuator_names() order (= plant inputs).
struct ActuatorOutputs {
  std::array<double, kMaxActuators> command{};  ///< commands in plant-input units (QTW: % of authority)
  int count = 0;                      ///< number of valid entries in command
  ScasStatus status = ScasStatus::kOk;  ///< outcome
  bool integrator_held = false;       ///< anti-windup stopped the integrator this step
  double u_cas = 0.0;                 ///< PI+rate: the u_CAS signal (%), 0 for static feedback
};

/// A discrete SCAS with fixed-size state. Copyable and movable (a value type); Step() is
/// real-time safe: no allocation, no exception, bounded time. Not thread-safe (one owner).
class DiscreteScas {
 public:
  /// PI+rate law sampled at rate_hz: integrator by forward Euler, xi[k+1] = xi[k] + e[k] / rate_hz,
  /// with conditional-integration anti-windup (hold while a saturated effector would be driven
  /// further) and |xi| <= integrator_limit; commands clamped to output_min/max (default +/-100).
  /// plant_inputs: the plant's input names (the actuators, in order). Throws std::invalid_argument
  /// naming the field on bad configuration, unknown effector names or rate_hz <= 0.
  static DiscreteScas PiRate(const PiRateScasConfig& config, const std::vector<std::string>& plant_inputs,
                             double rate_hz);
  /// Static feedback u_c = -K y + v (memoryless, so the rate only sets dt), clamped to
  /// output_min/max when given. Throws std::invalid_argument as above.
  static DiscreteScas StaticFeedback(const StaticFeedbackConfig& config, const std::vector<std::string>& plant_inputs,
                                     double rate_hz);

  /// One control step. Real-time safe.
  ActuatorOutputs Step(const SensorInputs& sensors, const PilotInputs& pilot) noexcept;
  /// Zeroes the integrator and the held commands. Real-time safe.
  void Reset() noexcept;

  double rate_hz() const { return rate_hz_; }               ///< sample rate, Hz
  double integrator() const { return integrator_; }         ///< integral of the attitude error, rad s
  const std::vector<std::string>& sensor_names() const { return sensor_names_; }      ///< SensorInputs order
  const std::vector<std::string>& pilot_names() const { return pilot_names_; }        ///< PilotInputs order
  const std::vector<std::string>& actuator_names() const { return actuator_names_; }  ///< ActuatorOutputs order

 private:
  enum class Kind { kPiRate, kStatic };
  DiscreteScas(Kind kind, double rate_hz, PiRateSchedule schedule);

  Kind kind_;
  double rate_hz_;
  double dt_s_;
  PiRateSchedule schedule_;       // PI+rate only (read-only in Step)
  double integrator_limit_ = 0.0;
  int num_actuators_ = 0;
  int num_sensors_ = 0;
  int num_pilot_ = 0;
  // PI+rate: actuator k is effector effector_of_[k] (>= 0) or pass-through pilot input pilot_of_[k].
  std::array<int, kMaxActuators> effector_of_{};
  std::array<int, kMaxActuators> pilot_of_{};
  std::array<double, kMaxActuators * kMaxSensors> gain_{};  // static: row-major K per actuator (0 if not controlled)
  std::array<double, kMaxActuators> min_{};
  std::array<double, kMaxActuators> max_{};
  std::array<double, kMaxActuators> held_{};
  double integrator_ = 0.0;
  std::vector<std::string> sensor_names_, pilot_names_, actuator_names_;
};

}  // namespace clearance::models
