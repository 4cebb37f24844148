#include "clearance/compare/findings.h"

#include <algorithm>
#include <cmath>

namespace clearance::compare {

std::vector<std::size_t> ActiveDims(const StoredStage& a, const StoredStage& b) {
  std::vector<std::size_t> dims;
  for (std::size_t d = 0; d < a.parameters.size(); ++d) {
    if (d >= a.lo.size() || !(a.hi[d] > a.lo[d])) continue;
    bool extends = false;
    for (const auto* s : {&a, &b})
      for (const auto& x : s->boxes)
        if (d < x.lo.size() && d < x.hi.size() && x.hi[d] > x.lo[d]) extends = true;
    if (extends) dims.push_back(d);
  }
  return dims;
}

bool BoxFits(const BoxRecord& x, std::size_t np) { return x.lo.size() == np && x.hi.size() == np; }

double BoxVolume(const BoxRecord& x, const BoxRecord* y, const StoredStage& stage,
                 const std::vector<std::size_t>& dims) {
  double v = 1.0;
  for (std::size_t d : dims) {
    double lo = x.lo[d], hi = x.hi[d];
    if (y) {
      lo = std::max(lo, y->lo[d]);
      hi = std::min(hi, y->hi[d]);
    }
    if (!(hi > lo)) return 0.0;
    v *= (hi - lo) / (stage.hi[d] - stage.lo[d]);
  }
  return v;
}

std::array<double, 3> LabelFractions(const StoredStage& st, const StoredStage& box_of,
                                     const std::vector<std::size_t>& dims) {
  std::array<double, 3> f{0.0, 0.0, 0.0};
  for (const auto& x : st.boxes)
    if (BoxFits(x, box_of.parameters.size()))
      f[static_cast<std::size_t>(x.label)] += BoxVolume(x, nullptr, box_of, dims);
  return f;
}

std::vector<std::size_t> VaryingDims(const StoredStage& st) {
  std::vector<std::size_t> dims;
  for (std::size_t k = 0; k < st.parameters.size(); ++k) {
    bool varies = st.samples.size() < 2;
    for (const auto& s : st.samples)
      varies = varies || (k < s.params.size() && s.params[k] != st.samples[0].params[k]);
    if (varies) dims.push_back(k);
  }
  return dims;
}

std::vector<const SampleRecord*> FailingSamples(const StoredStage& st, std::size_t k) {
  std::vector<const SampleRecord*> failing;
  for (const auto& s : st.samples)
    if (k < s.verdicts.size() && !s.verdicts[k].pass) failing.push_back(&s);
  const auto margin = [k](const SampleRecord* s) {
    const double m = s->verdicts[k].margin;
    return std::isnan(m) ? -INFINITY : m;
  };
  std::stable_sort(failing.begin(), failing.end(),
                   [&](const SampleRecord* a, const SampleRecord* b) { return margin(a) < margin(b); });
  return failing;
}

std::vector<const BoxRecord*> UnclearedBoxes(const StoredStage& st) {
  std::vector<const BoxRecord*> bad;
  for (const auto& b : st.boxes)
    if (BoxFits(b, st.parameters.size()) && b.label != BoxLabel::kCleared) bad.push_back(&b);
  auto key = [](const BoxRecord* b) { return std::isnan(b->margin) ? INFINITY : b->margin; };
  std::stable_sort(bad.begin(), bad.end(), [&](const BoxRecord* a, const BoxRecord* b) {
    if (a->label != b->label) return a->label == BoxLabel::kNotCleared;
    return key(a) < key(b);
  });
  return bad;
}

std::vector<const StoredMuPeak*> MuPeaksNotBelowOne(const StoredStage& st, const std::string& curve,
                                                    std::size_t* total) {
  std::vector<const StoredMuPeak*> bad;
  *total = 0;
  for (const auto& p : st.mu_peaks) {
    if (p.curve != curve) continue;
    ++*total;
    if (!(p.upper < 1.0)) bad.push_back(&p);
  }
  std::stable_sort(bad.begin(), bad.end(),
                   [](const StoredMuPeak* a, const StoredMuPeak* b) { return a->upper > b->upper; });
  return bad;
}

std::vector<const StoredHilRun*> FailedHilRuns(const StoredStage& st) {
  std::vector<const StoredHilRun*> bad;
  for (const auto& r : st.hil_runs)
    if (r.verdict == "fail") bad.push_back(&r);
  std::stable_sort(bad.begin(), bad.end(),
                   [](const StoredHilRun* a, const StoredHilRun* b) { return a->margin < b->margin; });
  return bad;
}

}  // namespace clearance::compare
