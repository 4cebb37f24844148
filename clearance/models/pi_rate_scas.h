#pragma once
// Continuous form of the PI+rate law (pi_rate_law.h) closing the loop around a plant.

#include "clearance/models/pi_rate_law.h"
#include "clearance/models/scas.h"

namespace clearance::models {

/// Continuous gain-scheduled PI+rate SCAS. Controller state: the integral of the attitude error.
/// Closed loop (states: plant states, then "xi_e_theta"):
///   inputs  [command_input, pass-through plant inputs..., "u_cas_dist"]
///   outputs [plant outputs..., "e_theta", "u_cas", plant inputs...]
class PiRateScas final : public Scas {
 public:
  /// Throws std::invalid_argument as ValidatePiRateConfig.
  explicit PiRateScas(PiRateScasConfig config);

  const std::string& name() const override { return config_.name; }
  std::string description() const override { return config_.description; }
  /// Throws std::invalid_argument when the plant lacks an effector/attitude/rate channel, when the
  /// measured outputs have feedthrough, or when the model lacks the schedule/flag parameter.
  ClosedLoop Close(const AircraftModel& model, const StateSpace& plant, const ParamVector& p) const override;

  /// Gains at parameter vector p of `model` (reads schedule_parameter and flag_parameter).
  PiRateGains GainsAt(const AircraftModel& model, const ParamVector& p) const;
  /// The configuration (the same one DiscreteScas is built from).
  const PiRateScasConfig& config() const { return config_; }
  /// The schedule.
  const PiRateSchedule& schedule() const { return schedule_; }

 private:
  PiRateScasConfig config_;
  PiRateSchedule schedule_;
};

}  // namespace clearance::models
