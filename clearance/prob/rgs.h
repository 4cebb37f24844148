#pragma once
// Random gain synthesis (seed 000 Algorithm 1): uniform gain samples in a box, each checked
// against S_RGS on the 2^m critical-vertex models; sample size by the log-over-log bound.

#include <cstdint>
#include <functional>
#include <vector>

#include <Eigen/Dense>

#include "clearance/prob/parameter_space.h"
#include "clearance/results/records.h"

namespace clearance::prob {

/// The gain box B_K of Eq. 4: elementwise bounds of a p x n gain matrix. Plain data.
struct GainBox {
  Eigen::MatrixXd lo;  ///< lower bounds k_im^-
  Eigen::MatrixXd hi;  ///< upper bounds k_im^+
  /// Throws std::invalid_argument when sizes differ, the box is empty or an entry is not finite.
  void Validate() const;
  /// Gain sample `index` of set `seed`: entry (i, m) is lo + u (hi - lo) with the counter-based
  /// uniform of (seed, index, i + p m). Writes into *k (resized when needed).
  void Sample(std::uint64_t seed, std::uint64_t index, Eigen::MatrixXd* k) const;
};

/// S_RGS as a function of the gain. Called concurrently from workers unless a factory is used.
using GainCriterion = std::function<CriterionVerdict(const Eigen::MatrixXd& k)>;
/// Makes one GainCriterion per worker thread.
using GainCriterionFactory = std::function<GainCriterion()>;

/// Options of Algorithm 1. Plain data; defaults are the paper's epsilon and delta.
struct RgsOptions {
  double epsilon = 4e-5;        ///< log-over-log accuracy
  double delta = 3e-4;          ///< log-over-log confidence parameter (the paper's eta)
  std::int64_t fixed_n = 0;     ///< > 0: use exactly this many gain samples instead
  std::uint64_t seed = 1;       ///< gain sample set seed
  int jobs = 1;                 ///< worker threads; results do not depend on it
};

/// One gain that satisfied S_RGS.
struct RgsSuccess {
  std::uint64_t index = 0;  ///< gain sample index
  Eigen::MatrixXd gain;     ///< K (p x n)
  double margin = 0.0;      ///< S_RGS margin (>= 0)
};

/// Outcome of Algorithm 1.
struct RgsResult {
  std::int64_t num_samples = 0;       ///< N_K
  std::vector<RgsSuccess> successes;  ///< every success, ascending sample index (s = size())
};

/// Runs Algorithm 1. Throws std::invalid_argument for a bad box or options and rethrows the
/// first exception a criterion throws.
RgsResult RunRgs(const GainBox& box, const RgsOptions& options, const GainCriterionFactory& factory);
/// Same with one thread-safe criterion shared by all workers.
RgsResult RunRgs(const GainBox& box, const RgsOptions& options, const GainCriterion& criterion);

/// The 2^m critical parameter vectors of Eqs. 12-15: vertex v sets critical parameter
/// critical[i] to its lower box end when bit i of v is 1, else to its upper end (v = 0: all
/// upper, v = 2^m - 1: all lower); every other parameter is nominal. Gaussian bounds are
/// mean +/- k_sigma sigma. Throws std::invalid_argument for more than 20 or repeated critical
/// parameters and std::out_of_range for a bad index.
std::vector<Eigen::VectorXd> CriticalVertices(const ParameterSpace& space, const std::vector<int>& critical,
                                              double k_sigma = 3.0);

}  // namespace clearance::prob
