#pragma once
// Loop timing statistics of a node: late loops, overruns, a lateness histogram and percentiles.

#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

#include "rig/rig_types.h"

namespace clearrig::rig {

/// Wake-up lateness statistics. Record() is real-time safe (fixed buffer, no allocation after
/// construction). Copyable.
class LoopStats {
 public:
  /// `capacity` lateness samples are kept for percentiles (the first ones of the run).
  explicit LoopStats(size_t capacity = 100000) { samples_.reserve(capacity); }
  /// Clears everything (start of a run). Real-time safe.
  void Reset() noexcept {
    loops_ = late_ = overruns_ = 0;
    hist_.fill(0);
    samples_.clear();
  }
  /// Records one loop: lateness_ns = wake time - deadline, period_ns = loop period.
  /// Late: lateness > 10 % of the period; overrun: lateness > one period. Real-time safe.
  void Record(int64_t lateness_ns, int64_t period_ns) noexcept {
    ++loops_;
    if (lateness_ns * 10 > period_ns) ++late_;
    if (lateness_ns > period_ns) ++overruns_;
    static constexpr int64_t kEdgesUs[kHistBins - 1] = {1, 2, 5, 10, 20, 50, 100};
    size_t bin = kHistBins - 1;
    for (size_t i = 0; i < kHistBins - 1; ++i) {
      if (lateness_ns < kEdgesUs[i] * 1000) {
        bin = i;
        break;
      }
    }
    ++hist_[bin];
    if (samples_.size() < samples_.capacity()) samples_.push_back(lateness_ns);
  }
  /// Lateness quantile q in [0, 1] (ns) of the kept samples; 0 when none. Not real-time (sorts a copy).
  double Quantile(double q) const {
    if (samples_.empty()) return 0.0;
    std::vector<int64_t> s = samples_;
    const size_t k = std::min(s.size() - 1, static_cast<size_t>(q * static_cast<double>(s.size() - 1) + 0.5));
    std::nth_element(s.begin(), s.begin() + static_cast<long>(k), s.end());
    return static_cast<double>(s[k]);
  }
  uint64_t loops() const { return loops_; }        ///< loops recorded
  uint64_t late() const { return late_; }          ///< loops later than 10 % of the period
  uint64_t overruns() const { return overruns_; }  ///< loops later than one period
  /// Histogram of lateness (us): <1, <2, <5, <10, <20, <50, <100, >=100.
  const std::array<uint64_t, kHistBins>& histogram() const { return hist_; }

 private:
  uint64_t loops_ = 0, late_ = 0, overruns_ = 0;
  std::array<uint64_t, kHistBins> hist_{};
  std::vector<int64_t> samples_;
};

}  // namespace clearrig::rig
