#pragma once
// The analysis `clearance model show` prints: poles with modal data, margins, bandwidth,
// nominal performance (and robustness when the mu method is built in).

#include <map>
#include <string>

#include <nlohmann/json.hpp>

namespace clearance::cli {

/// What to analyse.
struct ModelQuery {
  std::string model;                     ///< built-in model name
  std::string point;                     ///< named operating point ("" = nominal)
  std::map<std::string, double> params;  ///< parameter overrides
  std::string scas;                      ///< law ("" = the model's default)
  std::string weights;                   ///< weight set ("" = no nominal performance)
};

/// The report as documented in docs/cli.md (keys open_loop.poles, closed_loop.poles,
/// closed_loop.stable, margins, bandwidth, nominal_performance.{value,peak_rad_s}).
/// Throws std::invalid_argument naming the field for unknown models, points, laws, weights or
/// parameters and out-of-range values.
nlohmann::json ModelReport(const ModelQuery& q);

}  // namespace clearance::cli
