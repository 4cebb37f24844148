#pragma once
// A parsed, validated campaign: model, control law, uncertain parameters, criteria and the
// ordered method stages. See docs/campaign.md for the file format.

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "clearance/campaign/rig_section.h"
#include "clearance/criteria/criterion.h"
#include "clearance/models/aircraft_model.h"
#include "clearance/models/scas.h"
#include "clearance/results/parameter_space.h"
#include "clearance/results/records.h"
#include "clearance/util/yaml_view.h"

namespace clearance {

/// One method stage as written in the campaign; the method parses `node` (its settings).
struct StageSpec {
  std::string name;    ///< unique stage name
  MethodKind kind = MethodKind::kNominal;  ///< method family
  YamlView node;       ///< the whole stage map (name and method already consumed)
};

/// A validated campaign. Copyable (models, laws and criteria are shared immutable handles).
struct CampaignSpec {
  std::string name;           ///< campaign name
  std::string description;    ///< free text
  std::string file;           ///< source path
  std::string text;           ///< full text as read (stored with the results)
  std::string hash;           ///< HashCampaignText(text)
  std::uint64_t seed = 1;     ///< random seed of every randomized method
  double confidence = 0.95;   ///< confidence level of reported intervals
  models::ModelPtr model;     ///< the aircraft model
  models::ScasPtr scas;       ///< the control law under clearance
  std::string scas_name;      ///< its name
  std::string model_name;     ///< builtin name or user model name
  bool builtin_model = true;  ///< false for a user model (model: {expression | tabulated: ...})
  Eigen::VectorXd base;       ///< full model parameter vector for everything not uncertain
  results::ParameterSpace space; ///< the uncertain parameters, in stage vector order
  std::vector<int> model_index;  ///< model parameter index of each uncertain parameter
  std::vector<std::string> units;  ///< unit of each uncertain parameter
  std::vector<CriterionPtr> criteria;  ///< the clearance criteria
  std::vector<StageSpec> stages;       ///< the method stages, in order
  RigSection rig;                      ///< the `rig:` section, parsed (defaults when absent)
  std::string command_input;    ///< closed-loop command input used by time-domain criteria
  std::string response_output;  ///< closed-loop attitude output
  std::string error_output;     ///< closed-loop tracking-error output ("" when none)

  /// The full model vector for uncertain values `u` (size space.size()).
  Eigen::VectorXd ToModel(const Eigen::VectorXd& u) const;
  /// Names of the uncertain parameters.
  std::vector<std::string> ParameterNames() const;
  /// Names of the criteria.
  std::vector<std::string> CriterionNames() const;
  /// The criteria judged on the linear model by every stage: all but those judged only on a
  /// hil stage's manoeuvres (doublet_response, frequency_response).
  std::vector<CriterionPtr> ModelCriteria() const;
  /// Names of ModelCriteria().
  std::vector<std::string> ModelCriterionNames() const;
  /// Index of a criterion by name; throws std::out_of_range.
  int CriterionIndex(const std::string& criterion) const;
};

/// Parses and validates campaign text (does not run anything and does not build the methods).
/// Throws InputError naming file:line:column and the field for every problem.
CampaignSpec ParseCampaign(const std::string& text, const std::string& file);
/// Reads and parses a campaign file. Throws InputError (also when the file cannot be read).
CampaignSpec LoadCampaign(const std::string& path);
/// The largest campaign file LoadCampaign reads (bytes); a larger one is an InputError.
inline constexpr std::uintmax_t kMaxCampaignBytes = 16u * 1024u * 1024u;

}  // namespace clearance
