#include "clearance/prob/rsra.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <optional>
#include <stdexcept>

#include "clearance/util/parallel.h"

namespace clearance::prob {
namespace {

constexpr std::int64_t kChunk = 512;

// Total order on worst cases: lower margin first, then lower index.
bool WorseThan(const WorstCase& a, const WorstCase& b) {
  if (a.margin != b.margin) return a.margin < b.margin;
  return a.index < b.index;
}

// Keeps the `cap` worst entries in a max-heap (the least bad at the front).
class WorstKeeper {
 public:
  explicit WorstKeeper(int cap) : cap_(static_cast<std::size_t>(std::max(cap, 0))) {}
  void Offer(std::uint64_t index, double margin, const Eigen::VectorXd& pi) {
    if (cap_ == 0) return;
    if (heap_.size() == cap_) {
      const WorstCase& top = heap_.front();
      if (!(margin < top.margin || (margin == top.margin && index < top.index))) return;
      std::pop_heap(heap_.begin(), heap_.end(), WorseThan);
      heap_.pop_back();
    }
    heap_.push_back(WorstCase{index, margin, pi});
    std::push_heap(heap_.begin(), heap_.end(), WorseThan);
  }
  void Merge(const WorstKeeper& other) {
    for (const WorstCase& w : other.heap_) Offer(w.index, w.margin, w.pi);
  }
  std::vector<WorstCase> Sorted() const {
    std::vector<WorstCase> v = heap_;
    std::sort(v.begin(), v.end(), WorseThan);
    return v;
  }

 private:
  std::size_t cap_;
  std::vector<WorstCase> heap_;
};

struct Accumulator {
  Accumulator(std::size_t n_criteria, int keep)
      : passes(n_criteria, 0),
        min_margin(n_criteria, std::numeric_limits<double>::infinity()),
        worst(n_criteria, WorstKeeper(keep)),
        all_worst(keep) {}
  std::vector<std::int64_t> passes;
  std::vector<double> min_margin;
  std::vector<WorstKeeper> worst;
  std::int64_t all_passes = 0;
  double all_min_margin = std::numeric_limits<double>::infinity();
  WorstKeeper all_worst;

