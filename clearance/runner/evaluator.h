#pragma once
// The Evaluator interface: parameter vector -> per-criterion verdict and margin. Methods never
// know whether verdicts come from the linear model (ModelEvaluator) or from the rig
// (clearrig::rig::RigEvaluator), except polynomial and mu, which need model structure.

#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "clearance/results/records.h"

namespace clearance {

/// The verdicts of all criteria at one point.
struct Evaluation {
  std::vector<CriterionVerdict> verdicts;  ///< one per criterion, in criterion_names() order
  bool pass = false;                       ///< every criterion passed
  double min_margin = 0.0;                 ///< smallest margin over the criteria
  std::string fault;                       ///< rig fault text ("" when the point was judged)
};

/// Judges parameter points. Implementations say whether Evaluate may be called concurrently.
class Evaluator {
 public:
  Evaluator() = default;
  Evaluator(const Evaluator&) = delete;
  Evaluator& operator=(const Evaluator&) = delete;
  virtual ~Evaluator() = default;

  /// "model" or "rig".
  virtual std::string kind() const = 0;
  /// Criterion names, in verdict order.
  virtual const std::vector<std::string>& criterion_names() const = 0;
  /// True when Evaluate is safe to call from several threads at once.
  virtual bool thread_safe() const = 0;
  /// Judges the uncertain-parameter vector `u` (campaign parameter order). Throws
  /// std::invalid_argument for a malformed vector; model failures are verdicts, not exceptions.
  virtual Evaluation Evaluate(const Eigen::VectorXd& u) const = 0;
};

/// Fills pass and min_margin of `e` from its verdicts.
inline void Summarize(Evaluation* e) {
  e->pass = !e->verdicts.empty();
  e->min_margin = e->verdicts.empty() ? 0.0 : e->verdicts.front().margin;
  for (const auto& v : e->verdicts) {
    e->pass = e->pass && v.pass;
    e->min_margin = std::min(e->min_margin, v.margin);
  }
}

/// A SampleRecord for point `index` with uncertain values `u` and its evaluation.
inline SampleRecord ToSample(std::int64_t index, const Eigen::VectorXd& u, const Evaluation& e) {
  SampleRecord s;
  s.index = index;
  s.params.assign(u.data(), u.data() + u.size());
  s.verdicts = e.verdicts;
  s.pass = e.pass;
  s.min_margin = e.min_margin;
  return s;
}

}  // namespace clearance
