#pragma once
// Built-in models and their built-in SCAS laws ("qtw", "mh1000"), for `clearance models`.

#include <string>
#include <vector>

#include "clearance/models/aircraft_model.h"
#include "clearance/models/scas.h"

namespace clearance::models {

/// One registry entry.
struct BuiltinModelInfo {
  std::string name;                    ///< "qtw", "mh1000"
  std::string description;             ///< one line
  std::vector<std::string> scas;       ///< built-in law names ("baseline", "A".., "K1"..)
  std::vector<std::string> weights;    ///< built-in performance weight sets ("WP0", "WP1"), may be empty
  std::string default_scas;            ///< the law used when none is named
  /// Studies of the methods that need this model's own data: "mu.qtw_robustness" (QTW schedules
  /// and weight sets), "mu.parametric" and "probabilistic.mh1000" (MH1000 derivatives and gains).
  std::vector<std::string> studies;
};

/// All built-in models, in a stable order.
std::vector<BuiltinModelInfo> BuiltinModels();
/// True when the built-in model `model` offers `study` (BuiltinModelInfo::studies).
bool ModelOffers(const std::string& model, const std::string& study);
/// The built-in models offering `study`, comma-separated ("" when none), for error messages.
std::string ModelsOffering(const std::string& study);
/// A built-in model by name (a new immutable instance sharing the parsed data).
/// Throws std::invalid_argument listing the known names.
ModelPtr MakeBuiltinModel(const std::string& name);
/// A built-in law of a built-in model. Throws std::invalid_argument listing the known names.
ScasPtr MakeBuiltinScas(const std::string& model, const std::string& scas);

}  // namespace clearance::models
