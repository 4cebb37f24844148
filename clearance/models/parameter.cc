#include "clearance/models/parameter.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace clearance::models {

const char* DistributionName(Distribution d) {
  switch (d) {
    case Distribution::kUniform: return "uniform";
    case Distribution::kGaussian: return "gaussian";
    case Distribution::kFixed: return "fixed";
  }
  return "unknown";
}

void CheckParams(const std::string& who, const std::vector<ParameterInfo>& infos, const ParamVector& p) {
  if (p.size() != static_cast<Eigen::Index>(infos.size())) {
    throw std::invalid_argument(who + ": parameter vector has " + std::to_string(p.size()) +
                                " entries, expected " + std::to_string(infos.size()));
  }
  for (std::size_t i = 0; i < infos.size(); ++i) {
    const double v = p[static_cast<Eigen::Index>(i)];
    const ParameterInfo& info = infos[i];
    if (!std::isfinite(v)) throw std::invalid_argument(who + ": parameter '" + info.name + "' is not finite");
    if (v < info.valid_min || v > info.valid_max) {
      std::ostringstream os;
      os << who << ": parameter '" << info.name << "' = " << v << " is outside its valid range ["
         << info.valid_min << ", " << info.valid_max << "] " << info.unit;
      throw std::invalid_argument(os.str());
    }
  }
}

int FindParameter(const std::string& who, const std::vector<ParameterInfo>& infos, const std::string& name) {
  for (std::size_t i = 0; i < infos.size(); ++i) {
    if (infos[i].name == name) return static_cast<int>(i);
  }
  std::string known;
  for (const auto& info : infos) known += (known.empty() ? "" : ", ") + info.name;
  throw std::invalid_argument(who + ": unknown parameter '" + name + "' (known: " + known + ")");
}

}  // namespace clearance::models
