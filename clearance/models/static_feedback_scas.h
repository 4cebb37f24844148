#pragma once
// Static output feedback u_c = -K y + v (MH1000 Table 4 full-state gains are the case y = x).

#include <string>
#include <vector>

#include <Eigen/Dense>

#include "clearance/models/scas.h"

namespace clearance::models {

/// Plain configuration of a static output-feedback law (campaign-file keys).
struct StaticFeedbackConfig {
  std::string name = "static_feedback";     ///< law name
  std::string description;                  ///< one line
  std::vector<std::string> measured_outputs;   ///< plant outputs y fed back (units of the plant)
  std::vector<std::string> controlled_inputs;  ///< plant inputs u_c driven by the law
  Eigen::MatrixXd gain;                     ///< K, controlled_inputs x measured_outputs, u_c = -K y + v
  std::string rate_output = "q";            ///< plant output for ClosedLoop::control_to_rate (optional)
  // Discrete form only (the rig):
  std::vector<double> output_min;  ///< per plant input lower limit; empty: no limit
  std::vector<double> output_max;  ///< per plant input upper limit; empty: no limit
};

/// Throws std::invalid_argument naming the field when the configuration is inconsistent.
void ValidateStaticFeedbackConfig(const StaticFeedbackConfig& config);

/// Continuous static output feedback. Closed loop (states = plant states):
///   inputs  ["<u>_cmd" for each controlled input u (the v term), pass-through plant inputs...]
///   outputs [plant outputs..., plant inputs...]
/// `loop` (L = K C (sI - A)^-1 B_c) and `control_to_rate` exist when there is one controlled input.
class StaticFeedbackScas final : public Scas {
 public:
  /// Throws std::invalid_argument as ValidateStaticFeedbackConfig.
  explicit StaticFeedbackScas(StaticFeedbackConfig config);

  const std::string& name() const override { return config_.name; }
  std::string description() const override { return config_.description; }
  /// Throws std::invalid_argument when the plant lacks a named channel or the measured outputs
  /// have feedthrough from the controlled inputs.
  ClosedLoop Close(const AircraftModel& model, const StateSpace& plant, const ParamVector& p) const override;
  /// The configuration.
  const StaticFeedbackConfig& config() const { return config_; }

 private:
  StaticFeedbackConfig config_;
};

}  // namespace clearance::models
