#pragma once
// User model: operating-point matrices interpolated piecewise-linearly along a scheduling parameter.

#include <string>
#include <vector>

#include <Eigen/Dense>

#include "clearance/models/aircraft_model.h"

namespace clearance::models {

/// One tabulated operating point.
struct TabulatedPoint {
  std::string name;       ///< point name (for --point), e.g. "V20"
  double schedule = 0.0;  ///< value of the scheduling parameter at this point
  Eigen::MatrixXd a;      ///< n x n
  Eigen::MatrixXd b;      ///< n x m
  Eigen::MatrixXd c;      ///< p x n; empty: C = I
  Eigen::MatrixXd d;      ///< p x m; empty: D = 0
};

/// Plain configuration of a tabulated model (campaign-file keys).
struct TabulatedModelConfig {
  std::string name = "user_table";          ///< model name
  std::string description;                  ///< one line
  std::string schedule_parameter = "sched"; ///< parameter name (identifier), e.g. "airspeed_mps"
  std::string schedule_unit = "-";          ///< its unit
  std::vector<TabulatedPoint> points;       ///< >= 1 point, strictly increasing schedule
  std::vector<std::string> state_names;     ///< n names
  std::vector<std::string> input_names;     ///< m names
  std::vector<std::string> output_names;    ///< p names; empty with empty c: outputs = states
};

/// An AircraftModel with a single parameter (the schedule, uniform over the table's range, nominal
/// at the first point) whose matrices are interpolated piecewise-linearly between points; at a
/// tabulated value it returns that point's matrices exactly. Immutable, thread-safe.
class TabulatedModel final : public AircraftModel {
 public:
  /// Throws std::invalid_argument naming the point and matrix on inconsistent dimensions,
  /// non-finite entries or a non-increasing schedule.
  explicit TabulatedModel(TabulatedModelConfig config);

  const std::string& name() const override { return config_.name; }
  std::string description() const override { return config_.description; }
  const std::vector<ParameterInfo>& parameters() const override { return params_; }
  /// Throws std::invalid_argument when the schedule value is not finite or outside the table.
  StateSpace Linearize(const ParamVector& p) const override;
  std::vector<std::string> OperatingPointNames() const override;
  ParamVector OperatingPoint(const std::string& point) const override;

 private:
  TabulatedModelConfig config_;
  std::vector<ParameterInfo> params_;
};

}  // namespace clearance::models
