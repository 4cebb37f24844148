// Comparator of box maps (polynomial stages), by geometric overlap of the two partitions.
#include "clearance/compare/detail.h"

#include <array>
#include <set>

#include "clearance/compare/findings.h"

namespace clearance::compare::detail {

json CompareBoxes(const StoredStage& b, const StoredStage& c, const CompareOptions& o,
                  std::vector<std::string>* regressions, std::vector<std::string>* improvements) {
  const std::size_t np = b.parameters.size();
  const std::vector<std::size_t> dims = ActiveDims(b, c);
  auto fractions = [&](const StoredStage& s) {
    const std::array<double, 3> f = LabelFractions(s, b, dims);
    return json{{"cleared", f[0]}, {"not_cleared", f[1]}, {"undetermined", f[2]}};
  };
  auto bounds = [&](const BoxRecord& x) {
    json o2 = json::object();
    for (std::size_t d : dims) o2[b.parameters[d]] = {Num(x.lo[d]), Num(x.hi[d])};
    return o2;
  };
  // For each cleared box of one run: the part of it the other run does not clear.
  struct Change {
    const BoxRecord* box;
    double volume, uncovered;
    std::set<std::string> labels;
  };
  auto changes = [&](const StoredStage& from, const StoredStage& to) {
    std::vector<Change> out;
    for (const auto& x : from.boxes) {
      if (x.label != BoxLabel::kCleared || !BoxFits(x, np)) continue;
      const double vx = BoxVolume(x, nullptr, b, dims);
      if (vx <= 0) continue;
      double covered = 0.0;
      std::set<std::string> labels;
      for (const auto& y : to.boxes) {
        if (!BoxFits(y, np)) continue;
        const double v = BoxVolume(x, &y, b, dims);
        if (v <= 0) continue;
        if (y.label == BoxLabel::kCleared) covered += v;
        else labels.insert(ToString(y.label));
      }
      const double uncovered = std::max(0.0, vx - covered);
      if (uncovered > 1e-9 * vx) {
        if (labels.empty()) labels.insert("no box");
        out.push_back({&x, vx, uncovered, labels});
      }
    }
    std::stable_sort(out.begin(), out.end(),
                     [](const Change& p, const Change& q) { return p.uncovered > q.uncovered; });
    return out;
  };
  const auto lost = changes(b, c), gained = changes(c, b);
  double lost_v = 0, gained_v = 0;
  for (const auto& x : lost) lost_v += x.uncovered;
  for (const auto& x : gained) gained_v += x.uncovered;
  auto list = [&](const std::vector<Change>& v, const char* now_key) {
    json a = json::array();
    for (std::size_t i = 0; i < v.size() && static_cast<int>(i) < o.max_listed; ++i)
      a.push_back({{"index", v[i].box->index},
                   {"bounds", bounds(*v[i].box)},
                   {"margin", Num(v[i].box->margin)},
                   {"volume_fraction", v[i].volume},
                   {"changed_fraction_of_box", v[i].uncovered / v[i].volume},
                   {now_key, std::vector<std::string>(v[i].labels.begin(), v[i].labels.end())}});
    return a;
  };
  const std::string crit = b.criteria.empty() ? "all" : b.criteria[0];
  const bool regression = lost_v > 1e-12 && lost_v > o.tolerance_area;
  json e = {{"criterion", crit},
            {"kind", "boxes"},
            {"gated", true},
            {"axes", json::array()},
            {"baseline", fractions(b)},
            {"candidate", fractions(c)},
            {"lost_volume_fraction", lost_v},
            {"gained_volume_fraction", gained_v},
            {"lost", lost.size()},
            {"gained", gained.size()},
            {"regression", regression},
            {"lost_boxes", list(lost, "candidate_labels")},
            {"gained_boxes", list(gained, "baseline_labels")}};
  for (std::size_t d : dims) e["axes"].push_back(b.parameters[d]);
  e["delta_fraction"] =
      e["candidate"]["cleared"].get<double>() - e["baseline"]["cleared"].get<double>();
  const std::string where = "stage '" + b.name + "' (" + b.method + "), criterion '" + crit + "'";
  if (regression) {
    std::string msg = where + ": " + Pct(lost_v) + " of the box cleared before is not cleared now (> tolerance " +
                      Pct(o.tolerance_area) + "), in " + std::to_string(lost.size()) + " baseline boxes:";
    for (const auto& x : e["lost_boxes"]) {
      msg += " #" + std::to_string(x["index"].get<std::int64_t>()) + " [";
      std::string bs;
      for (std::size_t d : dims) {
        const json& v = x["bounds"][b.parameters[d]];
        bs += (bs.empty() ? "" : " ") + b.parameters[d] + "=" + G(v[0], 5) + ".." + G(v[1], 5);
      }
      msg += bs + "]";
    }
    if (lost.size() > e["lost_boxes"].size()) msg += " ...";
    regressions->push_back(msg);
  }
  if (gained_v > 1e-12)
    improvements->push_back(where + ": " + Pct(gained_v) + " of the box not cleared before is cleared now");
  return e;
}

}  // namespace clearance::compare::detail
