#include "clearance/results/parameter_space.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "clearance/util/random.h"

namespace clearance::results {

Distribution Distribution::Uniform(double lo, double hi, double nominal) {
  Distribution d;
  d.kind = Kind::kUniform;
  d.lo = lo;
  d.hi = hi;
  d.nominal = nominal;
  d.mean = 0.5 * (lo + hi);
  return d;
}

Distribution Distribution::Gaussian(double mean, double sigma) {
  Distribution d;
  d.kind = Kind::kGaussian;
  d.mean = mean;
  d.sigma = sigma;
  d.nominal = mean;
  d.lo = -INFINITY;
  d.hi = INFINITY;
  return d;
}

Distribution Distribution::TruncatedGaussian(double mean, double sigma, double lo, double hi) {
  Distribution d = Gaussian(mean, sigma);
  d.kind = Kind::kTruncatedGaussian;
  d.lo = lo;
  d.hi = hi;
  return d;
}

Distribution Distribution::Fixed(double value) {
  Distribution d;
  d.kind = Kind::kFixed;
  d.nominal = d.mean = d.lo = d.hi = value;
  return d;
}

double Distribution::FromUniform(double u) const {
  switch (kind) {
    case Kind::kUniform:
      return lo + u * (hi - lo);
    case Kind::kGaussian:
      return mean + sigma * NormalQuantile(u);
    case Kind::kTruncatedGaussian: {
      // Inverse CDF of the truncated law: Phi^-1(Phi(a) + u (Phi(b) - Phi(a))), in the tail
      // with the smaller CDF values for accuracy.
      const double a = (lo - mean) / sigma;
      const double b = (hi - mean) / sigma;
      if (a > 0.0) {  // both bounds in the upper tail: mirror
        const double fa = NormalCdf(-b);
        const double fb = NormalCdf(-a);
        const double x = mean - sigma * NormalQuantile(fb - u * (fb - fa));
        return std::min(hi, std::max(lo, x));
      }
      const double fa = NormalCdf(a);
      const double fb = NormalCdf(b);
      const double x = mean + sigma * NormalQuantile(fa + u * (fb - fa));
      return std::min(hi, std::max(lo, x));
    }
    case Kind::kFixed:
      return nominal;
  }
  return nominal;
}

double Distribution::BoxLo(double k_sigma) const {
  if (kind == Kind::kGaussian) return mean - k_sigma * sigma;
  if (kind == Kind::kFixed) return nominal;
  return lo;
}

double Distribution::BoxHi(double k_sigma) const {
  if (kind == Kind::kGaussian) return mean + k_sigma * sigma;
  if (kind == Kind::kFixed) return nominal;
  return hi;
}

void Distribution::Validate(const std::string& field) const {
  auto fail = [&](const std::string& why) { throw std::invalid_argument(field + ": " + why); };
  if (!std::isfinite(nominal)) fail("nominal is not finite");
  switch (kind) {
    case Kind::kUniform:
      if (!std::isfinite(lo) || !std::isfinite(hi)) fail("bounds must be finite");
      if (!(lo <= hi)) fail("lo must be <= hi");
      if (nominal < lo || nominal > hi) fail("nominal must lie in [lo, hi]");
      break;
    case Kind::kTruncatedGaussian:
      if (!(lo < hi)) fail("lo must be < hi");
      if (nominal < lo || nominal > hi) fail("nominal must lie in [lo, hi]");
      [[fallthrough]];
    case Kind::kGaussian:
      if (!std::isfinite(mean)) fail("mean is not finite");
      if (!(sigma > 0.0) || !std::isfinite(sigma)) fail("sigma must be > 0");
      break;
    case Kind::kFixed:
      break;
  }
}

ParameterSpace::ParameterSpace(std::vector<UncertainParameter> params) : params_(std::move(params)) {
  for (std::size_t i = 0; i < params_.size(); ++i) {
    if (params_[i].name.empty()) throw std::invalid_argument("parameter " + std::to_string(i) + ": empty name");
    params_[i].distribution.Validate("parameter " + params_[i].name);
    for (std::size_t j = 0; j < i; ++j) {
      if (params_[j].name == params_[i].name) {
        throw std::invalid_argument("parameter " + params_[i].name + ": duplicate name");
      }
    }
  }
}

int ParameterSpace::Index(const std::string& name) const {
  for (std::size_t i = 0; i < params_.size(); ++i) {
    if (params_[i].name == name) return static_cast<int>(i);
  }
  throw std::out_of_range("no uncertain parameter named " + name);
}

Eigen::VectorXd ParameterSpace::Nominal() const {
  Eigen::VectorXd v(size());
  for (int i = 0; i < size(); ++i) v[i] = parameter(i).distribution.nominal;
  return v;
}

Eigen::VectorXd ParameterSpace::BoxLower(double k_sigma) const {
  Eigen::VectorXd v(size());
  for (int i = 0; i < size(); ++i) v[i] = parameter(i).distribution.BoxLo(k_sigma);
  return v;
}

Eigen::VectorXd ParameterSpace::BoxUpper(double k_sigma) const {
  Eigen::VectorXd v(size());
  for (int i = 0; i < size(); ++i) v[i] = parameter(i).distribution.BoxHi(k_sigma);
  return v;
}

ParameterSpace ParameterSpace::Subspace(const std::vector<int>& indices) const {
  std::vector<UncertainParameter> p;
  p.reserve(indices.size());
  for (int i : indices) {
    if (i < 0 || i >= size()) throw std::out_of_range("parameter index " + std::to_string(i) + " out of range");
    p.push_back(parameter(i));
  }
  return ParameterSpace(std::move(p));
}

void ParameterSpace::Draw(std::uint64_t seed, std::uint64_t index, Eigen::VectorXd* out) const {
  if (out->size() != size()) out->resize(size());
  for (int i = 0; i < size(); ++i) {
    const Distribution& d = params_[static_cast<std::size_t>(i)].distribution;
    (*out)[i] = d.kind == Distribution::Kind::kFixed
                    ? d.nominal
                    : d.FromUniform(CounterUniform(seed, index, static_cast<std::uint64_t>(i)));
  }
}

ParameterSpace ParameterSpace::WithDistribution(int i, const Distribution& d) const {
  if (i < 0 || i >= size()) throw std::out_of_range("parameter index " + std::to_string(i) + " out of range");
  std::vector<UncertainParameter> p = params_;
  p[static_cast<std::size_t>(i)].distribution = d;
  return ParameterSpace(std::move(p));
}

ParameterSpace ParameterSpace::FrozenAtNominal(const std::vector<int>& indices) const {
  ParameterSpace out = *this;
  for (int i : indices) out = out.WithDistribution(i, Distribution::Fixed(parameter(i).distribution.nominal));
  return out;
}

ParameterSpace ParameterSpace::Amplified(const std::vector<int>& indices, double rho) const {
  if (!(rho >= 0.0) || !std::isfinite(rho)) throw std::invalid_argument("amplification rho must be >= 0");
  ParameterSpace out = *this;
  for (int i : indices) {
    if (i < 0 || i >= size()) throw std::out_of_range("parameter index " + std::to_string(i) + " out of range");
    Distribution d = parameter(i).distribution;
    const double nom = d.nominal;
    if (rho == 0.0) {
      d = Distribution::Fixed(nom);
    } else if (d.kind == Distribution::Kind::kUniform) {
      d = Distribution::Uniform(nom - rho * (nom - d.lo), nom + rho * (d.hi - nom), nom);
    } else if (d.kind == Distribution::Kind::kTruncatedGaussian) {
      d.sigma *= rho;
      d.lo = nom - rho * (nom - d.lo);
      d.hi = nom + rho * (d.hi - nom);
    } else if (d.kind == Distribution::Kind::kGaussian) {
      d.sigma *= rho;
    }
    out.params_[static_cast<std::size_t>(i)].distribution = d;
  }
  return out;
}

}  // namespace clearance::results
