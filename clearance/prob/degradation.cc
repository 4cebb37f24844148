#include "clearance/prob/degradation.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace clearance::prob {

double DegradationCurve::ProbabilityAt(int c, double rho) const {
  if (points.empty()) throw std::out_of_range("degradation curve is empty");
  auto prob = [c](const DegradationPoint& p) {
    if (c == -1) return p.result.all.probability;
    if (c < 0 || static_cast<std::size_t>(c) >= p.result.criteria.size()) {
      throw std::out_of_range("criterion index " + std::to_string(c) + " out of range");
    }
    return p.result.criteria[static_cast<std::size_t>(c)].probability;
  };
  if (rho < points.front().rho || rho > points.back().rho) {
    throw std::out_of_range("rho " + std::to_string(rho) + " outside the computed curve");
  }
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (points[i].rho == rho) return prob(points[i]);
    if (i + 1 < points.size() && points[i + 1].rho > rho) {
      const double t = (rho - points[i].rho) / (points[i + 1].rho - points[i].rho);
      return (1.0 - t) * prob(points[i]) + t * prob(points[i + 1]);
    }
  }
  return prob(points.back());
}

DegradationCurve ComputeDegradation(const ParameterSpace& space, const DegradationOptions& options,
                                    const EvaluatorFactory& factory) {
  if (options.rhos.empty()) throw std::invalid_argument("degradation: rho list is empty");
  std::vector<double> rhos = options.rhos;
  std::sort(rhos.begin(), rhos.end());
  const ParameterSpace base = space.FrozenAtNominal(options.frozen);
  DegradationCurve curve;
  for (double rho : rhos) {
    if (!(rho >= 0.0)) throw std::invalid_argument("degradation: rho must be >= 0");
    DegradationPoint p;
    p.rho = rho;
    p.result = RunRsra(base.Amplified(options.amplified, rho), options.rsra, factory);
    curve.points.push_back(std::move(p));
  }
  return curve;
}

double DegradationMeasure(double rho1, double p1, double rho2, double p2, double min_dp) {
  if (!(min_dp > 0.0)) throw std::invalid_argument("degradation measure: min_dp must be > 0");
  return std::abs(rho2 - rho1) / std::max(std::abs(p2 - p1), min_dp);
}

Selection SelectBestGain(const std::vector<CandidateProbabilities>& candidates, const SelectionWeights& w) {
  if (candidates.empty()) throw std::invalid_argument("selection: no candidate gains");
  if (w.rho1 == w.rho2) throw std::invalid_argument("selection: rho1 and rho2 must differ");
  Selection sel;
  for (const CandidateProbabilities& c : candidates) {
    CandidateScore s;
    s.name = c.name;
    s.p_w = w.w1 * c.p_stability + w.w2 * c.p_performance;
    s.dp_stability = DegradationMeasure(w.rho1, c.p_stability_rho1, w.rho2, c.p_stability_rho2, c.min_dp);
    s.dp_performance = DegradationMeasure(w.rho1, c.p_performance_rho1, w.rho2, c.p_performance_rho2, c.min_dp);
    s.dp_w = w.w1_tilde * s.dp_stability + w.w2_tilde * s.dp_performance;
    s.p_tot = s.p_w + s.dp_w;
    sel.scores.push_back(s);
  }
  for (std::size_t i = 0; i < sel.scores.size(); ++i) {
    if (sel.best < 0 || sel.scores[i].p_tot > sel.scores[static_cast<std::size_t>(sel.best)].p_tot) {
      sel.best = static_cast<int>(i);
    }
  }
  return sel;
}

}  // namespace clearance::prob
