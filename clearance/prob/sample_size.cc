#include "clearance/prob/sample_size.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace clearance::prob {
namespace {

void CheckOpenUnit(double v, const char* name) {
  if (!(v > 0.0 && v < 1.0)) {
    throw std::invalid_argument(std::string(name) + " must lie in (0, 1), got " + std::to_string(v));
  }
}

// Smallest integer >= v, robust to v being an integer up to rounding noise.
std::int64_t CeilTight(double v) {
  const double r = std::round(v);
  if (std::abs(v - r) <= 1e-9 * std::max(1.0, std::abs(v))) return static_cast<std::int64_t>(r);
  return static_cast<std::int64_t>(std::ceil(v));
}

// Continued fraction for I_x(a,b), modified Lentz (Numerical Recipes 3rd ed., Beta::betacf).
double BetaContinuedFraction(double a, double b, double x) {
  constexpr double kFpMin = std::numeric_limits<double>::min() / std::numeric_limits<double>::epsilon();
  constexpr double kEps = std::numeric_limits<double>::epsilon();
  const double qab = a + b;
  const double qap = a + 1.0;
  const double qam = a - 1.0;
  double c = 1.0;
  double d = 1.0 - qab * x / qap;
  if (std::abs(d) < kFpMin) d = kFpMin;
  d = 1.0 / d;
  double h = d;
  // Converges in O(sqrt(max(a, b))) terms; the cap is generous for a, b up to ~1e8.
  for (int m = 1; m < 100000; ++m) {
    const double m2 = 2.0 * m;
    double aa = m * (b - m) * x / ((qam + m2) * (a + m2));
    d = 1.0 + aa * d;
    if (std::abs(d) < kFpMin) d = kFpMin;
    c = 1.0 + aa / c;
    if (std::abs(c) < kFpMin) c = kFpMin;
    d = 1.0 / d;
    h *= d * c;
    aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2));
    d = 1.0 + aa * d;
    if (std::abs(d) < kFpMin) d = kFpMin;
    c = 1.0 + aa / c;
    if (std::abs(c) < kFpMin) c = kFpMin;
    d = 1.0 / d;
    const double del = d * c;
    h *= del;
    if (std::abs(del - 1.0) <= kEps) break;
  }
  return h;
}

double LogBetaPrefactor(double a, double b, double x) {
  return std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) + b * std::log1p(-x);
}

}  // namespace

std::int64_t ChernoffSampleSize(double epsilon, double delta) {
  CheckOpenUnit(epsilon, "epsilon");
  CheckOpenUnit(delta, "delta");
  return CeilTight(std::log(2.0 / delta) / (2.0 * epsilon * epsilon));
}

std::int64_t LogOverLogSampleSize(double epsilon, double delta) {
  CheckOpenUnit(epsilon, "epsilon");
  CheckOpenUnit(delta, "delta");
  return CeilTight(std::log(1.0 / delta) / -std::log1p(-epsilon));
}

double ChernoffAccuracy(std::int64_t num_samples, double delta) {
  if (num_samples < 1) throw std::invalid_argument("num_samples must be >= 1");
  CheckOpenUnit(delta, "delta");
  return std::sqrt(std::log(2.0 / delta) / (2.0 * static_cast<double>(num_samples)));
}

double RegularizedIncompleteBeta(double a, double b, double x) {
  if (!(a > 0.0) || !(b > 0.0)) throw std::invalid_argument("incomplete beta: a and b must be > 0");
  if (!(x >= 0.0 && x <= 1.0)) throw std::invalid_argument("incomplete beta: x must lie in [0, 1]");
  if (x == 0.0) return 0.0;
  if (x == 1.0) return 1.0;
  const double front = std::exp(LogBetaPrefactor(a, b, x));
  // Use the symmetry I_x(a,b) = 1 - I_{1-x}(b,a) where the fraction converges fastest.
  if (x < (a + 1.0) / (a + b + 2.0)) return front * BetaContinuedFraction(a, b, x) / a;
  return 1.0 - front * BetaContinuedFraction(b, a, 1.0 - x) / b;
}

double InverseRegularizedIncompleteBeta(double a, double b, double p) {
  if (!(a > 0.0) || !(b > 0.0)) throw std::invalid_argument("inverse incomplete beta: a and b must be > 0");
  if (!(p >= 0.0 && p <= 1.0)) throw std::invalid_argument("inverse incomplete beta: p must lie in [0, 1]");
  if (p == 0.0) return 0.0;
  if (p == 1.0) return 1.0;
  double lo = 0.0;
  double hi = 1.0;
  double x = a / (a + b);  // the mean: a reasonable start
  const double log_beta = std::lgamma(a) + std::lgamma(b) - std::lgamma(a + b);
  for (int it = 0; it < 300; ++it) {
    const double f = RegularizedIncompleteBeta(a, b, x) - p;
    if (f == 0.0) return x;
    if (f < 0.0) lo = x; else hi = x;
    // Newton step with the density x^(a-1) (1-x)^(b-1) / B(a,b); bisect when it leaves the bracket.
    const double log_pdf = (a - 1.0) * std::log(x) + (b - 1.0) * std::log1p(-x) - log_beta;
    const double pdf = std::exp(log_pdf);
    double next = (pdf > 0.0 && std::isfinite(pdf)) ? x - f / pdf : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::abs(next - x) <= 1e-16 + 1e-15 * x || hi - lo <= 1e-300) return next;
    x = next;
  }
  return x;
}

ProbabilityInterval ClopperPearson(std::int64_t successes, std::int64_t trials, double confidence) {
  if (trials < 1) throw std::invalid_argument("ClopperPearson: trials must be >= 1");
  if (successes < 0 || successes > trials) {
    throw std::invalid_argument("ClopperPearson: successes must lie in [0, trials]");
  }
  CheckOpenUnit(confidence, "confidence");
  const double alpha = 1.0 - confidence;
  const double k = static_cast<double>(successes);
  const double n = static_cast<double>(trials);
  ProbabilityInterval out;
  out.lo = successes == 0 ? 0.0 : InverseRegularizedIncompleteBeta(k, n - k + 1.0, alpha / 2.0);
  out.hi = successes == trials ? 1.0 : InverseRegularizedIncompleteBeta(k + 1.0, n - k, 1.0 - alpha / 2.0);
  return out;
}

}  // namespace clearance::prob
