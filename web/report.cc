#include "web/report.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <set>

#include "web/http_error.h"
#include "web/render.h"

namespace clearrig::web {
namespace {

using nlohmann::json;
using render::Esc;
using render::Fmt;
using render::At;
using render::Idx;
using render::D;
using render::Num;
using render::S;
using render::B;
using render::I;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Samples read per page while looking for each criterion's worst margin (JsonReader's limit).
constexpr std::int64_t kSamplePage = 10000;
constexpr int kMaxSamplePages = 20;
// A mu stage with more design points than this shows its curves in the report's appendix.
constexpr std::size_t kInlineMuCurves = 2;
// Most not-cleared cells or boxes of one map split into connected regions.
constexpr std::size_t kMaxRegionItems = 5000;

// `j` when it is an object, else an empty object (value() on anything else throws).
json ObjectOr(const json& j) { return j.is_object() ? j : json::object(); }
// `j` when it is an array, else an empty one.
json ArrayOrEmpty(const json& j) { return j.is_array() ? j : json::array(); }
// Array `j` with every element that is not an object replaced by an empty one (indices kept),
// so each can be read with value(); an empty array when `j` is not one.
json ArrayOf(const json& j) {
  json out = json::array();
  if (j.is_array())
    for (const json& e : j) out.push_back(e.is_object() ? e : json::object());
  return out;
}


std::string Percent(double f) { return std::isfinite(f) ? Fmt(100.0 * f, 4) + " %" : "–"; }

// "name=value, ..." of a parameter object; only the names in `only` when it is not empty.
std::string ParamsText(const json& params, const std::vector<std::string>& only = {}) {
  std::string s;
  for (const auto& [k, v] : params.items())
    if (only.empty() || std::find(only.begin(), only.end(), k) != only.end())
      s += (s.empty() ? "" : ", ") + Esc(k) + "=" + Fmt(v);
  return s;
}

// The parameters a stage varies, when it says (its `axes` setting): a worst case is located by
// those; the others stay at their nominal.
std::vector<std::string> SweptAxes(const json& stage) {
  std::vector<std::string> out;
  for (const json& a : At(At(stage, "settings"), "axes"))
    if (a.is_string()) out.push_back(a.get<std::string>());
  return out;
}

std::string StatusCell(const std::string& status) {
  std::string cls = status;
  std::replace(cls.begin(), cls.end(), ' ', '_');
  return "<span class=\"verdict " + Esc(cls) + "\">" + Esc(status) + "</span>";
}

// The default map plane of a stage: its `axes` setting (grid, polynomial) when it names two
// of its parameters, else its first two parameters; empty when it has fewer.
std::pair<std::string, std::string> DefaultAxes(const json& stage) {
  const json& p = At(stage, "parameters");
  if (!p.is_array() || p.size() < 2) return {};
  const json settings = stage.value("settings", json::object());
  const json axes = settings.is_object() ? settings.value("axes", json()) : json();
  if (axes.is_array() && axes.size() >= 2 && axes[0].is_string() && axes[1].is_string() && axes[0] != axes[1]) {
    int found = 0;
    for (const json& q : p)
      if (S(q, "name") == axes[0] || S(q, "name") == axes[1]) ++found;
    if (found == 2) return {axes[0].get<std::string>(), axes[1].get<std::string>()};
  }
  return {p[0].value("name", ""), p[1].value("name", "")};
}

bool HasMap(const json& stage) {
  const json& n = At(stage, "counts");
  if (S(stage, "method") == "hil" || S(stage, "method") == "mu") return false;
  if (DefaultAxes(stage).first.empty()) return false;
  return I(n, "boxes") > 0 || I(n, "samples") > 0;
}

std::optional<json> StageMap(DataSource& data, const json& campaign, const json& stage,
                             const std::string& x, const std::string& y,
                             const std::map<std::string, double>& at, const std::string& criterion) {
  return data.MapSlice(At(campaign, "id").get<std::int64_t>(), At(stage, "id").get<std::int64_t>(), x, y, at,
                       10000, 0, criterion);
}

// Worst margin (and where) of each criterion over the stored samples, lowest min_margin first.
// A sample's min_margin bounds each of its criterion margins from below, so once a criterion's
// worst found is at or below the last min_margin read, no later sample can beat it; the scan
// stops there unless `count_all` (then it reads on to count the passes), and after
// kMaxSamplePages pages in any case (then a figure not settled is a bound: `exact` false).
struct WorstCase {
  double margin = std::numeric_limits<double>::infinity();
  std::string where;
  bool exact = true;
  std::int64_t passed = 0, n = 0;  // counted over the samples read
};
struct SampleScan {
  std::map<std::string, WorstCase> worst;
  bool read_all = false;  // every stored sample was read (the counts are complete)
};
SampleScan ScanSamples(DataSource& data, const json& campaign, const json& stage, bool count_all) {
  SampleScan scan;
  const std::vector<std::string> swept = SweptAxes(stage);
  for (const json& c : At(stage, "criteria")) scan.worst[c.get<std::string>()];
  if (At(stage, "counts").value("samples", 0) == 0) {
    scan.read_all = true;
    return scan;
  }
  double last = -std::numeric_limits<double>::infinity();
  std::int64_t offset = 0, total = 0;
  for (int page = 0; page < kMaxSamplePages; ++page) {
    const auto doc = data.Samples(At(campaign, "id").get<std::int64_t>(), At(stage, "id").get<std::int64_t>(), "all",
                                  kSamplePage, offset);
    if (!doc) break;
    total = doc->value("total", 0);
    for (const json& s : At((*doc), "items")) {
      const double mm = Num(s, "min_margin");
      if (std::isfinite(mm)) last = mm;
      for (const json& v : At(s, "verdicts")) {
        auto it = scan.worst.find(S(v, "criterion"));
        if (it == scan.worst.end()) continue;
        ++it->second.n;
        if (B(v, "pass", false)) ++it->second.passed;
        const double m = Num(v, "margin");
        if (!std::isfinite(m) || m >= it->second.margin) continue;
        it->second.margin = m;
        it->second.where = ParamsText(At(s, "params"), swept);
      }
    }
    offset += kSamplePage;
    if (offset >= total) {
      scan.read_all = true;
      return scan;
    }
    bool settled = !count_all;
    for (const auto& [name, w] : scan.worst) settled = settled && w.margin <= last;
    if (settled) return scan;
  }
  for (auto& [name, w] : scan.worst) w.exact = w.margin <= last;
  return scan;
}

std::string Cleared(std::int64_t passed, std::int64_t n) {
  return std::to_string(passed) + " of " + std::to_string(n) + " (" +
         Percent(n > 0 ? static_cast<double>(passed) / static_cast<double>(n) : kNaN) + ")";
}

// ---- regions in words ----
struct Item {
  double x0, x1, y0, y1, margin;
};
bool Touch(const Item& a, const Item& b) {
  const double ex = 1e-9 * (std::abs(a.x1 - a.x0) + std::abs(b.x1 - b.x0));
  const double ey = 1e-9 * (std::abs(a.y1 - a.y0) + std::abs(b.y1 - b.y0));
  const bool ox = a.x0 <= b.x1 + ex && b.x0 <= a.x1 + ex;
  const bool oy = a.y0 <= b.y1 + ey && b.y0 <= a.y1 + ey;
  const bool px = std::min(a.x1, b.x1) - std::max(a.x0, b.x0) > ex;  // positive overlap
  const bool py = std::min(a.y1, b.y1) - std::max(a.y0, b.y0) > ey;
  return (ox && py) || (oy && px);  // a shared edge, not a corner
}
std::size_t Find(std::vector<std::size_t>& parent, std::size_t i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

}  // namespace

std::vector<VerdictLine> StageVerdicts(DataSource& data, const json& campaign, const json& stage) {
  std::vector<VerdictLine> out;
  const std::string method = S(stage, "method"), status = S(stage, "status");
  const json summary = ObjectOr(At(stage, "summary"));
  const bool complete = status == "completed";
  auto line = [&](const std::string& criterion) {
    VerdictLine l;
    l.stage = S(stage, "name");
    l.stage_id = I(stage, "id");
    l.method = method;
    l.criterion = criterion;
    return l;
  };
  auto finish = [&](VerdictLine l, bool cleared, bool undetermined = false) {
    l.status = !complete ? "incomplete" : undetermined ? "undetermined" : cleared ? "cleared" : "not cleared";
    out.push_back(std::move(l));
  };
  if (method == "nominal" || method == "grid" || method == "probabilistic") {
    const json per = ObjectOr(At(summary, "criteria"));
    // Counts from the stored summary; from the samples themselves when it has none.
    const auto scan = ScanSamples(data, campaign, stage, per.empty());
    const auto& worst = scan.worst;
    for (const json& cj : At(stage, "criteria")) {
      const std::string c = cj.get<std::string>();
      VerdictLine l = line(c);
      json s = ObjectOr(At(per, c.c_str()));
      const auto counted = worst.find(c);
      if (s.empty() && scan.read_all && counted != worst.end()) {
        s = {{"passed", counted->second.passed}, {"passes", counted->second.passed}, {"trials", counted->second.n}};
      }
      const std::int64_t nodes = s.empty() ? std::int64_t{0}
                                 : per.empty() ? counted->second.n
                                               : (method == "nominal" ? I(summary, "evaluated")
                                                                      : I(summary, "nodes", I(summary, "evaluated")));
      bool cleared = false, undetermined = false;
      if (per.empty() && !scan.read_all) {
        // Neither a stored summary nor all samples read: no count, so no verdict.
        l.result = "not counted (no stored summary; more than " + std::to_string(kMaxSamplePages * kSamplePage) +
                   " samples)";
        undetermined = true;
      } else if (method == "probabilistic") {
        const std::int64_t passes = I(s, "passes"), trials = I(s, "trials");
        const double prob = s.contains("probability") ? Num(s, "probability")
                            : trials > 0 ? static_cast<double>(passes) / static_cast<double>(trials) : kNaN;
        l.result = "P = " + Fmt(prob) + " (" + std::to_string(passes) + "/" + std::to_string(trials) + ")";
        if (s.contains("ci_lo"))
          l.interval = "[" + Fmt(Num(s, "ci_lo")) + ", " + Fmt(Num(s, "ci_hi")) + "] at " +
                       Percent(Num(summary, "confidence")) + " (Clopper-Pearson)";
        cleared = trials > 0 && passes == trials;
        undetermined = trials == 0;  // nothing sampled: no evidence either way
      } else {
        const std::int64_t passed = I(s, "passed");
        l.result = method == "nominal" ? (passed == nodes && nodes > 0 ? "pass" : "fail") : Cleared(passed, nodes) + " nodes";
        cleared = nodes > 0 && passed == nodes;
        undetermined = nodes == 0;
      }
      const auto it = worst.find(c);
      if (it != worst.end() && std::isfinite(it->second.margin)) {
        l.worst_margin = it->second.margin;
        l.where = method == "nominal" ? std::string("the nominal point")
                                      : it->second.where + (it->second.exact ? "" : " (lowest of the samples read)");
      }
      finish(std::move(l), cleared, undetermined);
    }
  } else if (method == "polynomial") {
    std::string names;
    for (const json& c : At(stage, "criteria")) names += (names.empty() ? "" : ", ") + c.get<std::string>();
    VerdictLine l = line(names);
    const double cf = Num(summary, "cleared_fraction"), nf = Num(summary, "not_cleared_fraction"),
                 uf = Num(summary, "undetermined_fraction");
    l.result = "box volume cleared " + Percent(cf) + ", not cleared " + Percent(nf) + ", undetermined " + Percent(uf);
    l.interval = "certified on " + Fmt(Num(summary, "boxes")) + " boxes (" + Fmt(Num(summary, "evaluations")) +
                 " evaluations)";
    const auto [x, y] = DefaultAxes(stage);
    if (!x.empty()) {
      if (const auto map = StageMap(data, campaign, stage, x, y, {}, "")) {
        double worst = std::numeric_limits<double>::infinity();
        for (const json& b : At((*map), "items")) {
          const double m = Num(b, "margin");
          if (std::isfinite(m) && m < worst) {
            worst = m;
            l.where = Esc(x) + " " + Fmt(Idx(At(b, "x"), 0)) + "–" + Fmt(Idx(At(b, "x"), 1)) + ", " + Esc(y) + " " + Fmt(Idx(At(b, "y"), 0)) + "–" +
                      Fmt(Idx(At(b, "y"), 1)) + " (box centre)";
          }
        }
        if (std::isfinite(worst)) l.worst_margin = worst;
      }
    }
    // The method's certified labels decide: any not-cleared volume is not cleared; else all of
    // the box cleared (to rounding, as the method itself counts) is cleared; else undetermined.
    const bool all_cleared = cf >= 1.0 - 1e-12 && !(nf > 0) && !(uf > 0);
    finish(std::move(l), all_cleared, !(nf > 0) && !all_cleared);
  } else if (method == "mu") {
    if (summary.contains("points")) {
      // The QTW robustness study: each figure cleared where it stays below 1 at every design point.
      for (const json& cj : At(stage, "criteria")) {
        const std::string c = cj.get<std::string>();
        VerdictLine l = line(c);
        std::int64_t below = 0, n = 0;
        double worst = -std::numeric_limits<double>::infinity();
        for (const json& point : At(summary, "points")) {
          const json p = ObjectOr(point);
          // J_RP is judged on its certificate over the band where the stage stored one (issue
          // 16), as the stage's own criteria are; a point without a finite figure, or whose loop
          // is not stable, is not below 1 (never skipped).
          const bool cert = c == "j_rp" && p.contains("j_rp_certified");
          const double v = Num(p, cert ? "j_rp_certified" : c.c_str());
          if (!p.contains(c)) continue;
          ++n;
          if (std::isfinite(v) && v < 1 && B(p, "nominally_stable", true)) ++below;
          if (!std::isfinite(v)) continue;
          if (v > worst) {
            worst = v;
            l.where = "point " + Fmt(p.value("point", json())) + ", " + Fmt(p.value("schedule", json())) + ", " +
                      Fmt(p.value("weights", json())) + " at " + Fmt(Num(p, (c + "_peak_rad_s").c_str())) + " rad/s";
          }
        }
        l.result = "peak < 1 at " + Cleared(below, n) + " design points";
        if (std::isfinite(worst)) {
          l.worst_margin = 1.0 - worst;
          l.interval = "highest peak " + Fmt(worst);
        }
        finish(std::move(l), n > 0 && below == n, n == 0);
      }
    } else {
      VerdictLine l = line(At(stage, "criteria").empty() ? "mu" : Idx(At(stage, "criteria"), 0).get<std::string>());
      // The verdict rests on the upper bound certified over the whole band when the stage has one
      // (issue 16; stages stored before it: the grid peak's upper bound).
      const double grid_up = Num(summary, "mu_upper"), lo = Num(summary, "mu_lower");
      const bool has_cert = summary.is_object() && summary.contains("mu_upper_certified");
      const double up = has_cert ? Num(summary, "mu_upper_certified") : grid_up;
      l.result = "mu peak " + Fmt(grid_up) + " at " + Fmt(Num(summary, "peak_rad_s")) + " rad/s; stability margin " +
                 Fmt(Num(summary, "stability_margin"));
      l.interval = "[" + Fmt(lo) + ", " + Fmt(grid_up) + "] (lower, upper bound)" +
                   (has_cert ? std::isfinite(up) ? "; <= " + Fmt(up) + " at every frequency of the band" : "; not certified"
                             : std::string());
      if (std::isfinite(up)) l.worst_margin = 1.0 - up;
      l.where = "gain " + Fmt(summary.value("gain", json()));
      finish(std::move(l), std::isfinite(up) && up < 1, !std::isfinite(up));
    }
  } else if (method == "hil") {
    const auto runs = data.HilRuns(At(campaign, "id").get<std::int64_t>(), At(stage, "id").get<std::int64_t>(), 1000, 0);
    const std::int64_t flown = I(summary, "flown"), passed = I(summary, "passed"),
                       faults = I(summary, "rig_faults");
    VerdictLine l = line([&] {
      std::string names;
      for (const json& c : At(stage, "criteria")) names += (names.empty() ? "" : ", ") + c.get<std::string>();
      return names;
    }());
    l.result = "passed on the rig " + Cleared(passed, flown) + " points";
    l.interval = std::to_string(faults) + " rig faults; rig and model agree at " +
                 std::to_string(I(summary, "model_agreement")) + " of " + std::to_string(I(summary, "judged"));
    if (runs) {
      double worst = std::numeric_limits<double>::infinity();
      for (const json& r : At((*runs), "items")) {
        const double m = Num(r, "margin");
        if (std::isfinite(m) && m < worst) {
          worst = m;
          l.where = Esc(S(r, "point_label"));
        }
      }
      if (std::isfinite(worst)) l.worst_margin = worst;
    }
    finish(std::move(l), flown > 0 && passed == flown, flown == 0 || (faults > 0 && passed + faults == flown));
  }
  return out;
}

std::vector<std::string> NotClearedRegions(DataSource& data, const json& campaign, const json& stage) {
  std::vector<std::string> out;
  if (!HasMap(stage) || S(stage, "method") == "nominal") return out;
  const auto [x, y] = DefaultAxes(stage);
  std::vector<std::string> criteria;
  if (At(stage, "counts").value("boxes", 0) > 0) {
    criteria.push_back("");
  } else {
    for (const json& c : At(stage, "criteria")) criteria.push_back(c.get<std::string>());
  }
  for (const std::string& c : criteria) {
    const auto map = StageMap(data, campaign, stage, x, y, {}, c);
    if (!map || At((*map), "kind") == "points") continue;
    std::vector<Item> bad;
    for (const json& b : At((*map), "items")) {
      if (S(b, "label") != "not_cleared" || !At(b, "x").is_array()) continue;
      const Item item{D(Idx(At(b, "x"), 0)), D(Idx(At(b, "x"), 1)), D(Idx(At(b, "y"), 0)), D(Idx(At(b, "y"), 1)),
                      Num(b, "margin")};
      if (!std::isfinite(item.x0 + item.x1 + item.y0 + item.y1)) continue;  // a stored NaN bound
      bad.push_back(item);
    }
    // Up to kMaxRegionItems cells are joined into regions (a quadratic search); more are
    // described by their one bounding box, and the sentence says so.
    const bool joined = bad.size() <= kMaxRegionItems;
    if (bad.empty()) continue;
    std::vector<std::size_t> parent(bad.size());
    std::iota(parent.begin(), parent.end(), std::size_t{0});
    if (joined)
      for (std::size_t i = 0; i < bad.size(); ++i)
        for (std::size_t j = i + 1; j < bad.size(); ++j)
          if (Touch(bad[i], bad[j])) parent[Find(parent, i)] = Find(parent, j);
    std::map<std::size_t, std::vector<std::size_t>> groups;
    for (std::size_t i = 0; i < bad.size(); ++i) groups[joined ? Find(parent, i) : 0].push_back(i);
    std::vector<std::pair<double, std::string>> sentences;
    for (const auto& [root, members] : groups) {
      Item box{std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
               std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
               std::numeric_limits<double>::infinity()};
      for (std::size_t i : members) {
        box.x0 = std::min(box.x0, bad[i].x0);
        box.x1 = std::max(box.x1, bad[i].x1);
        box.y0 = std::min(box.y0, bad[i].y0);
        box.y1 = std::max(box.y1, bad[i].y1);
        if (std::isfinite(bad[i].margin)) box.margin = std::min(box.margin, bad[i].margin);
      }
      // Cells reach halfway past the outer grid values; the words keep to the stage's range.
      const auto clip = [](double v, const json& axis) {
        const double lo = Num(axis, "lo"), hi = Num(axis, "hi");
        return std::isfinite(lo) && std::isfinite(hi) ? std::clamp(v, lo, hi) : v;
      };
      box.x0 = clip(box.x0, At((*map), "x"));
      box.x1 = clip(box.x1, At((*map), "x"));
      box.y0 = clip(box.y0, At((*map), "y"));
      box.y1 = clip(box.y1, At((*map), "y"));
      const std::string unit = At((*map), "kind") == "boxes" ? " boxes" : " nodes";
      std::string s = Esc(x) + " " + Fmt(box.x0, 3) + "–" + Fmt(box.x1, 3) + " × " + Esc(y) + " " + Fmt(box.y0, 3) +
                      "–" + Fmt(box.y1, 3) + ": " + (c.empty() ? "not cleared" : Esc(c) + " not met") + " (" +
                      std::to_string(members.size()) + unit + (joined ? "" : ", not split into regions: their bounding box") +
                      (std::isfinite(box.margin) ? ", worst margin " + Fmt(box.margin) : "") + ")";
      sentences.emplace_back(box.margin, s);
    }
    std::sort(sentences.begin(), sentences.end());
    // The words are on the slice at the nominal of the other parameters: named when there are
    // few, counted when there are many (the stage's map and summary give the values).
    std::string at;
    const json& at_doc = At((*map), "at");
    if (at_doc.size() <= 3) {
      for (const auto& [k, v] : at_doc.items()) at += (at.empty() ? "" : ", ") + Esc(k) + "=" + Fmt(v);
    } else {
      at = "the nominal of the " + std::to_string(at_doc.size()) + " other parameters";
    }
    for (const auto& [m, s] : sentences)
      out.push_back(Esc(S(stage, "name")) + ": " + s + (at.empty() ? "" : " [slice at " + at + "]"));
  }
  return out;
}

namespace {

std::string VerdictTable(const std::vector<VerdictLine>& lines) {
  std::vector<std::vector<std::string>> rows;
  for (const VerdictLine& l : lines)
    rows.push_back({"<a href=\"#stage-" + std::to_string(l.stage_id) + "\">" + Esc(l.stage) + "</a>",
                    Esc(l.method), Esc(l.criterion), StatusCell(l.status), l.result, l.interval,
                    l.worst_margin ? Fmt(*l.worst_margin) : "–", l.where});
  return render::Table({"stage", "method", "criterion", "verdict", "result", "interval / bound", "worst margin",
                        "where"},
                       rows, "verdicts");
}

std::string SummaryTable(const json& stage) {
  std::vector<std::vector<std::string>> rows;
  const json summary = ObjectOr(At(stage, "summary"));
  for (const auto& [k, v] : summary.items()) {
    if (k == "criteria" || k == "points" || k == "runs" || k == "all") continue;  // shown by their own tables
    std::string cell;
    if (v.is_array()) {
      if (v.size() > 20) continue;
      for (const json& e : v) cell += (cell.empty() ? "" : ", ") + Fmt(e);
    } else if (v.is_object()) {
      cell = Esc(v.dump());
    } else {
      cell = Fmt(v, 6);
    }
    std::string label = k;
    std::replace(label.begin(), label.end(), '_', ' ');
    rows.push_back({Esc(label), cell});
  }
  std::string settings;
  const json stage_settings = stage.value("settings", json::object());
  for (const auto& [k, v] : stage_settings.items())
    settings += (settings.empty() ? "" : "; ") + Esc(k) + ": " + Esc(v.is_string() ? v.get<std::string>() : v.dump());
  if (!settings.empty()) rows.push_back({"settings", settings});
  return render::Table({"summary", "value"}, rows, "summary");
}

std::string MuTable(const json& stage) {
  // Seed-002 Table 14 layout: one table per weight set, a row per design point, and per gain
  // schedule (controller) the three cost functions J_RS, J_NP, J_RP (J_RP's lower bound below
  // it); peaks at or above 1 in red, a design point not nominally stable marked. Each J_RP links
  // to that design point's curves (data-design-point).
  const json& points = At(At(stage, "summary"), "points");
  std::vector<std::string> weights, schedules, names;
  std::map<std::string, json> cell;  // "point|schedule|weights" -> the summary entry
  auto add = [](std::vector<std::string>& v, const std::string& x) {
    if (std::find(v.begin(), v.end(), x) == v.end()) v.push_back(x);
  };
  for (const json& point : points) {
    const json p = ObjectOr(point);
    const std::string name = S(p, "point"), sched = S(p, "schedule"), w = S(p, "weights");
    add(names, name);
    add(schedules, sched);
    add(weights, w);
    cell[name + "|" + sched + "|" + w] = p;
  }
  auto peak = [](const json& p, const char* k) {
    const double v = Num(p, k);
    return std::isfinite(v) && v >= 1 ? "<b class=\"over\">" + Fmt(v) + "</b>" : Fmt(v);
  };
  std::string out;
  for (const std::string& w : weights) {
    out += "<table class=\"mu-table\" data-weights=\"" + Esc(w) + "\"><thead><tr><th rowspan=\"2\">design point<br>(weights " +
           Esc(w) + ")</th>";
    for (const std::string& sched : schedules) out += "<th colspan=\"3\">" + Esc(sched) + "</th>";
    out += "</tr><tr>";
    for (std::size_t k = 0; k < schedules.size(); ++k)
      out += "<th>J_RS <span class=\"muted\">(exact l)</span></th><th>J_NP</th><th>J_RP [lower, certified] <span class=\"muted\">(exact l)</span></th>";
    out += "</tr></thead><tbody>";
    for (const std::string& name : names) {
      out += "<tr><td>" + Esc(name) + "</td>";
      for (const std::string& sched : schedules) {
        const auto it = cell.find(name + "|" + sched + "|" + w);
        if (it == cell.end()) {
          out += "<td>–</td><td>–</td><td>–</td>";
          continue;
        }
        const json& p = it->second;
        const std::string dp = name + "/" + sched + "/" + w;
        // J_RP's certificate over the sweep band beside its lower bound ("≤ x"; absent in stages
        // stored before issue 16, "not certified" when stored as null with a stable loop).
        const json& cj = At(p, "j_rp_certified");
        const std::string certified =
            cj.is_number() ? ", ≤ " + Fmt(cj.get<double>(), 4)
                           : (p.contains("j_rp_exact_l") && B(p, "nominally_stable", true) ? ", not certified" : "");
        // The exact-l figures (stages stored before they existed have none: no parenthesis).
        auto exact = [&](const char* k) {
          const double v = Num(p, k);
          return std::isfinite(v) ? " <span class=\"muted exact-l\">(" + peak(p, k) + ")</span>" : std::string();
        };
        out += "<td>" + peak(p, "j_rs") + exact("j_rs_exact_l") + "</td><td>" + peak(p, "j_np") +
               "</td><td><a class=\"mu-point\" data-design-point=\"" + Esc(dp) + "\" href=\"#mu-" + Esc(dp) + "\">" +
               peak(p, "j_rp") + "</a> <span class=\"muted\">[" + Fmt(Num(p, "j_rp_lower")) + certified + "]</span>" +
               exact("j_rp_exact_l") + (B(p, "nominally_stable", true) ? "" : " <b class=\"over\">unstable</b>") + "</td>";
      }
      out += "</tr>";
    }
    out += "</tbody></table>";
  }
  return out;
}

std::string SensitivityBars(const json& summary) {
  // Parametric mu sensitivities as a ranked bar chart (largest first).
  const json& names = At(summary, "parameters");
  const json& sens = At(summary, "sensitivity");
  if (!names.is_array() || !sens.is_array() || names.size() != sens.size() || names.empty()) return "";
  std::vector<std::pair<double, std::string>> bars;
  for (std::size_t k = 0; k < names.size(); ++k)
    bars.emplace_back(sens[k].is_number() ? sens[k].get<double>() : 0.0, names[k].get<std::string>());
  std::sort(bars.begin(), bars.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  const double top = bars.front().first > 0 ? bars.front().first : 1;
  const int w = 460, row = 18, h = static_cast<int>(bars.size()) * row + 10;
  std::string svg = "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"plot bars\" width=\"" + std::to_string(w) +
                    "\" height=\"" + std::to_string(h) + "\" viewBox=\"0 0 " + std::to_string(w) + " " +
                    std::to_string(h) + "\" data-bar-count=\"" + std::to_string(bars.size()) + "\">";
  for (std::size_t k = 0; k < bars.size(); ++k) {
    const double y = 5 + static_cast<double>(k) * row;
    const double len = std::max(0.0, bars[k].first / top) * (w - 190);
    svg += "<text x=\"96\" y=\"" + Fmt(y + 12, 6) + "\" text-anchor=\"end\">" + Esc(bars[k].second) + "</text>";
    svg += "<rect class=\"bar\" x=\"100\" y=\"" + Fmt(y + 2, 6) + "\" width=\"" + Fmt(len, 6) + "\" height=\"" +
           std::to_string(row - 5) + "\"><title>" + Esc(bars[k].second) + ": " + Fmt(bars[k].first) + "</title></rect>";
    svg += "<text x=\"" + Fmt(104 + len, 6) + "\" y=\"" + Fmt(y + 12, 6) + "\">" + Fmt(bars[k].first, 3) + "</text>";
  }
  return "<figure class=\"plot-figure\"><figcaption>mu sensitivity per parameter (ranked)</figcaption>" + svg +
         "</svg></figure>";
}

std::string ProbabilityFigure(const json& prob) {
  std::vector<render::Series> series;
  for (const json& c : At(prob, "curves")) {
    render::Series s;
    s.label = S(c, "criterion") + (S(c, "candidate").empty() ? "" : " / " + S(c, "candidate"));
    s.dots = true;
    for (const json& q : At(c, "points")) {
      s.x.push_back(Num(q, "rho"));
      s.y.push_back(Num(q, "p_hat"));
      s.band_lo.push_back(Num(q, "ci_lo"));
      s.band_hi.push_back(Num(q, "ci_hi"));
    }
    series.push_back(std::move(s));
  }
  render::PlotSpec spec;
  spec.width = 420;
  spec.x_label = "rho (range amplification)";
  spec.y_label = "P(pass)";
  spec.css_class = "prob";
  spec.y_range = std::make_pair(0.0, 1.0);
  return "<figure class=\"group\"><figcaption>Probability of passing vs range amplification (bands: "
         "Clopper-Pearson intervals)</figcaption>" +
         render::LinePlot(spec, series) + "</figure>";
}

std::string ProbabilityTable(const json& prob) {
  std::vector<std::vector<std::string>> rows;
  for (const json& it : At(prob, "items"))
    rows.push_back({Esc(S(it, "criterion")), Esc(S(it, "candidate")), Fmt(Num(it, "rho")),
                    Fmt(it.value("passes", json())) + "/" + Fmt(it.value("n", json())), Fmt(Num(it, "p_hat")),
                    "[" + Fmt(Num(it, "ci_lo")) + ", " + Fmt(Num(it, "ci_hi")) + "]", Fmt(Num(it, "confidence")),
                    Fmt(Num(it, "chernoff_eps"))});
  return render::Table({"criterion", "candidate", "rho", "passes/n", "P", "interval", "confidence", "Chernoff eps"}, rows,
                       "prob-table");
}

std::string HilTable(const json& runs) {
  std::vector<std::vector<std::string>> rows;
  for (const json& r : At(runs, "items")) {
    const json agree = r.value("agreement", json());
    rows.push_back({"<a class=\"hil-run\" data-run=\"" + std::to_string(I(r, "id")) + "\" data-margin=\"" +
                        Fmt(Num(r, "margin"), 17) + "\" href=\"#run-" +
                        std::to_string(I(r, "id")) + "\">" + Esc(S(r, "point_label")) + "</a>",
                    StatusCell(S(r, "verdict")), Fmt(Num(r, "margin")),
                    At(r, "model").value("pass", false) ? "pass" : "fail", Fmt(Num(At(r, "model"), "margin")),
                    agree.is_null() ? "–" : agree.get<bool>() ? "yes" : "<b class=\"over\">NO</b>",
                    Esc(S(r, "fault")), Esc(S(r, "station"))});
  }
  return render::Table({"point", "rig", "rig margin", "model", "model margin", "agree", "fault", "station"}, rows,
                       "hil-table");
}

}  // namespace

std::string MuCurvesView(const json& mu, const std::string& design_point) {
  for (const json& dp : At(mu, "design_points")) {
    if (S(dp, "name") != design_point) continue;
    // Two plots: the uncertainty weight against l(w) (with the band fit's upper edge), and the
    // robustness curves.
    const auto is_weight = [](const std::string& n) { return n == "l" || n == "w_u" || n == "w_u_band"; };
    std::vector<render::Series> series, weight;
    for (const auto& [name, c] : At(dp, "curves").items()) {
      std::vector<render::Series>& into = is_weight(name) ? weight : series;
      render::Series s;
      const json peak = At(dp, "peaks").value(name, json::object());
      s.label = name + (peak.contains("upper") ? " (peak " + Fmt(Num(peak, "upper")) + " at " +
                                                     Fmt(Num(peak, "frequency_rad_s")) + " rad/s)"
                                               : "");
      if (name == "inv_ws" || name == "w_u_band") s.dash = "6 3";
      if (name == "j_rs_exact_l" || name == "j_rp_exact_l") s.dash = "3 2";
      for (std::size_t i = 0; i < At(c, "frequency_rad_s").size(); ++i) {
        s.x.push_back(Idx(At(c, "frequency_rad_s"), i).is_number() ? Idx(At(c, "frequency_rad_s"), i).get<double>() : kNaN);
        s.y.push_back(Idx(At(c, "upper"), i).is_number() ? Idx(At(c, "upper"), i).get<double>() : kNaN);
      }
      into.push_back(s);
      bool lower = false;
      for (const json& v : At(c, "lower")) lower = lower || v.is_number();
      if (lower) {
        render::Series l;
        l.label = name + " lower bound";
        l.dash = "2 2";
        l.width = 1;
        l.colour = render::Palette(into.size() - 1);
        l.x = s.x;
        for (const json& v : At(c, "lower")) l.y.push_back(v.is_number() ? v.get<double>() : kNaN);
        into.push_back(std::move(l));
      }
    }
    render::PlotSpec spec;
    spec.width = 420;
    spec.log_x = spec.log_y = true;
    spec.x_label = "frequency (rad/s)";
    spec.y_label = "magnitude";
    spec.css_class = "mu";
    spec.h_line = 1.0;
    spec.data = {{"design-point", design_point}};
    std::string plots;
    if (!weight.empty()) {
      render::PlotSpec ws = spec;
      ws.css_class = "mu-weight";
      ws.y_label = "|W_U|, l(w)";
      ws.h_line.reset();
      plots += render::LinePlot(ws, weight);
    }
    plots += render::LinePlot(spec, series);
    return "<figure class=\"group\" id=\"mu-" + Esc(design_point) + "\"><figcaption>" + Esc(design_point) +
           "</figcaption>" + plots + "</figure>";
  }
  return "<p class=\"error\">no design point " + Esc(design_point) + "</p>";
}

std::string HilRunView(const json& run) {
  const json t = run.value("trace", json::object());
  std::string out = "<div class=\"hil-run-view\" id=\"run-" + std::to_string(I(run, "id")) + "\" data-run=\"" +
                    std::to_string(I(run, "id")) + "\">";
  out += "<h4>HIL run " + std::to_string(I(run, "id")) + ": " + Esc(S(run, "point_label")) + " — rig " +
         StatusCell(S(run, "verdict")) + (S(run, "station").empty() ? "" : " on station " + Esc(At(run, "station").get<std::string>())) +
         (S(run, "fault").empty() ? "" : " (fault: " + Esc(At(run, "fault").get<std::string>()) + ")") + "</h4>";
  out += "<div class=\"muted\">" + ParamsText(run.value("params", json::object())) + "</div>";
  // The criteria judged on the rig trace beside the linear model's judgement of the same runs.
  std::vector<std::vector<std::string>> rows;
  // Stored as the rig wrote it: only objects are read as objects.
  const json details = ObjectOr(At(run, "details"));
  const json runs = ArrayOf(At(details, "runs"));
  const json model_runs = ArrayOf(At(details, "model_runs"));
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const json r = ObjectOr(runs[k]);
    const json m = ObjectOr(At(Idx(model_runs, k), "verdicts"));
    const json man = ObjectOr(At(r, "manoeuvre"));
    const json verdicts = ObjectOr(At(r, "verdicts"));
    for (const auto& [c, verdict] : verdicts.items()) {
      const json v = ObjectOr(verdict);
      const json mv = ObjectOr(At(m, c.c_str()));
      std::string metrics;
      const json m_rig = ObjectOr(At(At(r, "metrics"), c.c_str()));
      for (const auto& [mk, mval] : m_rig.items()) metrics += (metrics.empty() ? "" : ", ") + Esc(mk) + " " + Fmt(mval);
      rows.push_back({std::to_string(k + 1) + ". " + Esc(S(man, "kind")), Esc(c),
                      B(v, "pass", false) ? "pass" : "<b class=\"over\">fail</b>", Fmt(Num(v, "margin")),
                      mv.empty() ? "–" : B(mv, "pass", false) ? "pass" : "fail", Fmt(Num(mv, "margin")),
                      Esc(S(r, "outcome")), metrics});
    }
  }
  if (rows.empty())
    for (const json& v : run.value("verdicts", json::array()))
      rows.push_back({"–", Esc(S(v, "criterion")), B(v, "pass", false) ? "pass" : "<b class=\"over\">fail</b>",
                      Fmt(Num(v, "margin")), At(run, "model").value("pass", false) ? "pass" : "fail",
                      Fmt(Num(At(run, "model"), "margin")), "", ""});
  out += render::Table({"run", "criterion", "rig", "rig margin", "model", "model margin", "outcome", "metrics (rig)"}, rows,
                       "hil-criteria");
  // How it was flown: the rig's setup and the manoeuvres' cost, the faults injected, and each
  // node's loop statistics (docs/hil.md "What is stored").
  std::string setup = "mode " + Fmt(details.value("mode", json())) + " · plant " + Fmt(details.value("plant_rate_hz", json())) +
                      " Hz · frame divider " + Fmt(details.value("frame_divider", json()));
  for (std::size_t k = 0; k < runs.size(); ++k)
    setup += " · run " + std::to_string(k + 1) + ": " + Fmt(runs[k].value("steps", json())) + " steps in " +
             Fmt(runs[k].value("wall_s", json())) + " s";
  out += "<div class=\"muted\">" + setup + "</div>";
  const json faults = details.value("faults", json::array());
  if (faults.is_array() && !faults.empty()) {
    std::vector<std::vector<std::string>> fr;
    for (const json& fault : faults) {
      const json f = ObjectOr(fault);
      fr.push_back({Fmt(f.value("kind", json())), Fmt(f.value("channel", json())), Fmt(f.value("start_s", json())),
                    Fmt(f.value("end_s", json())), Fmt(f.value("value", json()))});
    }
    out += "<strong>Faults injected</strong>" + render::Table({"kind", "channel", "start (s)", "end (s)", "value"}, fr, "hil-faults");
  }
  const json nodes = details.value("nodes", json::array());
  if (nodes.is_array() && !nodes.empty()) {
    std::vector<std::vector<std::string>> nr;
    for (const json& node : nodes) {
      const json nd = ObjectOr(node);
      nr.push_back({Fmt(nd.value("name", json())), Fmt(nd.value("state", json())), Fmt(nd.value("loops", json())),
                    Fmt(nd.value("late_loops", json())), Fmt(nd.value("overruns", json())),
                    Fmt(nd.value("jitter_p50_ns", json())), Fmt(nd.value("jitter_p99_ns", json()))});
    }
    out += render::Table({"node", "state", "loops", "late loops", "overruns", "jitter p50 (ns)", "jitter p99 (ns)"}, nr,
                         "hil-nodes");
  }
  // One plot per unit (the channel name's suffix), so attitudes are not flattened by commands.
  std::vector<std::string> units;
  std::map<std::string, std::vector<std::string>> by_unit;
  auto unit_of = [](const std::string& c) {
    for (const char* u : {"_rad_s", "_rad", "_pct", "_deg", "_m_s", "_m", "_s"}) {
      const std::string su = u;
      if (c.size() > su.size() && c.compare(c.size() - su.size(), su.size(), su) == 0) return su.substr(1);
    }
    return std::string("value");
  };
  for (const json& c : t.value("channels", json::array())) {
    const std::string name = c.get<std::string>(), u = unit_of(name);
    if (!by_unit.count(u)) units.push_back(u);
    by_unit[u].push_back(name);
  }
  std::vector<double> time;
  for (const json& v : t.value("time_s", json::array())) time.push_back(v.is_number() ? v.get<double>() : kNaN);
  out += "<div class=\"row\">";
  // One trace plot of this run against rig time: y unit, data-unit key, CSS class.
  auto plot = [&](const std::vector<render::Series>& series, const std::string& unit, const std::string& key,
                  const std::string& css) {
    render::PlotSpec spec;
    spec.width = 420;
    spec.height = 200;
    spec.x_label = "rig time (s)";
    spec.y_label = unit;
    spec.css_class = css;
    spec.data = {{"run", std::to_string(I(run, "id"))}, {"unit", key}};
    out += render::LinePlot(spec, series);
  };
  // Rig vs model: the rig's command and response channels, and its effector commands, with the
  // model's of each run (stored with the run's model verdicts, details.model_runs[k].trace,
  // times from the onset) placed at the run's onset in the rig trace (trace_from_s[k] + start_s).
  {
    const json from = ArrayOrEmpty(At(details, "trace_from_s"));
    const double start_s = Num(details, "start_s");
    std::string response, command;
    std::map<std::string, render::Series> model;  // "" = the response, else an effector
    auto append = [&](const std::string& key, double onset, const json& ts, const json& ys) {
      render::Series& m = model[key];
      for (std::size_t i = 0; i < ts.size() && i < ys.size(); ++i) {
        m.x.push_back(std::isfinite(D(ts[i])) ? onset + D(ts[i]) : kNaN);
        m.y.push_back(D(ys[i]));
      }
      m.x.push_back(kNaN);  // a gap between runs
      m.y.push_back(kNaN);
    };
    for (std::size_t k = 0; k < model_runs.size(); ++k) {
      const json mt = ObjectOr(At(model_runs[k], "trace"));
      if (!At(mt, "time_s").is_array() || !std::isfinite(D(Idx(from, k)))) continue;
      response = S(mt, "response");
      command = S(mt, "command");
      const double onset = D(Idx(from, k)) + (std::isfinite(start_s) ? start_s : 0.0);
      append("", onset, At(mt, "time_s"), ArrayOrEmpty(At(mt, "response_values")));
      const json effectors = ObjectOr(At(mt, "effectors"));  // items() must not outlive it
      for (const auto& [name, vals] : effectors.items()) append(name, onset, At(mt, "time_s"), ArrayOrEmpty(vals));
    }
    const json& values = At(t, "values");
    auto rig = [&](const std::string& channel) {
      render::Series s;
      s.label = channel + " (rig)";
      s.x = time;
      s.width = 1.4;
      for (const json& v : ArrayOrEmpty(At(values, channel.c_str()))) s.y.push_back(D(v));
      return s;
    };
    auto dashed = [](render::Series m, const std::string& label, const std::string& colour) {
      m.label = label;
      m.dash = "5 3";
      m.colour = colour;
      m.width = 1.2;
      return m;
    };
    if (model.count("")) {
      std::vector<render::Series> series;
      for (const std::string& c : {command + "_rad", response + "_rad"})
        if (values.contains(c)) series.push_back(rig(c));
      series.push_back(dashed(model[""], response + " (model)", "#000000"));
      plot(series, "rad", "rig-vs-model", "trace rig-vs-model");
    }
    // Effectors: the rig's `<input>_cmd_pct` channel against the model's plant input.
    std::vector<render::Series> eff;
    std::size_t k = 0;
    for (const auto& [name, m] : model) {
      if (name.empty()) continue;
      const std::string channel = name + "_cmd_pct";
      if (!values.contains(channel)) continue;
      render::Series r = rig(channel);
      r.colour = render::Palette(k);
      eff.push_back(r);
      eff.push_back(dashed(m, name + " (model)", render::Palette(k)));
      ++k;
    }
    if (!eff.empty()) plot(eff, "pct", "effectors-rig-vs-model", "trace rig-vs-model");
  }
  for (const std::string& u : units) {
    std::vector<render::Series> series;
    for (const std::string& c : by_unit[u]) {
      render::Series s;
      s.label = c;
      s.x = time;
      s.width = 1.4;
      for (const json& v : At(At(t, "values"), c.c_str())) s.y.push_back(v.is_number() ? v.get<double>() : kNaN);
      series.push_back(std::move(s));
    }
    plot(series, u, u, "trace");
  }
  out += "</div>";
  return out + "</div>";
}

std::string CampaignView(DataSource& data, const json& campaign) {
  std::string out;
  const json progress = campaign.value("progress", json::object());
  out += "<div class=\"provenance muted\">campaign " + std::to_string(I(campaign, "id")) + " · status " +
         StatusCell(S(campaign, "status")) + " · seed " + Fmt(campaign.value("seed", json())) + " · text hash " +
         Esc(S(campaign, "text_hash")) + " · created " + Esc(S(campaign, "created_utc")) +
         (At(campaign, "finished_utc").is_string() ? " · finished " + Esc(At(campaign, "finished_utc").get<std::string>()) : "") +
         " · progress " + Fmt(progress.value("done", json())) + "/" + Fmt(progress.value("total", json())) +
         (S(campaign, "source_path").empty() ? "" : " · " + Esc(At(campaign, "source_path").get<std::string>())) +
         "</div>";
  std::vector<VerdictLine> lines;
  std::vector<std::string> regions;
  for (const json& stage : At(campaign, "stages")) {
    for (VerdictLine& l : StageVerdicts(data, campaign, stage)) lines.push_back(std::move(l));
    for (std::string& r : NotClearedRegions(data, campaign, stage)) regions.push_back(std::move(r));
  }
  out += "<h3>Verdict</h3>" + VerdictTable(lines);
  if (S(campaign, "status") != "completed")
    out += "<p class=\"warning\">The campaign is " + Esc(S(campaign, "status")) +
           ": stages not completed are <b>incomplete</b>, and no verdict is drawn from them.</p>";
  out += "<h3>Not cleared</h3>";
  if (regions.empty()) {
    out += "<p class=\"muted\">No not-cleared region on any stage map.</p>";
  } else {
    out += "<ul class=\"regions\">";
    const std::size_t shown = std::min<std::size_t>(regions.size(), 40);
    for (std::size_t k = 0; k < shown; ++k) out += "<li>" + regions[k] + "</li>";
    if (regions.size() > shown) out += "<li class=\"muted\">… and " + std::to_string(regions.size() - shown) + " more</li>";
    out += "</ul>";
  }
  return out;
}

std::string StageView(DataSource& data, const json& campaign, const json& stage, const StageViewOptions& o) {
  const std::int64_t cid = At(campaign, "id").get<std::int64_t>(), sid = At(stage, "id").get<std::int64_t>();
  const std::string method = S(stage, "method");
  const json& n = At(stage, "counts");
  std::string out = SummaryTable(stage);
  if (HasMap(stage)) {
    auto [x, y] = DefaultAxes(stage);
    if (!o.x.empty()) x = o.x;
    if (!o.y.empty()) y = o.y;
    std::vector<std::string> criteria = o.criteria;
    if (criteria.empty()) {
      criteria.push_back("");
      if (o.report && I(n, "boxes") == 0 && At(stage, "criteria").size() > 1 && method != "nominal")
        for (const json& c : At(stage, "criteria")) criteria.push_back(c.get<std::string>());
    }
    std::optional<std::pair<double, double>> nominal;
    double nx = kNaN, ny = kNaN;
    for (const json& p : At(stage, "parameters")) {
      if (S(p, "name") == x) nx = Num(p, "nominal");
      if (S(p, "name") == y) ny = Num(p, "nominal");
    }
    if (std::isfinite(nx) && std::isfinite(ny)) nominal = std::make_pair(nx, ny);
    out += "<div class=\"maps row\">";
    for (const std::string& c : criteria) {
      const auto map = StageMap(data, campaign, stage, x, y, o.at, c);
      if (!map) continue;
      render::MapStyle style;
      style.criterion = c;
      style.nominal_as_point = method == "nominal";
      style.nominal = nominal;
      style.stage_id = sid;
      if (o.report || criteria.size() > 2) {
        style.width = 340;
        style.height = 290;
      }
      out += "<div class=\"map-cell\"><div class=\"map-title\">" +
             (c.empty() ? std::string("all criteria") : "criterion " + Esc(c)) + "</div>" + render::MapFigure(*map, style) +
             "</div>";
    }
    out += "</div>";
  }
  if (At(stage, "parameters").size() == 1 && I(n, "samples") > 0 && method == "grid") {
    // One parameter: each criterion's margin along it (the 1-D map), 0 the verdict boundary.
    if (const auto doc = data.Samples(cid, sid, "all", kSamplePage, 0)) {
      std::map<std::string, std::vector<std::pair<double, double>>> by;
      for (const json& it : At(*doc, "items")) {
        double x = kNaN;
        const json params = ObjectOr(At(it, "params"));  // items() must not outlive its object
        for (const auto& [name, v] : params.items()) x = D(v);
        for (const json& v : At(it, "verdicts")) by[S(v, "criterion")].emplace_back(x, Num(v, "margin"));
      }
      std::vector<render::Series> series;
      for (auto& [crit, pts] : by) {
        std::sort(pts.begin(), pts.end());
        render::Series sr;
        sr.label = crit;
        sr.dots = true;
        for (const auto& [x, m] : pts) {
          sr.x.push_back(x);
          sr.y.push_back(std::abs(m) < 1e100 ? m : kNaN);  // a failed evaluation's sentinel: a gap
        }
        series.push_back(std::move(sr));
      }
      render::PlotSpec spec;
      spec.x_label = S(Idx(At(stage, "parameters"), 0), "name");
      spec.y_label = "margin";
      spec.css_class = "margins-1d";
      spec.h_line = 0.0;
      spec.data = {{"stage", std::to_string(sid)}};
      out += "<figure class=\"group\"><figcaption>margin of each criterion along " + Esc(spec.x_label) +
             " (cleared above 0)</figcaption>" + render::LinePlot(spec, series) + "</figure>";
    }
  }
  if (I(n, "probabilities") > 0)
    if (const auto prob = data.Probabilities(cid, sid)) out += "<div class=\"row\">" + ProbabilityFigure(*prob) + ProbabilityTable(*prob) + "</div>";
  if (method == "mu") {
    const json& summary = At(stage, "summary");
    if (summary.contains("points")) out += MuTable(stage);
    out += SensitivityBars(summary);
    // A few design points: their curves inline (dashboard and report); many: the table links
    // to them (the dashboard opens one on click, the report has them all in its appendix).
    if (I(n, "mu_points") > 0)
      if (const auto mu = data.Mu(cid, sid)) {
        const json& dps = At((*mu), "design_points");
        if (dps.size() <= kInlineMuCurves) {
          out += "<div class=\"row\">";
          for (const json& dp : dps) out += MuCurvesView(*mu, S(dp, "name"));
          out += "</div>";
        } else if (o.report) {
          out += "<p class=\"muted\">The mu curves of the " + std::to_string(dps.size()) +
                 " design points are in the appendix (<a href=\"#mu-appendix-" + std::to_string(sid) +
                 "\">stage " + std::to_string(sid) + "</a>); the design point names link to them.</p>";
        }
      }
  }
  if (I(n, "failing_samples") > 0 && method != "hil")
    if (const auto s = data.Samples(cid, sid, "fail", 10, 0)) {
      std::vector<std::vector<std::string>> rows;
      for (const json& it : At((*s), "items")) {
        std::string failed;
        for (const json& v : At(it, "verdicts"))
          if (!B(v, "pass", true)) failed += (failed.empty() ? "" : ", ") + Esc(S(v, "criterion"));
        rows.push_back({std::to_string(I(it, "index")), ParamsText(At(it, "params"), SweptAxes(stage)),
                        Fmt(Num(it, "min_margin")), failed});
      }
      out += "<div><strong>Worst failing samples (" + std::to_string(rows.size()) + " of " +
             std::to_string(s->value("total", 0)) + ")</strong>" +
             render::Table({"#", "parameters", "min margin", "failed criteria"}, rows, "samples") + "</div>";
    }
  if (I(n, "hil_runs") > 0)
    if (const auto runs = data.HilRuns(cid, sid, 1000, 0)) {
      out += HilTable(*runs);
      if (o.report) {
        // The worst runs first, each with its traces.
        std::vector<std::pair<double, std::int64_t>> order;
        for (const json& r : At((*runs), "items")) {
          const double m = Num(r, "margin");
          order.emplace_back(std::isfinite(m) ? m : -std::numeric_limits<double>::infinity(), I(r, "id"));
        }
        std::sort(order.begin(), order.end());
        for (std::size_t k = 0; k < order.size() && k < o.max_hil_traces; ++k)
          if (const auto run = data.HilRun(order[k].second)) out += HilRunView(*run);
        if (order.size() > o.max_hil_traces)
          out += "<p class=\"muted\">" + std::to_string(order.size() - o.max_hil_traces) +
                 " more runs are in the database (GET /api/v1/hil-runs/{id}).</p>";
      }
    }
  return out;
}

std::string CompareView(const json& report) {
  // The document of clearance::compare::CompareRuns (docs/ci.md explains every field).
  std::string out = "<div class=\"compare\"><p>" + Esc(S(At(report, "campaign"), "message")) + "</p><p>" +
                    (B(report, "regression", false) ? "<b class=\"over\">REGRESSION</b>" : "no regression") +
                    "</p>";
  auto list = [&](const char* key, const char* title) {
    const json items = report.value(key, json::array());
    if (items.empty()) return;
    out += std::string("<strong>") + title + "</strong><ul class=\"" + key + "\">";
    for (const json& s : items) out += "<li>" + Esc(s.get<std::string>()) + "</li>";
    out += "</ul>";
  };
  list("regressions", "Regressions");
  list("improvements", "Improvements");
  list("notes", "Notes");
  std::vector<std::vector<std::string>> rows;
  for (const json& s : report.value("stages", json::array()))
    rows.push_back({Esc(S(s, "name")), Esc(S(s, "method")), Fmt(s.value("baseline_status", json())),
                    Fmt(s.value("candidate_status", json())), B(s, "comparable", false) ? "yes" : "no",
                    std::to_string(s.value("regressions", json::array()).size()), Esc(S(s, "reason"))});
  out += render::Table({"stage", "method", "baseline", "candidate", "compared", "regressions", "reason"}, rows,
                       "compare-table");
  return out + "</div>";
}

namespace {

// The grid and the polynomial map of the same axes side by side: the grid judged on the
// polynomial stage's criterion (the nodes) next to the certified boxes, so a reader sees where
// the two methods agree. One pair per polynomial stage with a grid stage on the same axes.
std::string GridBesidePolynomial(DataSource& data, const json& campaign) {
  std::string out;
  for (const json& poly : At(campaign, "stages")) {
    if (S(poly, "method") != "polynomial" || I(At(poly, "counts"), "boxes") == 0) continue;
    const auto axes = DefaultAxes(poly);
    if (axes.first.empty()) continue;
    const json& pc = At(poly, "criteria");
    const std::string criterion = pc.size() == 1 && pc[0].is_string() ? pc[0].get<std::string>() : "";
    for (const json& grid : At(campaign, "stages")) {
      if (S(grid, "method") != "grid" || I(At(grid, "counts"), "samples") == 0 || DefaultAxes(grid) != axes) continue;
      bool judges = criterion.empty();
      for (const json& gc : At(grid, "criteria")) judges = judges || (gc.is_string() && gc.get<std::string>() == criterion);
      if (!judges) continue;
      const auto gmap = StageMap(data, campaign, grid, axes.first, axes.second, {}, criterion);
      const auto pmap = StageMap(data, campaign, poly, axes.first, axes.second, {}, "");
      if (!gmap || !pmap) continue;
      render::MapStyle gs, ps;
      gs.width = ps.width = 340;
      gs.height = ps.height = 290;
      gs.criterion = criterion;
      gs.stage_id = I(grid, "id");
      ps.stage_id = I(poly, "id");
      out += "<figure class=\"group side-by-side\"><figcaption>" + Esc(axes.first) + " × " + Esc(axes.second) +
             ": grid stage '" + Esc(S(grid, "name")) + "'" + (criterion.empty() ? "" : " on " + Esc(criterion)) +
             " beside polynomial stage '" + Esc(S(poly, "name")) + "'</figcaption><div class=\"row\">" +
             "<div class=\"map-cell\">" + render::MapFigure(*gmap, gs) + "</div><div class=\"map-cell\">" +
             render::MapFigure(*pmap, ps) + "</div></div></figure>";
      break;
    }
  }
  return out.empty() ? out : "<h3>Grid and polynomial maps of the same axes</h3>" + out;
}

}  // namespace

std::string ReportDocument(DataSource& data, const std::vector<std::int64_t>& campaigns, const ReportProvenance& p,
                           const std::map<std::int64_t, json>& baseline, const std::string& css) {
  std::string body;
  std::string toc;
  std::string appendix;
  for (std::int64_t id : campaigns) {
    const auto c = data.Campaign(id);
    if (!c) throw HttpError(404, "not_found", "campaign " + std::to_string(id) + " not found");
    const std::string anchor = "campaign-" + std::to_string(id);
    toc += "<li><a href=\"#" + anchor + "\">" + Esc(c->value("name", "")) + " (campaign " + std::to_string(id) + ")</a></li>";
    body += "<section class=\"campaign\" id=\"" + anchor + "\"><h2>Campaign " + std::to_string(id) + ": " +
            Esc(c->value("name", "")) + "</h2>" + CampaignView(data, *c);

    for (const json& stage : At((*c), "stages")) {
      StageViewOptions o;
      o.report = true;
      body += "<section class=\"stage\" id=\"stage-" + std::to_string(I(stage, "id")) + "\" data-stage=\"" +
              std::to_string(I(stage, "id")) + "\" data-method=\"" + Esc(S(stage, "method")) + "\"><h3>" +
              std::to_string(I(stage, "index") + 1) + ". " + Esc(S(stage, "name")) + " <span class=\"muted\">" +
              Esc(S(stage, "method")) + " · stage id " + std::to_string(I(stage, "id")) + " · " +
              std::to_string(I(stage, "evaluation_count")) + " evaluations</span> " +
              StatusCell(S(stage, "status")) + "</h3>" + StageView(data, *c, stage, o) + "</section>";
    }
    body += GridBesidePolynomial(data, *c);
    const auto b = baseline.find(id);
    if (b != baseline.end()) body += "<h3>Against the baseline</h3>" + CompareView(b->second);
    body += "</section>";
    for (const json& stage : At((*c), "stages")) {
      if (S(stage, "method") != "mu" || At(stage, "counts").value("mu_points", 0) == 0) continue;
      const auto mu = data.Mu(id, At(stage, "id").get<std::int64_t>());
      if (!mu || At((*mu), "design_points").size() <= kInlineMuCurves) continue;
      appendix += "<h3 id=\"mu-appendix-" + std::to_string(I(stage, "id")) + "\">mu curves of stage " +
                  std::to_string(I(stage, "id")) + " (" + Esc(S(stage, "name")) + ", campaign " +
                  std::to_string(id) + ")</h3><div class=\"row mu-appendix\">";
      for (const json& dp : At((*mu), "design_points")) appendix += MuCurvesView(*mu, S(dp, "name"));
      appendix += "</div>";
    }
    appendix += "<h3 id=\"text-" + std::to_string(id) + "\">Campaign " + std::to_string(id) + " text (hash " +
                Esc(c->value("text_hash", "")) + ")</h3><pre class=\"campaign-text\">" + Esc(c->value("text", "")) + "</pre>";
  }
  std::string doc = "<!doctype html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>ClearRig clearance report</title>"
                    "<style>" + css + "</style></head><body class=\"report\">";
  doc += "<header class=\"report-head\"><h1>Flight control law clearance report</h1><table class=\"provenance\">"
         "<tr><th>database</th><td>" + Esc(p.database) + "</td></tr><tr><th>ClearRig</th><td>" + Esc(p.version) +
         " (" + Esc(p.build) + ")</td></tr><tr><th>generated</th><td>" + Esc(p.generated_utc) + " on " + Esc(p.host) +
         "</td></tr></table><ol class=\"toc\">" + toc + "</ol>"
         "<p class=\"muted\">Every figure names its stage id; every stage is traceable to the campaign text in the "
         "appendix (its hash is stored with every result). Margins are positive where a criterion is met.</p></header>";
  doc += body;
  doc += "<section class=\"appendix\"><h2>Appendix: mu curves and campaign texts</h2>" + appendix + "</section></body></html>\n";
  return doc;
}

}  // namespace clearrig::web
