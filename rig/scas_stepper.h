#pragma once
// The reference SCAS of the rig: the core's discrete PI + rate law (clearance/models/
// discrete_scas.h, the same code the analysis' continuous law shares its gain functions with),
// fed from sensor frames and pilot commands. No transport.

#include <limits>
#include <string>
#include <vector>

#include "clearance/models/discrete_scas.h"
#include "clearance/models/pi_rate_scas.h"
#include "rig/rig_types.h"

namespace clearrig::rig {

/// The core law configuration flown for `law` on a plant with inputs `input_names`: constant
/// gains (the schedule's values at the test point), effectors named by input, the limits.
/// Throws std::invalid_argument naming the field when inconsistent.
clearance::models::PiRateScasConfig CoreLawConfig(const ScasLaw& law,
                                                  const std::vector<std::string>& input_names,
                                                  const std::string& attitude_output,
                                                  const std::string& rate_output);

/// The rig law at parameter vector p of `model` from the core's continuous PI + rate law: gains
/// from its schedule (PiRateScas::GainsAt), effectors and limits from its configuration, the
/// throttle input = the first plant input that is not an effector. Throws std::invalid_argument
/// when an effector is not a plant input.
ScasLaw LawFromCore(const clearance::models::PiRateScas& scas,
                    const clearance::models::AircraftModel& model,
                    const clearance::models::ParamVector& p,
                    const std::vector<std::string>& input_names);

/// One SCAS run. Configure may allocate and throw; Step is real-time safe. Copyable.
class ScasStepper {
 public:
  /// Builds the discrete law at rate plant_rate_hz / frame_divider. Throws std::invalid_argument.
  void Configure(const RunConfig& config);
  /// Actuator frame answering sensor frame `s` with pilot command `pilot`. Real-time safe.
  ActuatorSample Step(const SensorSample& s, const PilotSample& pilot) noexcept;
  /// Law sample rate (Hz).
  double rate_hz() const { return law_.rate_hz(); }

 private:
  clearance::models::DiscreteScas law_ = clearance::models::DiscreteScas::PiRate(
      DefaultConfig(), {"u"}, 1.0);
  static clearance::models::PiRateScasConfig DefaultConfig();
  uint64_t run_id_ = 0;
  int m_ = 0;
  int theta_ = 0, q_ = 0;
  int throttle_pilot_ = -1;  // index in pilot_names() fed by the throttle stick
};

}  // namespace clearrig::rig
