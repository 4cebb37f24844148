// Comparator of sample-based stages (grid, nominal, probabilistic samples).
#include "clearance/compare/detail.h"

#include <cstdint>
#include <utility>

namespace clearance::compare::detail {

/// Points of a sample-based stage, per criterion (criterion index -1 = all criteria).
json ComparePoints(const StoredStage& b, const StoredStage& c, const CompareOptions& o,
                   bool gated, std::vector<std::string>* regressions,
                   std::vector<std::string>* improvements, std::string* mismatch) {
  // Pair the samples by index; the same index must be the same point.
  std::vector<std::pair<const SampleRecord*, const SampleRecord*>> pairs;
  {
    std::size_t j = 0;
    for (const auto& s : b.samples) {
      while (j < c.samples.size() && c.samples[j].index < s.index) ++j;
      const SampleRecord* m =
          j < c.samples.size() && c.samples[j].index == s.index ? &c.samples[j] : nullptr;
      if (m && !SameVector(s.params, m->params)) {
        *mismatch = "sample #" + std::to_string(s.index) +
                    " is at different parameter values in the two runs";
        return json::array();
      }
      pairs.emplace_back(&s, m);
    }
  }
  std::vector<std::pair<std::string, std::pair<int, int>>> crits;
  for (std::size_t k = 0; k < b.criteria.size(); ++k) {
    const int kc = IndexOf(c.criteria, b.criteria[k]);
    if (kc >= 0) crits.push_back({b.criteria[k], {static_cast<int>(k), kc}});
  }
  if (b.criteria.size() > 1 || crits.empty()) crits.push_back({"all", {-1, -1}});

  json out = json::array();
  const std::int64_t nb = static_cast<std::int64_t>(b.samples.size());
  const std::int64_t nc = static_cast<std::int64_t>(c.samples.size());
  for (const auto& cr : crits) {
    const int kb = cr.second.first, kc = cr.second.second;
    auto pass_b = [&](const SampleRecord& r) {
      return kb < 0 ? r.pass : (static_cast<std::size_t>(kb) < r.verdicts.size() && r.verdicts[static_cast<std::size_t>(kb)].pass);
    };
    auto pass_c = [&](const SampleRecord& r) {
      return kc < 0 ? r.pass : (static_cast<std::size_t>(kc) < r.verdicts.size() && r.verdicts[static_cast<std::size_t>(kc)].pass);
    };
    auto margin_b = [&](const SampleRecord& r) {
      return kb < 0 ? r.min_margin : r.verdicts[static_cast<std::size_t>(kb)].margin;
    };
    auto margin_c = [&](const SampleRecord& r) {
      return kc < 0 ? r.min_margin : r.verdicts[static_cast<std::size_t>(kc)].margin;
    };
    std::int64_t cleared_b = 0, cleared_c = 0, missing = 0;
    for (const auto& s : b.samples) cleared_b += pass_b(s) ? 1 : 0;
    for (const auto& s : c.samples) cleared_c += pass_c(s) ? 1 : 0;
    std::vector<std::pair<const SampleRecord*, const SampleRecord*>> lost, gained;
    for (const auto& pr : pairs) {
      const bool before = pass_b(*pr.first);
      const bool now = pr.second && pass_c(*pr.second);
      if (!pr.second) ++missing;
      if (before && !now) lost.push_back(pr);
      if (!before && now) gained.push_back(pr);
    }
    // Worst first: lowest candidate margin (missing points last); gained: highest first.
    auto cm = [&](const SampleRecord* r) { return r ? margin_c(*r) : INFINITY; };
    std::stable_sort(lost.begin(), lost.end(),
                     [&](const auto& x, const auto& y) { return cm(x.second) < cm(y.second); });
    std::stable_sort(gained.begin(), gained.end(),
                     [&](const auto& x, const auto& y) { return cm(x.second) > cm(y.second); });
    auto list = [&](const auto& v) {
      json a = json::array();
      for (std::size_t i = 0; i < v.size() && static_cast<int>(i) < o.max_listed; ++i) {
        const SampleRecord& s = *v[i].first;
        a.push_back({{"index", s.index},
                     {"params", ParamsObject(b.parameters, s.params)},
                     {"baseline_margin", Num(margin_b(s))},
                     {"candidate_margin", v[i].second ? Num(margin_c(*v[i].second)) : json(nullptr)},
                     {"missing", v[i].second == nullptr}});
      }
      return a;
    };
    const double fb = nb ? static_cast<double>(cleared_b) / static_cast<double>(nb) : kNaN;
    const double fc = nc ? static_cast<double>(cleared_c) / static_cast<double>(nc) : kNaN;
    const double lost_fraction =
        nb ? static_cast<double>(lost.size()) / static_cast<double>(nb) : 0.0;
    // A node lost on "all" is lost on some criterion: the conjunction is reported, gated only
    // when it is the stage's only entry.
    const bool gate_this = gated && (kb >= 0 || crits.size() == 1);
    const bool regression = gate_this && !lost.empty() && lost_fraction > o.tolerance_area;
    json e = {{"criterion", cr.first},
              {"kind", "points"},
              {"gated", gate_this},
              {"baseline", {{"n", nb}, {"cleared", cleared_b}, {"fraction", Num(fb)}}},
              {"candidate", {{"n", nc}, {"cleared", cleared_c}, {"fraction", Num(fc)}}},
              {"delta_fraction", Num(fc - fb)},
              {"lost", lost.size()},
              {"gained", gained.size()},
              {"missing", missing},
              {"lost_fraction", lost_fraction},
              {"regression", regression},
              {"lost_points", list(lost)},
              {"gained_points", list(gained)}};
    const std::string where = "stage '" + b.name + "' (" + b.method + "), criterion '" + cr.first + "'";
    if (regression) {
      std::string msg = where + ": " + std::to_string(lost.size()) + " of " + std::to_string(nb) +
                        " points cleared before are not cleared now (" + Pct(lost_fraction) +
                        " > tolerance " + Pct(o.tolerance_area) + "):";
      for (const auto& p : e["lost_points"])
        msg += " #" + std::to_string(p["index"].get<std::int64_t>()) + " [" +
               ParamsText(p["params"], b.parameters) + "]";
      if (lost.size() > e["lost_points"].size()) msg += " ...";
      regressions->push_back(msg);
    }
    if (!gained.empty())
      improvements->push_back(where + ": " + std::to_string(gained.size()) +
                              " points not cleared before are cleared now");
    out.push_back(std::move(e));
  }
  return out;
}

}  // namespace clearance::compare::detail