  void Merge(const Accumulator& o) {
    for (std::size_t c = 0; c < passes.size(); ++c) {
      passes[c] += o.passes[c];
      min_margin[c] = std::min(min_margin[c], o.min_margin[c]);
      worst[c].Merge(o.worst[c]);
    }
    all_passes += o.all_passes;
    all_min_margin = std::min(all_min_margin, o.all_min_margin);
    all_worst.Merge(o.all_worst);
  }
};

double OrderableMargin(double m) { return std::isnan(m) ? -std::numeric_limits<double>::infinity() : m; }

}  // namespace

std::int64_t SampleSizeSpec::Resolve() const {
  if (fixed_n > 0) return fixed_n;
  if (fixed_n < 0) throw std::invalid_argument("samples.n must be > 0");
  return ChernoffSampleSize(epsilon, delta);
}

void FinishEstimate(std::int64_t passes, std::int64_t trials, double confidence, double chernoff_delta,
                    CriterionEstimate* est) {
  est->passes = passes;
  est->trials = trials;
  est->probability = static_cast<double>(passes) / static_cast<double>(trials);
  est->interval = ClopperPearson(passes, trials, confidence);
  est->chernoff_accuracy = ChernoffAccuracy(trials, chernoff_delta);
}

double EffectiveChernoffDelta(const RsraOptions& options) {
  return options.chernoff_delta > 0.0 ? options.chernoff_delta
         : options.samples.fixed_n == 0 ? options.samples.delta
                                        : 1.0 - options.confidence;
}

RsraResult RunRsra(const ParameterSpace& space, const RsraOptions& options, const EvaluatorFactory& factory) {
  if (options.criteria.empty()) throw std::invalid_argument("rsra: at least one criterion is required");
  if (options.jobs < 1) throw std::invalid_argument("rsra: jobs must be >= 1");
  if (options.keep_worst < 0) throw std::invalid_argument("rsra: keep_worst must be >= 0");
  if (!factory) throw std::invalid_argument("rsra: no evaluator");
  const std::int64_t n = options.samples.Resolve();
  const double chernoff_delta = EffectiveChernoffDelta(options);
  const std::size_t n_crit = options.criteria.size();
  const int workers = ParallelWorkers(0, n, options.jobs, kChunk);

  // Per worker: its own evaluator (made once in its thread), scratch and accumulator.
  // Counts add up and worst cases are kept in a total order, so the merge below does not
  // depend on which worker evaluated which chunk.
  struct WorkerState {
    std::optional<SampleEvaluator> eval;
    Eigen::VectorXd pi;
    std::vector<CriterionVerdict> verdicts;
  };
  std::vector<Accumulator> acc(static_cast<std::size_t>(workers), Accumulator(n_crit, options.keep_worst));
  std::vector<WorkerState> state(static_cast<std::size_t>(workers));
  std::mutex sink_mutex;

  const auto start = [&](int w) {
    WorkerState& ws = state[static_cast<std::size_t>(w)];
    ws.eval = factory();
    ws.pi.resize(space.size());
    ws.verdicts.resize(n_crit);
  };
  const auto body = [&](int w, std::int64_t lo, std::int64_t hi) {
    WorkerState& ws = state[static_cast<std::size_t>(w)];
    const SampleEvaluator& eval = *ws.eval;
    Accumulator& a = acc[static_cast<std::size_t>(w)];
    Eigen::VectorXd& pi = ws.pi;
    std::vector<CriterionVerdict>& verdicts = ws.verdicts;
    std::vector<SampleRecord> records;
    for (std::int64_t j = lo; j < hi; ++j) {
      const std::uint64_t index = options.first_index + static_cast<std::uint64_t>(j);
      space.Draw(options.seed, index, &pi);
      eval(pi, verdicts);
      bool all = true;
      double all_margin = std::numeric_limits<double>::infinity();
      for (std::size_t c = 0; c < n_crit; ++c) {
        const double m = OrderableMargin(verdicts[c].margin);
        a.min_margin[c] = std::min(a.min_margin[c], m);
        all_margin = std::min(all_margin, m);
        if (verdicts[c].pass) {
          ++a.passes[c];
        } else {
          all = false;
          a.worst[c].Offer(index, m, pi);
        }
      }
      a.all_min_margin = std::min(a.all_min_margin, all_margin);
      if (all) {
        ++a.all_passes;
      } else {
        a.all_worst.Offer(index, all_margin, pi);
      }
      if (options.on_samples) {
        SampleRecord rec;
        rec.index = static_cast<std::int64_t>(index);
        rec.params.assign(pi.data(), pi.data() + pi.size());
        rec.verdicts = verdicts;
        rec.pass = all;
        rec.min_margin = all_margin;
        records.push_back(std::move(rec));
      }
    }
    if (options.on_samples) {
      std::lock_guard<std::mutex> lock(sink_mutex);
      options.on_samples(std::move(records));
    }
  };
  ParallelForChunks(0, n, options.jobs, kChunk, body, start);
  for (int w = 1; w < workers; ++w) acc[0].Merge(acc[static_cast<std::size_t>(w)]);

  RsraResult result;
  result.num_samples = n;
  result.seed = options.seed;
  result.confidence = options.confidence;
  result.criteria.resize(n_crit);
  for (std::size_t c = 0; c < n_crit; ++c) {
    CriterionEstimate& e = result.criteria[c];
    e.name = options.criteria[c];
    FinishEstimate(acc[0].passes[c], n, options.confidence, chernoff_delta, &e);
    e.min_margin = acc[0].min_margin[c];
    e.worst = acc[0].worst[c].Sorted();
  }
  result.all.name = "all";
  FinishEstimate(acc[0].all_passes, n, options.confidence, chernoff_delta, &result.all);
  result.all.min_margin = acc[0].all_min_margin;
  result.all.worst = acc[0].all_worst.Sorted();
  return result;
}

ProbabilityRecord ToProbabilityRecord(const CriterionEstimate& est, const std::string& candidate, double rho,
                                      double confidence) {
  ProbabilityRecord r;
  r.criterion = est.name;
  r.candidate = candidate;
  r.rho = rho;
  r.n = est.trials;
  r.passes = est.passes;
  r.p_hat = est.probability;
  r.ci_lo = est.interval.lo;
  r.ci_hi = est.interval.hi;
  r.confidence = confidence;
  r.chernoff_eps = est.chernoff_accuracy;
  return r;
}

RsraResult RunRsra(const ParameterSpace& space, const RsraOptions& options, const SampleEvaluator& evaluator) {
  return RunRsra(space, options, EvaluatorFactory([&evaluator]() { return evaluator; }));
}

}  // namespace clearance::prob
