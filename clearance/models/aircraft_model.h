#pragma once
// The common interface of every aircraft model (built-in or user-defined).

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "clearance/lti/state_space.h"
#include "clearance/models/parameter.h"

namespace clearance::models {

/// A linear(ised) aircraft model over named parameters: pi -> StateSpace(A(pi), B(pi), C, D).
/// Implementations are immutable after construction, hence safe to share between threads
/// (Linearize is const and re-entrant). Not copyable; hold by std::shared_ptr<const AircraftModel>.
class AircraftModel {
 public:
  AircraftModel() = default;
  AircraftModel(const AircraftModel&) = delete;
  AircraftModel& operator=(const AircraftModel&) = delete;
  virtual ~AircraftModel() = default;

  /// Registry name, e.g. "qtw", "mh1000", or the campaign's name for a user model.
  virtual const std::string& name() const = 0;
  /// One-line description for `clearance models`.
  virtual std::string description() const = 0;
  /// The parameters, in ParamVector order.
  virtual const std::vector<ParameterInfo>& parameters() const = 0;
  /// The linearised plant at p (states, inputs, outputs named). Throws std::invalid_argument naming
  /// the parameter when p is malformed, non-finite or out of its valid range.
  virtual StateSpace Linearize(const ParamVector& p) const = 0;

  /// Named operating points (QTW: "90".."0", "CLEAN"); empty when the model has none.
  virtual std::vector<std::string> OperatingPointNames() const { return {}; }
  /// The parameter vector of a named operating point (nominal values elsewhere).
  /// Throws std::invalid_argument naming the point when unknown.
  virtual ParamVector OperatingPoint(const std::string& point) const;

  /// True when the model carries performance-weight sets (QTW: WP0, WP1; seed 002).
  virtual bool HasPerformanceWeights() const { return false; }
  /// The performance weight W_S of weight set `set` at p, as a state space. Throws
  /// std::invalid_argument for an unknown set, std::logic_error when the model has none.
  virtual StateSpace PerformanceWeightAt(const std::string& set, const ParamVector& p) const;

  /// Nominal parameter vector.
  ParamVector Nominal() const;
  /// Index of a parameter; throws std::invalid_argument (listing known names) when unknown.
  int ParameterIndex(const std::string& parameter) const;
  /// `base` with the named entries replaced; throws std::invalid_argument on an unknown name.
  ParamVector With(const ParamVector& base, const std::map<std::string, double>& values) const;
};

/// Shared, immutable model handle.
using ModelPtr = std::shared_ptr<const AircraftModel>;

}  // namespace clearance::models
