#pragma once
// Probability degradation function (seed 000 Eq. 21, Figs. 1-2), the degradation measure
// (Eq. 24) and the best-gain selection criterion (Eqs. 23 and 25).

#include <string>
#include <vector>

#include "clearance/prob/rsra.h"

namespace clearance::prob {

/// Settings of one degradation curve. Plain data.
struct DegradationOptions {
  std::vector<double> rhos;      ///< amplification factors, e.g. 0, 0.125, ..., 1.5
  std::vector<int> amplified;    ///< parameter indices whose intervals are scaled by rho (Eq. 21)
  std::vector<int> frozen;       ///< parameter indices fixed at nominal (seed 000: the aero data)
  RsraOptions rsra;              ///< N, seed, jobs, criteria; the same seed at every rho
};

/// One point of a degradation curve.
struct DegradationPoint {
  double rho = 0.0;    ///< amplification factor
  RsraResult result;   ///< RSRA/RPRA outcome at this rho
};

/// Probabilities of every criterion over rho.
struct DegradationCurve {
  std::vector<DegradationPoint> points;  ///< ascending rho
  /// Empirical probability of criterion `c` (index into the criteria; -1 = "all") at `rho`,
  /// linearly interpolated between computed points. Throws std::out_of_range when rho lies
  /// outside the computed range or c is invalid.
  double ProbabilityAt(int c, double rho) const;
};

/// Evaluates RSRA at every rho on the space with `frozen` fixed and `amplified` scaled by rho.
/// Every rho reuses the same sample indices, so the uniforms behind each sample are common to
/// all rho (common random numbers) and the curve is free of independent sampling noise between
/// points. Throws as RunRsra and std::invalid_argument for an empty or negative rho list.
DegradationCurve ComputeDegradation(const ParameterSpace& space, const DegradationOptions& options,
                                    const EvaluatorFactory& factory);

/// Degradation measure of seed 000 Eq. 24: |(rho2 - rho1) / (P(rho2) - P(rho1))|. Large values
/// mean a flat curve (little degradation). The probability difference is floored at
/// `min_dp` (use 1/N: the resolution of an empirical probability) so a flat curve gives a
/// finite value (rho2 - rho1) / min_dp. Throws std::invalid_argument for min_dp <= 0.
double DegradationMeasure(double rho1, double p1, double rho2, double p2, double min_dp);

/// User weights of Eq. 23 (seed 000 values as defaults).
struct SelectionWeights {
  double w1 = 0.7;         ///< weight of P_RSRA
  double w2 = 0.3;         ///< weight of P_RPRA
  double w1_tilde = 0.07;  ///< weight of Delta P_RSRA
  double w2_tilde = 0.03;  ///< weight of Delta P_RPRA
  double rho1 = 0.75;      ///< lower amplification of Eq. 24
  double rho2 = 1.25;      ///< upper amplification of Eq. 24
};

/// Inputs of the selection for one candidate gain; probabilities as fractions in [0, 1].
struct CandidateProbabilities {
  std::string name;                ///< candidate name, e.g. "K4"
  double p_stability = 0.0;        ///< P_RSRA at rho = 1 (full uncertainty)
  double p_performance = 0.0;      ///< P_RPRA at rho = 1
  double p_stability_rho1 = 0.0;   ///< P_RSRA(rho1) from the degradation curve
  double p_stability_rho2 = 0.0;   ///< P_RSRA(rho2)
  double p_performance_rho1 = 0.0; ///< P_RPRA(rho1)
  double p_performance_rho2 = 0.0; ///< P_RPRA(rho2)
  double min_dp = 1e-4;            ///< probability resolution for Eq. 24 (1/N of the curve)
};

/// Selection figures of one candidate (seed 000 Table 5 columns).
struct CandidateScore {
  std::string name;           ///< candidate name
  double p_w = 0.0;           ///< weighted probability w1 P_RSRA + w2 P_RPRA (fraction)
  double dp_stability = 0.0;  ///< Delta P_RSRA (Eq. 24)
  double dp_performance = 0.0;///< Delta P_RPRA
  double dp_w = 0.0;          ///< w1~ Delta P_RSRA + w2~ Delta P_RPRA
  double p_tot = 0.0;         ///< P_W + Delta P_W, the objective of Eq. 25
};

/// Result of the selection.
struct Selection {
  std::vector<CandidateScore> scores;  ///< one per candidate, input order
  int best = -1;                       ///< index of arg max p_tot (first on ties)
};

/// Eq. 23/25 over the candidates. Throws std::invalid_argument for no candidates or rho2 == rho1.
Selection SelectBestGain(const std::vector<CandidateProbabilities>& candidates, const SelectionWeights& weights);

}  // namespace clearance::prob
