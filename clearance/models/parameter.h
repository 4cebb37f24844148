#pragma once
// Uncertain / scheduling parameters of an aircraft model.

#include <limits>
#include <string>
#include <vector>

#include <Eigen/Dense>

namespace clearance::models {

/// A parameter vector, ordered as AircraftModel::parameters(). Values in the units of ParameterInfo.
using ParamVector = Eigen::VectorXd;

/// How a parameter is distributed for probabilistic methods.
enum class Distribution {
  kUniform,   ///< uniform on [lo, hi]
  kGaussian,  ///< normal(mean, sigma); [lo, hi] = mean +/- 3 sigma for box-based methods
  kFixed,     ///< not uncertain (a configuration switch or a constant); lo == hi == nominal
};

/// Returns "uniform", "gaussian" or "fixed".
const char* DistributionName(Distribution d);

/// Description of one model parameter. A plain value type.
struct ParameterInfo {
  std::string name;         ///< identifier used in campaign files, e.g. "tilt_deg", "mass_kg"
  std::string unit;         ///< SI unit or "-" (dimensionless), "deg", "1/rad"
  std::string description;  ///< one line for `clearance models`
  double nominal = 0.0;     ///< nominal value
  double lo = 0.0;          ///< lower end of the uncertainty box (uniform bound or mean - 3 sigma)
  double hi = 0.0;          ///< upper end of the uncertainty box (uniform bound or mean + 3 sigma)
  Distribution distribution = Distribution::kUniform;  ///< sampling law
  double mean = 0.0;        ///< Gaussian mean (== nominal); unused otherwise
  double sigma = 0.0;       ///< Gaussian standard deviation; 0 otherwise
  /// Hard validity limits checked by Linearize (physical meaning ends outside). The box [lo, hi]
  /// lies inside; amplified boxes (e.g. degradation factor rho > 1) may use the rest.
  double valid_min = -std::numeric_limits<double>::infinity();
  double valid_max = std::numeric_limits<double>::infinity();
};

/// Throws std::invalid_argument naming the parameter when p has the wrong size, a non-finite entry
/// or an entry outside [valid_min, valid_max]. `who` prefixes the message (model name).
void CheckParams(const std::string& who, const std::vector<ParameterInfo>& infos, const ParamVector& p);

/// Index of the named parameter in infos; throws std::invalid_argument listing the known names.
int FindParameter(const std::string& who, const std::vector<ParameterInfo>& infos, const std::string& name);

}  // namespace clearance::models
