#pragma once
// Random stability / performance robustness analysis (seed 000, Algorithms 3 and 4): one set of
// i.i.d. parameter samples, several criteria evaluated on each, per-criterion empirical
// probabilities with Clopper-Pearson intervals, and the worst failing samples.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "clearance/prob/parameter_space.h"
#include "clearance/results/records.h"
#include "clearance/prob/sample_size.h"

namespace clearance::prob {

/// Verdict of one criterion on one sample: the runner's record type (margin > 0 inside the
/// requirement, < 0 outside). A NaN margin is ordered as -inf.
using CriterionVerdict = clearance::CriterionVerdict;

/// Evaluates all criteria on parameter vector `pi`, writing one verdict per criterion into
/// `out` (already sized to the number of criteria). Called concurrently from worker threads
/// when jobs > 1 unless a factory gives each thread its own.
using SampleEvaluator = std::function<void(const Eigen::VectorXd& pi, std::vector<CriterionVerdict>& out)>;
/// Makes one SampleEvaluator per worker thread (lets evaluators own scratch memory).
using EvaluatorFactory = std::function<SampleEvaluator()>;

/// How many samples: a fixed N, or the Chernoff bound for (epsilon, delta).
struct SampleSizeSpec {
  std::int64_t fixed_n = 0;  ///< > 0: use exactly this many samples
  double epsilon = 0.0;      ///< Chernoff accuracy when fixed_n == 0
  double delta = 0.0;        ///< Chernoff confidence parameter when fixed_n == 0
  /// N for this spec; throws std::invalid_argument when neither form is valid.
  std::int64_t Resolve() const;
};

/// Options of one RSRA/RPRA run. Plain data.
struct RsraOptions {
  SampleSizeSpec samples;            ///< sample count
  std::uint64_t seed = 1;            ///< campaign seed; sample j uses (seed, j)
  std::uint64_t first_index = 0;     ///< index of the first sample (for resumed runs)
  int jobs = 1;                      ///< worker threads (>= 1); results do not depend on it
  int keep_worst = 10;               ///< failing samples kept per criterion
  double confidence = 0.95;          ///< Clopper-Pearson confidence
  double chernoff_delta = 0.0;       ///< delta for the reported Chernoff accuracy (0: use samples.delta or 1-confidence)
  std::vector<std::string> criteria; ///< criterion names; their count sets the verdict vector size
  /// Optional: receives every evaluated sample, one chunk of consecutive indices at a time, in
  /// no particular chunk order; calls are serialised. Lets the runner stream verdicts to a sink.
  std::function<void(std::vector<SampleRecord>&& chunk)> on_samples;
};

/// A failing sample kept for later stages (the rig flies these).
struct WorstCase {
  std::uint64_t index = 0;  ///< sample index
  double margin = 0.0;      ///< its (negative) margin for this criterion
  Eigen::VectorXd pi;       ///< its parameter vector
};

/// Per-criterion outcome.
struct CriterionEstimate {
  std::string name;                 ///< criterion name
  std::int64_t passes = 0;          ///< samples that satisfied it
  std::int64_t trials = 0;          ///< samples evaluated
  double probability = 0.0;         ///< empirical probability passes / trials (Eq. 10)
  ProbabilityInterval interval;     ///< Clopper-Pearson interval at RsraOptions::confidence
  double chernoff_accuracy = 0.0;   ///< epsilon guaranteed by the Chernoff bound for trials, delta
  double min_margin = 0.0;          ///< smallest margin seen
  std::vector<WorstCase> worst;     ///< the lowest-margin failing samples, ascending margin, then index
};

/// Outcome of one run.
struct RsraResult {
  std::int64_t num_samples = 0;             ///< N
  std::uint64_t seed = 0;                   ///< seed used
  double confidence = 0.0;                  ///< interval confidence
  std::vector<CriterionEstimate> criteria;  ///< one per criterion, in order
  CriterionEstimate all;                    ///< "all criteria pass" jointly (worst by min margin)
};

/// Runs Algorithm 3 (and 4 on the same samples) over `space`: draws samples first_index ..
/// first_index+N-1, evaluates them on `jobs` threads in fixed-size chunks and merges counts and
/// worst cases deterministically, so the result is identical for any jobs. Throws
/// std::invalid_argument for bad options (no criteria, jobs < 1, bad sample spec) and
/// rethrows the first exception an evaluator throws.
RsraResult RunRsra(const ParameterSpace& space, const RsraOptions& options, const EvaluatorFactory& factory);

/// Same with one evaluator shared by all threads (it must be thread-safe).
RsraResult RunRsra(const ParameterSpace& space, const RsraOptions& options, const SampleEvaluator& evaluator);

/// The delta RunRsra reports the Chernoff accuracy for: options.chernoff_delta when > 0, else
/// samples.delta for a Chernoff-sized run, else 1 - confidence.
double EffectiveChernoffDelta(const RsraOptions& options);
/// The sink record of an estimate for candidate gain `candidate` at amplification `rho`.
ProbabilityRecord ToProbabilityRecord(const CriterionEstimate& est, const std::string& candidate, double rho,
                                      double confidence);

/// Fills name, counts, probability, interval and accuracy of an estimate from passes/trials.
void FinishEstimate(std::int64_t passes, std::int64_t trials, double confidence, double chernoff_delta,
                    CriterionEstimate* est);

}  // namespace clearance::prob
