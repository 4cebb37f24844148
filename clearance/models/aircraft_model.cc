#include "clearance/models/aircraft_model.h"

#include <stdexcept>

namespace clearance::models {

ParamVector AircraftModel::OperatingPoint(const std::string& point) const {
  throw std::invalid_argument(name() + ": unknown operating point '" + point + "' (model has none)");
}

StateSpace AircraftModel::PerformanceWeightAt(const std::string& set, const ParamVector&) const {
  throw std::logic_error(name() + ": no performance-weight sets (asked for '" + set + "')");
}

ParamVector AircraftModel::Nominal() const {
  const auto& infos = parameters();
  ParamVector p(static_cast<Eigen::Index>(infos.size()));
  for (std::size_t i = 0; i < infos.size(); ++i) p[static_cast<Eigen::Index>(i)] = infos[i].nominal;
  return p;
}

int AircraftModel::ParameterIndex(const std::string& parameter) const {
  return FindParameter(name(), parameters(), parameter);
}

ParamVector AircraftModel::With(const ParamVector& base, const std::map<std::string, double>& values) const {
  ParamVector p = base;
  for (const auto& [key, value] : values) p[ParameterIndex(key)] = value;
  return p;
}

}  // namespace clearance::models
