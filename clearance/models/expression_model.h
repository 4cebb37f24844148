#pragma once
// User model: state-space matrices whose entries are muparser expressions of named parameters.

#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "clearance/models/aircraft_model.h"

namespace clearance::models {

/// Plain configuration of an expression model (campaign-file keys). Every matrix entry is an
/// expression string in the parameters, e.g. "-0.5 * rho * V^2 * S * C_ma / Iyy" or "1".
/// Parameter names must be identifiers ([A-Za-z_][A-Za-z0-9_]*); muparser functions (sin, sqrt,
/// exp, ...), operators (+ - * / ^) and constants (_pi, _e) are available.
struct ExpressionModelConfig {
  std::string name = "user";                 ///< model name
  std::string description;                   ///< one line
  std::vector<ParameterInfo> parameters;     ///< the named parameters (nominal, box, distribution)
  std::vector<std::string> state_names;      ///< n names
  std::vector<std::string> input_names;      ///< m names
  std::vector<std::string> output_names;     ///< p names; empty with empty c: outputs = states
  std::vector<std::vector<std::string>> a;   ///< n x n expressions
  std::vector<std::vector<std::string>> b;   ///< n x m expressions
  std::vector<std::vector<std::string>> c;   ///< p x n expressions; empty: C = I
  std::vector<std::vector<std::string>> d;   ///< p x m expressions; empty: D = 0
};

/// An AircraftModel evaluating compiled expressions. Expressions are parsed once at construction
/// (muparser bytecode) and evaluated on every Linearize. Linearize is thread-safe (it serialises
/// on an internal mutex: the parsers share one variable buffer).
class ExpressionModel final : public AircraftModel {
 public:
  /// Compiles every entry. Throws std::invalid_argument naming the matrix entry (0-based row and
  /// column, e.g. "A[1][2]") and its expression when it does not parse or uses an unknown
  /// parameter, and naming the field when dimensions or names are inconsistent.
  explicit ExpressionModel(ExpressionModelConfig config);
  ~ExpressionModel() override;

  const std::string& name() const override { return config_.name; }
  std::string description() const override { return config_.description; }
  const std::vector<ParameterInfo>& parameters() const override { return config_.parameters; }
  /// Evaluates every entry at p. Throws std::invalid_argument naming the parameter (bad p) or the
  /// entry and expression whose value is not finite.
  StateSpace Linearize(const ParamVector& p) const override;

 private:
  struct Entry;
  ExpressionModelConfig config_;
  std::vector<std::unique_ptr<Entry>> entries_;  ///< non-constant entries
  StateSpace constant_;                          ///< the matrices with constant entries filled in
  mutable std::mutex mutex_;
  mutable std::vector<double> vars_;             ///< muparser variable buffer (guarded by mutex_)
};

}  // namespace clearance::models
