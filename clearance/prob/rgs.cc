#include "clearance/prob/rgs.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>

#include "clearance/prob/random.h"
#include "clearance/prob/sample_size.h"
#include "clearance/util/parallel.h"

namespace clearance::prob {
namespace {

constexpr std::int64_t kChunk = 2048;
// Gain samples use their own stream family so that a campaign seed shared with RSRA does not
// correlate gains with parameter samples.
constexpr std::uint64_t kGainStreamSalt = 0x6761696E626F7821ULL;

}  // namespace

void GainBox::Validate() const {
  if (lo.rows() != hi.rows() || lo.cols() != hi.cols() || lo.size() == 0) {
    throw std::invalid_argument("gain box: lo and hi must have the same non-empty shape");
  }
  if (!lo.allFinite() || !hi.allFinite()) throw std::invalid_argument("gain box: bounds must be finite");
  if ((hi.array() < lo.array()).any()) throw std::invalid_argument("gain box: every hi must be >= lo");
}

void GainBox::Sample(std::uint64_t seed, std::uint64_t index, Eigen::MatrixXd* k) const {
  if (k->rows() != lo.rows() || k->cols() != lo.cols()) k->resize(lo.rows(), lo.cols());
  for (Eigen::Index j = 0; j < lo.size(); ++j) {
    const double u = CounterUniform(seed ^ kGainStreamSalt, index, static_cast<std::uint64_t>(j));
    k->data()[j] = lo.data()[j] + u * (hi.data()[j] - lo.data()[j]);
  }
}

RgsResult RunRgs(const GainBox& box, const RgsOptions& options, const GainCriterionFactory& factory) {
  box.Validate();
  if (options.jobs < 1) throw std::invalid_argument("rgs: jobs must be >= 1");
  if (options.fixed_n < 0) throw std::invalid_argument("rgs: n must be > 0");
  if (!factory) throw std::invalid_argument("rgs: no criterion");
  const std::int64_t n = options.fixed_n > 0 ? options.fixed_n : LogOverLogSampleSize(options.epsilon, options.delta);
  const int workers = ParallelWorkers(0, n, options.jobs, kChunk);
  // Per worker: its own criterion (made once in its thread) and its successes; the
  // successes are sorted by sample index below, so the chunk-to-worker assignment never shows.
  std::vector<std::optional<GainCriterion>> crits(static_cast<std::size_t>(workers));
  std::vector<std::vector<RgsSuccess>> found(static_cast<std::size_t>(workers));
  std::vector<Eigen::MatrixXd> gains(static_cast<std::size_t>(workers));
  const auto start = [&](int w) {
    crits[static_cast<std::size_t>(w)] = factory();
    gains[static_cast<std::size_t>(w)].resize(box.lo.rows(), box.lo.cols());
  };
  const auto body = [&](int w, std::int64_t lo, std::int64_t hi) {
    const auto wi = static_cast<std::size_t>(w);
    const GainCriterion& crit = *crits[wi];
    Eigen::MatrixXd& k = gains[wi];
    for (std::int64_t j = lo; j < hi; ++j) {
      box.Sample(options.seed, static_cast<std::uint64_t>(j), &k);
      const CriterionVerdict v = crit(k);
      if (v.pass) found[wi].push_back({static_cast<std::uint64_t>(j), k, v.margin});
    }
  };
  ParallelForChunks(0, n, options.jobs, kChunk, body, start);
  RgsResult result;
  result.num_samples = n;
  for (auto& f : found) {
    for (auto& s : f) result.successes.push_back(std::move(s));
  }
  std::sort(result.successes.begin(), result.successes.end(),
            [](const RgsSuccess& a, const RgsSuccess& b) { return a.index < b.index; });
  return result;
}

RgsResult RunRgs(const GainBox& box, const RgsOptions& options, const GainCriterion& criterion) {
  return RunRgs(box, options, GainCriterionFactory([&criterion]() { return criterion; }));
}

std::vector<Eigen::VectorXd> CriticalVertices(const ParameterSpace& space, const std::vector<int>& critical,
                                              double k_sigma) {
  if (critical.size() > 20) throw std::invalid_argument("critical vertices: at most 20 critical parameters");
  for (std::size_t i = 0; i < critical.size(); ++i) {
    if (critical[i] < 0 || critical[i] >= space.size()) throw std::out_of_range("critical parameter index out of range");
    for (std::size_t j = 0; j < i; ++j) {
      if (critical[j] == critical[i]) throw std::invalid_argument("critical vertices: repeated parameter");
    }
  }
  const Eigen::VectorXd nominal = space.Nominal();
  const std::size_t m = critical.size();
  std::vector<Eigen::VectorXd> out;
  for (std::size_t v = 0; v < (std::size_t{1} << m); ++v) {
    Eigen::VectorXd p = nominal;
    for (std::size_t i = 0; i < m; ++i) {
      const Distribution& d = space.parameter(critical[i]).distribution;
      p[critical[i]] = ((v >> i) & 1U) ? d.BoxLo(k_sigma) : d.BoxHi(k_sigma);
    }
    out.push_back(p);
  }
  return out;
}

}  // namespace clearance::prob
