#include "clearance/runner/model_evaluator.h"

#include <cmath>

#include "clearance/lti/modal.h"

namespace clearance {

std::function<StateSpace(const std::string&, const Eigen::VectorXd&)> ModelWeights(const models::ModelPtr& model) {
  if (!model || !model->HasPerformanceWeights()) return {};
  return [model](const std::string& set, const Eigen::VectorXd& p) { return model->PerformanceWeightAt(set, p); };
}

ModelEvaluator::ModelEvaluator(const CampaignSpec& campaign, std::vector<CriterionPtr> criteria,
                               models::ScasPtr scas)
    : campaign_(&campaign),
      criteria_(criteria.empty() ? campaign.ModelCriteria() : std::move(criteria)),
      scas_(scas ? std::move(scas) : campaign.scas),
      weights_(ModelWeights(campaign.model)) {
  for (const auto& c : criteria_) {
    names_.push_back(c->name());
    needs_loop_ = needs_loop_ || c->needs_loop();
  }
}

Evaluation ModelEvaluator::Evaluate(const Eigen::VectorXd& u) const {
  if (u.size() != campaign_->space.size())
    throw std::invalid_argument("ModelEvaluator: expected " + std::to_string(campaign_->space.size()) +
                                " parameters, got " + std::to_string(u.size()));
  return EvaluateModelPoint(campaign_->ToModel(u));
}

Evaluation ModelEvaluator::EvaluateModelPoint(const Eigen::VectorXd& p) const {
  const models::ClosedLoop loop = models::Close(*campaign_->model, *scas_, p);
  LoopPoint point;
  point.poles = Eigenvalues(loop.system.a);
  point.loop = &loop;
  point.params = &p;
  if (weights_) point.weight = [&](const std::string& set) { return weights_(set, p); };
  point.command_input = campaign_->command_input;
  point.response_output = campaign_->response_output;
  point.error_output = campaign_->error_output;
  Evaluation e;
  e.verdicts.reserve(criteria_.size());
  for (const auto& c : criteria_) {
    CriterionVerdict v = c->Evaluate(point);
    if (std::isnan(v.margin)) v = {false, -1e300};
    e.verdicts.push_back(v);
  }
  Summarize(&e);
  return e;
}

}  // namespace clearance
