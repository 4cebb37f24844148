#pragma once
// A-priori sample sizes of randomized algorithms (Tempo, Calafiore & Dabbene 2005, ch. 8-9)
// and the exact Clopper-Pearson confidence interval of an empirical probability.

#include <cstdint>

namespace clearance::prob {

/// Chernoff bound (Chernoff 1952; seed 000 Eq. 11): the smallest integer N with
/// N >= ln(2/delta) / (2 epsilon^2), natural logarithm. With N i.i.d. samples the empirical
/// probability is within epsilon of the true one with confidence at least 1 - delta.
/// Throws std::invalid_argument unless 0 < epsilon < 1 and 0 < delta < 1.
std::int64_t ChernoffSampleSize(double epsilon, double delta);

/// Log-over-log bound (Tempo, Bai & Dabbene 1997; seed 000 Eq. 7): the smallest integer N with
/// N >= ln(1/delta) / ln(1/(1-epsilon)). If a set has probability measure > epsilon, N samples
/// miss it with probability < delta. Throws std::invalid_argument unless both lie in (0, 1).
std::int64_t LogOverLogSampleSize(double epsilon, double delta);

/// The accuracy the Chernoff bound guarantees for N samples at confidence 1 - delta:
/// epsilon = sqrt(ln(2/delta) / (2 N)). Throws std::invalid_argument for N < 1 or delta
/// outside (0, 1).
double ChernoffAccuracy(std::int64_t num_samples, double delta);

/// A closed probability interval [lo, hi] in [0, 1].
struct ProbabilityInterval {
  double lo = 0.0;  ///< lower end
  double hi = 1.0;  ///< upper end
};

/// Exact (Clopper-Pearson 1934) two-sided interval for a binomial proportion with
/// `successes` out of `trials`, at `confidence` (e.g. 0.95): lo = I^-1_{alpha/2}(k, n-k+1),
/// hi = I^-1_{1-alpha/2}(k+1, n-k), alpha = 1 - confidence, with lo = 0 for k = 0 and hi = 1
/// for k = n. Throws std::invalid_argument for trials < 1, successes outside [0, trials] or
/// confidence outside (0, 1).
ProbabilityInterval ClopperPearson(std::int64_t successes, std::int64_t trials, double confidence);

/// Regularized incomplete beta function I_x(a, b) for a, b > 0, x in [0, 1], by the continued
/// fraction of Numerical Recipes 3rd ed. sec. 6.4 evaluated with the modified Lentz method.
/// Throws std::invalid_argument for a <= 0, b <= 0 or x outside [0, 1].
double RegularizedIncompleteBeta(double a, double b, double x);

/// Inverse of I_x(a, b) in x: the x in [0, 1] with I_x(a, b) = p, by safeguarded Newton
/// iteration inside a shrinking bisection bracket (absolute accuracy about 1e-15).
/// Throws std::invalid_argument for a <= 0, b <= 0 or p outside [0, 1].
double InverseRegularizedIncompleteBeta(double a, double b, double p);

}  // namespace clearance::prob
