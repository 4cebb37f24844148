#pragma once
// The in-process evaluator: builds the linear model at a point, closes the loop with the SCAS
// and judges every criterion. Thread-safe (everything it holds is immutable).

#include <functional>
#include <string>
#include <vector>

#include "clearance/campaign/campaign.h"
#include "clearance/criteria/criterion.h"
#include "clearance/runner/evaluator.h"

namespace clearance {

/// Named performance weight W_S of a model at a full parameter vector
/// (AircraftModel::PerformanceWeightAt; the function holds the model), or an empty function
/// when the model has no weight sets.
std::function<StateSpace(const std::string&, const Eigen::VectorXd&)> ModelWeights(const models::ModelPtr& model);

/// Judges points on the linear closed loop.
class ModelEvaluator final : public Evaluator {
 public:
  /// Evaluates `criteria` (default: the campaign's model criteria, CampaignSpec::ModelCriteria)
  /// on the campaign's model and law.
  explicit ModelEvaluator(const CampaignSpec& campaign, std::vector<CriterionPtr> criteria = {},
                          models::ScasPtr scas = nullptr);

  std::string kind() const override { return "model"; }
  const std::vector<std::string>& criterion_names() const override { return names_; }
  bool thread_safe() const override { return true; }
  Evaluation Evaluate(const Eigen::VectorXd& u) const override;
  /// Judges a full model parameter vector (not only the uncertain part).
  Evaluation EvaluateModelPoint(const Eigen::VectorXd& p) const;

 private:
  const CampaignSpec* campaign_;
  std::vector<CriterionPtr> criteria_;
  models::ScasPtr scas_;
  std::vector<std::string> names_;
  bool needs_loop_ = false;
  std::function<StateSpace(const std::string&, const Eigen::VectorXd&)> weights_;
};

}  // namespace clearance
