#pragma once
// Building a rig run configuration for a test point of a core model and law.

#include <string>

#include "clearance/models/aircraft_model.h"
#include "clearance/models/pi_rate_scas.h"
#include "rig/rig_types.h"

namespace clearrig::rig {

/// Run configuration flying `scas` on `model` at parameter vector p: the plant linearised at p,
/// the law's gains at p (LawFromCore), theta/q sensor channels from the law's attitude/rate
/// outputs, parameters by name, tilt_deg when the model has it. Rates, manoeuvre, sensors,
/// actuators and faults keep their defaults for the caller to set. Throws std::invalid_argument
/// when the plant lacks a channel the law needs or exceeds the IDL bounds.
RunConfig PointConfig(const clearance::models::AircraftModel& model,
                      const clearance::models::PiRateScas& scas,
                      const clearance::models::ParamVector& p, const std::string& point_name);

}  // namespace clearrig::rig
