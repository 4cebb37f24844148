#pragma once
// Uncertain parameters with their probability distributions, and the reproducible sampler: the
// one parameter space of ClearRig. The campaign holds one; the probabilistic methods (prob::)
// draw from it and the polynomial method (poly::) maps its box (BoxLower, BoxUpper).

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Dense>

namespace clearance::results {

/// Distribution of one uncertain parameter. Config is plain data; Validate() checks it.
struct Distribution {
  enum class Kind {
    kUniform,             ///< uniform on [lo, hi]
    kGaussian,            ///< normal(mean, sigma^2) on the whole real line
    kTruncatedGaussian,   ///< normal(mean, sigma^2) conditioned on [lo, hi]
    kFixed,               ///< always `nominal` (used e.g. to freeze a parameter)
  };
  Kind kind = Kind::kUniform;  ///< the family
  double nominal = 0.0;        ///< nominal value (for Gaussians the mean unless set otherwise)
  double lo = 0.0;             ///< lower bound (uniform, truncated Gaussian)
  double hi = 0.0;             ///< upper bound (uniform, truncated Gaussian)
  double mean = 0.0;           ///< mean (Gaussians)
  double sigma = 0.0;          ///< standard deviation (Gaussians), > 0

  /// Uniform on [lo, hi] with a nominal value inside it.
  static Distribution Uniform(double lo, double hi, double nominal);
  /// Gaussian with nominal = mean.
  static Distribution Gaussian(double mean, double sigma);
  /// Gaussian(mean, sigma) truncated to [lo, hi], nominal = mean.
  static Distribution TruncatedGaussian(double mean, double sigma, double lo, double hi);
  /// Point mass at `value`.
  static Distribution Fixed(double value);

  /// Value for a uniform u in (0, 1) by the inverse CDF. Never throws.
  double FromUniform(double u) const;
  /// Lower end of the box used for vertices: lo for bounded kinds, mean - k_sigma*sigma for
  /// Gaussians, nominal for kFixed.
  double BoxLo(double k_sigma = 3.0) const;
  /// Upper end of the box used for vertices (see BoxLo).
  double BoxHi(double k_sigma = 3.0) const;
  /// Throws std::invalid_argument naming `field` when bounds are reversed, sigma <= 0, the
  /// nominal lies outside a bounded support or a value is not finite.
  void Validate(const std::string& field) const;
};

/// A named uncertain parameter.
struct UncertainParameter {
  std::string name;           ///< unique name, e.g. "flight_speed"
  Distribution distribution;  ///< its distribution
};

/// An ordered set of uncertain parameters; index i of a sample vector is parameter i.
/// Copyable value type.
class ParameterSpace {
 public:
  ParameterSpace() = default;
  /// Takes the parameters; throws std::invalid_argument on duplicate names or invalid
  /// distributions (message names the parameter).
  explicit ParameterSpace(std::vector<UncertainParameter> params);

  /// Number of parameters.
  int size() const { return static_cast<int>(params_.size()); }
  /// Parameter i (unchecked).
  const UncertainParameter& parameter(int i) const { return params_[static_cast<std::size_t>(i)]; }
  /// All parameters in order.
  const std::vector<UncertainParameter>& parameters() const { return params_; }
  /// Index of the named parameter; throws std::out_of_range when absent.
  int Index(const std::string& name) const;
  /// Vector of nominal values.
  Eigen::VectorXd Nominal() const;
  /// Lower corner of the parameter box: BoxLo(k_sigma) of each parameter's distribution.
  Eigen::VectorXd BoxLower(double k_sigma = 3.0) const;
  /// Upper corner of the parameter box: BoxHi(k_sigma) of each parameter's distribution.
  Eigen::VectorXd BoxUpper(double k_sigma = 3.0) const;
  /// The parameters at `indices`, in that order; throws std::out_of_range for a bad index and
  /// std::invalid_argument when an index repeats.
  ParameterSpace Subspace(const std::vector<int>& indices) const;

  /// Writes sample `index` of the sample set `seed` into *out (resized to size()). Coordinate i
  /// uses the counter-based uniform (seed, index, i) through the inverse CDF, so the value
  /// depends on nothing else. Thread-safe; allocates only when *out has the wrong size.
  void Draw(std::uint64_t seed, std::uint64_t index, Eigen::VectorXd* out) const;

  /// Copy in which parameter `i` has distribution `d`; throws std::out_of_range / invalid_argument.
  ParameterSpace WithDistribution(int i, const Distribution& d) const;
  /// Copy in which the listed parameters are fixed at their nominal values (seed 000 sec. 4.2.1).
  ParameterSpace FrozenAtNominal(const std::vector<int>& indices) const;
  /// Copy in which the listed bounded parameters' intervals are scaled by rho about the
  /// nominal, [nom - rho (nom - lo), nom + rho (hi - nom)] (seed 000 Eq. 21); rho = 0 fixes
  /// them at nominal. Gaussians get sigma * rho. Throws std::invalid_argument for rho < 0.
  ParameterSpace Amplified(const std::vector<int>& indices, double rho) const;

 private:
  std::vector<UncertainParameter> params_;
};

}  // namespace clearance::results
