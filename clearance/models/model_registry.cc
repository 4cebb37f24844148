#include "clearance/models/model_registry.h"

#include <algorithm>

#include <memory>
#include <stdexcept>

#include "clearance/models/mh1000_model.h"
#include "clearance/models/pi_rate_scas.h"
#include "clearance/models/qtw_model.h"
#include "clearance/models/static_feedback_scas.h"

namespace clearance::models {
namespace {

std::string Join(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

}  // namespace

std::vector<BuiltinModelInfo> BuiltinModels() {
  std::vector<BuiltinModelInfo> out;
  {
    BuiltinModelInfo qtw;
    qtw.name = "qtw";
    qtw.description = QtwModel().description();
    for (const auto& [name, unused] : QtwReferenceData().schedules) qtw.scas.push_back(name);
    for (const auto& [name, unused] : QtwReferenceData().weights) qtw.weights.push_back(name);
    qtw.default_scas = "baseline";
    qtw.studies = {"mu.qtw_robustness"};
    out.push_back(qtw);
  }
  {
    BuiltinModelInfo mh;
    mh.name = "mh1000";
    mh.description = Mh1000Model().description();
    for (const auto& [name, unused] : Mh1000ReferenceData().gains) mh.scas.push_back(name);
    mh.default_scas = "K4";
    mh.studies = {"mu.parametric", "probabilistic.mh1000"};
    out.push_back(mh);
  }
  return out;
}

bool ModelOffers(const std::string& model, const std::string& study) {
  for (const auto& m : BuiltinModels()) {
    if (m.name == model) return std::find(m.studies.begin(), m.studies.end(), study) != m.studies.end();
  }
  return false;
}

std::string ModelsOffering(const std::string& study) {
  std::string out;
  for (const auto& m : BuiltinModels()) {
    if (std::find(m.studies.begin(), m.studies.end(), study) == m.studies.end()) continue;
    out += (out.empty() ? "" : ", ") + m.name;
  }
  return out;
}

ModelPtr MakeBuiltinModel(const std::string& name) {
  if (name == "qtw") return std::make_shared<QtwModel>();
  if (name == "mh1000") return std::make_shared<Mh1000Model>();
  throw std::invalid_argument("unknown model '" + name + "' (built-in: qtw, mh1000)");
}

ScasPtr MakeBuiltinScas(const std::string& model, const std::string& scas) {
  if (model == "qtw") return std::make_shared<PiRateScas>(QtwScasConfig(scas));
  if (model == "mh1000") {
    const auto& gains = Mh1000ReferenceData().gains;
    auto it = gains.find(scas);
    if (it == gains.end()) {
      std::vector<std::string> known;
      for (const auto& [k, v] : gains) known.push_back(k);
      throw std::invalid_argument("mh1000: unknown SCAS '" + scas + "' (known: " + Join(known) + ")");
    }
    StaticFeedbackConfig c;
    c.name = scas;
    c.description = "MH1000 full-state feedback u = -K x, Table 4 gain " + scas;
    c.measured_outputs = {"V", "alpha", "q", "theta"};
    c.controlled_inputs = {"eta_e"};
    c.gain = it->second;
    c.output_min = {-0.5235987755982988};  // +/- 30 deg elevon (project assumption, rig only)
    c.output_max = {0.5235987755982988};
    return std::make_shared<StaticFeedbackScas>(c);
  }
  throw std::invalid_argument("unknown model '" + model + "' (built-in: qtw, mh1000)");
}

}  // namespace clearance::models
