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

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Samples read per page while looking for each criterion's worst margin (JsonReader's limit).
constexpr std::int64_t kSamplePage = 10000;
constexpr int kMaxSamplePages = 20;
// A mu stage with more design points than this shows its curves in the report's appendix.
constexpr std::size_t kInlineMuCurves = 2;

double Num(const json& j, const char* key) {
  const auto it = j.find(key);
  return it != j.end() && it->is_number() ? it->get<double>() : kNaN;
}

std::string Percent(double f) { return std::isfinite(f) ? Fmt(100.0 * f, 4) + " %" : "–"; }

std::string ParamsText(const json& params) {
  std::string s;
  for (const auto& [k, v] : params.items()) s += (s.empty() ? "" : ", ") + Esc(k) + "=" + Fmt(v);
  return s;
}

std::string StatusCell(const std::string& status) {
  std::string cls = status;
  std::replace(cls.begin(), cls.end(), ' ', '_');
  return "<span class=\"verdict " + Esc(cls) + "\">" + Esc(status) + "</span>";
}

// The first two parameters of a stage (the default map plane); empty when fewer.
std::pair<std::string, std::string> DefaultAxes(const json& stage) {
  const json& p = stage["parameters"];
  if (!p.is_array() || p.size() < 2) return {};
  return {p[0].value("name", ""), p[1].value("name", "")};
}

bool HasMap(const json& stage) {
  const json& n = stage["counts"];
  if (stage.value("method", "") == "hil" || stage.value("method", "") == "mu") return false;
  if (DefaultAxes(stage).first.empty()) return false;
  return n.value("boxes", 0) > 0 || n.value("samples", 0) > 0;
}

std::optional<json> StageMap(DataSource& data, const json& campaign, const json& stage,
                             const std::string& x, const std::string& y,
                             const std::map<std::string, double>& at, const std::string& criterion) {
  return data.MapSlice(campaign["id"].get<std::int64_t>(), stage["id"].get<std::int64_t>(), x, y, at,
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
  for (const json& c : stage["criteria"]) scan.worst[c.get<std::string>()];
  if (stage["counts"].value("samples", 0) == 0) {
    scan.read_all = true;
    return scan;
  }
  double last = -std::numeric_limits<double>::infinity();
  std::int64_t offset = 0, total = 0;
  for (int page = 0; page < kMaxSamplePages; ++page) {
    const auto doc = data.Samples(campaign["id"].get<std::int64_t>(), stage["id"].get<std::int64_t>(), "all",
                                  kSamplePage, offset);
    if (!doc) break;
    total = doc->value("total", 0);
    for (const json& s : (*doc)["items"]) {
      const double mm = Num(s, "min_margin");
      if (std::isfinite(mm)) last = mm;
      for (const json& v : s["verdicts"]) {
        auto it = scan.worst.find(v.value("criterion", ""));
        if (it == scan.worst.end()) continue;
        ++it->second.n;
        if (v.value("pass", false)) ++it->second.passed;
        const double m = Num(v, "margin");
        if (!std::isfinite(m) || m >= it->second.margin) continue;
        it->second.margin = m;
        it->second.where = ParamsText(s["params"]);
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
  const std::string method = stage.value("method", ""), status = stage.value("status", "");
  const json summary = stage.value("summary", json::object());
  const bool complete = status == "completed";
  auto line = [&](const std::string& criterion) {
    VerdictLine l;
    l.stage = stage.value("name", "");
    l.stage_id = stage.value("id", std::int64_t{0});
    l.method = method;
    l.criterion = criterion;
    return l;
  };
  auto finish = [&](VerdictLine l, bool cleared, bool undetermined = false) {
    l.status = !complete ? "incomplete" : undetermined ? "undetermined" : cleared ? "cleared" : "not cleared";
    out.push_back(std::move(l));
  };
  if (method == "nominal" || method == "grid" || method == "probabilistic") {
    const json per = summary.value("criteria", json::object());
    // Counts from the stored summary; from the samples themselves when it has none.
    const auto scan = ScanSamples(data, campaign, stage, per.empty());
    const auto& worst = scan.worst;
    for (const json& cj : stage["criteria"]) {
      const std::string c = cj.get<std::string>();
      VerdictLine l = line(c);
      json s = per.value(c, json::object());
      const auto counted = worst.find(c);
      if (s.empty() && scan.read_all && counted != worst.end()) {
        s = {{"passed", counted->second.passed}, {"passes", counted->second.passed}, {"trials", counted->second.n}};
      }
      const std::int64_t nodes = s.empty() ? std::int64_t{0}
                                 : per.empty() ? counted->second.n
                                               : (method == "nominal" ? summary.value("evaluated", 0)
                                                                      : summary.value("nodes", summary.value("evaluated", 0)));
      bool cleared = false;
      if (method == "probabilistic") {
        const std::int64_t passes = s.value("passes", 0), trials = s.value("trials", 0);
        const double prob = s.contains("probability") ? Num(s, "probability")
                            : trials > 0 ? static_cast<double>(passes) / static_cast<double>(trials) : kNaN;
        l.result = "P = " + Fmt(prob) + " (" + std::to_string(passes) + "/" + std::to_string(trials) + ")";
        if (s.contains("ci_lo"))
          l.interval = "[" + Fmt(Num(s, "ci_lo")) + ", " + Fmt(Num(s, "ci_hi")) + "] at " +
                       Percent(Num(summary, "confidence")) + " (Clopper-Pearson)";
        cleared = trials > 0 && passes == trials;
      } else {
        const std::int64_t passed = s.value("passed", 0);
        l.result = method == "nominal" ? (passed == nodes && nodes > 0 ? "pass" : "fail") : Cleared(passed, nodes) + " nodes";
        cleared = nodes > 0 && passed == nodes;
      }
      const auto it = worst.find(c);
      if (it != worst.end() && std::isfinite(it->second.margin)) {
        l.worst_margin = it->second.margin;
        l.where = it->second.where + (it->second.exact ? "" : " (lowest of the samples read)");
      }
      finish(std::move(l), cleared);
    }
  } else if (method == "polynomial") {
    std::string names;
    for (const json& c : stage["criteria"]) names += (names.empty() ? "" : ", ") + c.get<std::string>();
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
        for (const json& b : (*map)["items"]) {
          const double m = Num(b, "margin");
          if (std::isfinite(m) && m < worst) {
            worst = m;
            l.where = Esc(x) + " " + Fmt(b["x"][0]) + "–" + Fmt(b["x"][1]) + ", " + Esc(y) + " " + Fmt(b["y"][0]) + "–" +
                      Fmt(b["y"][1]) + " (box centre)";
          }
        }
        if (std::isfinite(worst)) l.worst_margin = worst;
      }
    }
    finish(std::move(l), cf >= 1.0, !(nf > 0) && uf > 0);
  } else if (method == "mu") {
    if (summary.contains("points")) {
      // The QTW robustness study: each figure cleared where it stays below 1 at every design point.
      for (const json& cj : stage["criteria"]) {
        const std::string c = cj.get<std::string>();
        VerdictLine l = line(c);
        std::int64_t below = 0, n = 0;
        double worst = -std::numeric_limits<double>::infinity();
        for (const json& p : summary["points"]) {
          const double v = Num(p, c.c_str());
          if (!std::isfinite(v)) continue;
          ++n;
          if (v < 1) ++below;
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
        finish(std::move(l), n > 0 && below == n);
      }
    } else {
      VerdictLine l = line(stage["criteria"].empty() ? "mu" : stage["criteria"][0].get<std::string>());
      const double up = Num(summary, "mu_upper"), lo = Num(summary, "mu_lower");
      l.result = "mu peak " + Fmt(up) + " at " + Fmt(Num(summary, "peak_rad_s")) + " rad/s; stability margin " +
                 Fmt(Num(summary, "stability_margin"));
      l.interval = "[" + Fmt(lo) + ", " + Fmt(up) + "] (lower, upper bound)";
      if (std::isfinite(up)) l.worst_margin = 1.0 - up;
      l.where = "gain " + Fmt(summary.value("gain", json()));
      finish(std::move(l), std::isfinite(up) && up < 1);
    }
  } else if (method == "hil") {
    const auto runs = data.HilRuns(campaign["id"].get<std::int64_t>(), stage["id"].get<std::int64_t>(), 1000, 0);
    const std::int64_t flown = summary.value("flown", 0), passed = summary.value("passed", 0),
                       faults = summary.value("rig_faults", 0);
    VerdictLine l = line([&] {
      std::string names;
      for (const json& c : stage["criteria"]) names += (names.empty() ? "" : ", ") + c.get<std::string>();
      return names;
    }());
    l.result = "passed on the rig " + Cleared(passed, flown) + " points";
    l.interval = std::to_string(faults) + " rig faults; rig and model agree at " +
                 std::to_string(summary.value("model_agreement", 0)) + " of " + std::to_string(summary.value("judged", 0));
    if (runs) {
      double worst = std::numeric_limits<double>::infinity();
      for (const json& r : (*runs)["items"]) {
        const double m = Num(r, "margin");
        if (std::isfinite(m) && m < worst) {
          worst = m;
          l.where = Esc(r.value("point_label", ""));
        }
      }
      if (std::isfinite(worst)) l.worst_margin = worst;
    }
    finish(std::move(l), flown > 0 && passed == flown, faults > 0 && passed + faults == flown);
  }
  return out;
}

std::vector<std::string> NotClearedRegions(DataSource& data, const json& campaign, const json& stage) {
  std::vector<std::string> out;
  if (!HasMap(stage) || stage.value("method", "") == "nominal") return out;
  const auto [x, y] = DefaultAxes(stage);
  std::vector<std::string> criteria;
  if (stage["counts"].value("boxes", 0) > 0) {
    criteria.push_back("");
  } else {
    for (const json& c : stage["criteria"]) criteria.push_back(c.get<std::string>());
  }
  for (const std::string& c : criteria) {
    const auto map = StageMap(data, campaign, stage, x, y, {}, c);
    if (!map || (*map)["kind"] == "points") continue;
    std::vector<Item> bad;
    for (const json& b : (*map)["items"]) {
      if (b.value("label", "") != "not_cleared" || !b["x"].is_array()) continue;
      bad.push_back({b["x"][0].get<double>(), b["x"][1].get<double>(), b["y"][0].get<double>(),
                     b["y"][1].get<double>(), Num(b, "margin")});
      if (bad.size() > 5000) break;  // a map that large is described by its bounding box below
    }
    if (bad.empty()) continue;
    std::vector<std::size_t> parent(bad.size());
    std::iota(parent.begin(), parent.end(), std::size_t{0});
    if (bad.size() <= 5000)
      for (std::size_t i = 0; i < bad.size(); ++i)
        for (std::size_t j = i + 1; j < bad.size(); ++j)
          if (Touch(bad[i], bad[j])) parent[Find(parent, i)] = Find(parent, j);
    std::map<std::size_t, std::vector<std::size_t>> groups;
    for (std::size_t i = 0; i < bad.size(); ++i) groups[bad.size() <= 5000 ? Find(parent, i) : 0].push_back(i);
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
      box.x0 = clip(box.x0, (*map)["x"]);
      box.x1 = clip(box.x1, (*map)["x"]);
      box.y0 = clip(box.y0, (*map)["y"]);
      box.y1 = clip(box.y1, (*map)["y"]);
      const std::string unit = (*map)["kind"] == "boxes" ? " boxes" : " nodes";
      std::string s = Esc(x) + " " + Fmt(box.x0, 3) + "–" + Fmt(box.x1, 3) + " × " + Esc(y) + " " + Fmt(box.y0, 3) +
                      "–" + Fmt(box.y1, 3) + ": " + (c.empty() ? "not cleared" : Esc(c) + " not met") + " (" +
                      std::to_string(members.size()) + unit +
                      (std::isfinite(box.margin) ? ", worst margin " + Fmt(box.margin) : "") + ")";
      sentences.emplace_back(box.margin, s);
    }
    std::sort(sentences.begin(), sentences.end());
    std::string at;
    for (const auto& [k, v] : (*map)["at"].items()) at += (at.empty() ? "" : ", ") + Esc(k) + "=" + Fmt(v);
    for (const auto& [m, s] : sentences)
      out.push_back(Esc(stage.value("name", "")) + ": " + s + (at.empty() ? "" : " [slice at " + at + "]"));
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
  const json summary = stage.value("summary", json::object());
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
  // Seed-002 Table 14 layout: one row per design point, J_RS, J_NP, J_RP (with J_RP's lower
  // bound) per schedule and weight set.
  const json& points = stage["summary"]["points"];
  std::vector<std::vector<std::string>> rows;
  for (const json& p : points) {
    auto peak = [&](const char* k) {
      const double v = Num(p, k);
      return std::string(std::isfinite(v) && v >= 1 ? "<b class=\"over\">" : "<span>") + Fmt(v) +
             (std::isfinite(v) && v >= 1 ? "</b>" : "</span>");
    };
    const std::string name = p.value("point", json()).is_string() ? p["point"].get<std::string>() : Fmt(p["point"]);
    const std::string dp = name + "/" + p.value("schedule", "") + "/" + p.value("weights", "");
    rows.push_back({"<a class=\"mu-point\" data-design-point=\"" + Esc(dp) + "\" href=\"#mu-" + Esc(dp) + "\">" +
                        Esc(name) + "</a>",
                    Esc(p.value("schedule", "")), Esc(p.value("weights", "")), peak("j_rs"), peak("j_np"), peak("j_rp"),
                    Fmt(Num(p, "j_rp_lower")), p.value("nominally_stable", false) ? "yes" : "<b class=\"over\">no</b>"});
  }
  return render::Table({"design point", "schedule", "weights", "J_RS", "J_NP", "J_RP", "J_RP lower", "nominally stable"},
                       rows, "mu-table");
}

std::string SensitivityBars(const json& summary) {
  // Parametric mu sensitivities as a ranked bar chart (largest first).
  const json& names = summary["parameters"];
  const json& sens = summary["sensitivity"];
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
  for (const json& c : prob["curves"]) {
    render::Series s;
    s.label = c.value("criterion", "") + (c.value("candidate", "").empty() ? "" : " / " + c.value("candidate", ""));
    s.dots = true;
    for (const json& q : c["points"]) {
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
  for (const json& it : prob["items"])
    rows.push_back({Esc(it.value("criterion", "")), Esc(it.value("candidate", "")), Fmt(Num(it, "rho")),
                    Fmt(it.value("passes", json())) + "/" + Fmt(it.value("n", json())), Fmt(Num(it, "p_hat")),
                    "[" + Fmt(Num(it, "ci_lo")) + ", " + Fmt(Num(it, "ci_hi")) + "]", Fmt(Num(it, "confidence")),
                    Fmt(Num(it, "chernoff_eps"))});
  return render::Table({"criterion", "candidate", "rho", "passes/n", "P", "interval", "confidence", "Chernoff eps"}, rows,
                       "prob-table");
}

std::string HilTable(const json& runs) {
  std::vector<std::vector<std::string>> rows;
  for (const json& r : runs["items"]) {
    const json agree = r.value("agreement", json());
    rows.push_back({"<a class=\"hil-run\" data-run=\"" + std::to_string(r.value("id", 0)) + "\" href=\"#run-" +
                        std::to_string(r.value("id", 0)) + "\">" + Esc(r.value("point_label", "")) + "</a>",
                    StatusCell(r.value("verdict", "")), Fmt(Num(r, "margin")),
                    r["model"].value("pass", false) ? "pass" : "fail", Fmt(Num(r["model"], "margin")),
                    agree.is_null() ? "–" : agree.get<bool>() ? "yes" : "<b class=\"over\">NO</b>",
                    Esc(r.value("fault", "")), Esc(r.value("station", ""))});
  }
  return render::Table({"point", "rig", "rig margin", "model", "model margin", "agree", "fault", "station"}, rows,
                       "hil-table");
}

}  // namespace

std::string MuCurvesView(const json& mu, const std::string& design_point) {
  for (const json& dp : mu["design_points"]) {
    if (dp.value("name", "") != design_point) continue;
    std::vector<render::Series> series;
    for (const auto& [name, c] : dp["curves"].items()) {
      render::Series s;
      const json peak = dp["peaks"].value(name, json::object());
      s.label = name + (peak.contains("upper") ? " (peak " + Fmt(Num(peak, "upper")) + " at " +
                                                     Fmt(Num(peak, "frequency_rad_s")) + " rad/s)"
                                               : "");
      if (name == "inv_ws") s.dash = "6 3";
      for (std::size_t i = 0; i < c["frequency_rad_s"].size(); ++i) {
        s.x.push_back(c["frequency_rad_s"][i].is_number() ? c["frequency_rad_s"][i].get<double>() : kNaN);
        s.y.push_back(c["upper"][i].is_number() ? c["upper"][i].get<double>() : kNaN);
      }
      series.push_back(s);
      bool lower = false;
      for (const json& v : c["lower"]) lower = lower || v.is_number();
      if (lower) {
        render::Series l;
        l.label = name + " lower bound";
        l.dash = "2 2";
        l.width = 1;
        l.colour = render::Palette(series.size() - 1);
        l.x = s.x;
        for (const json& v : c["lower"]) l.y.push_back(v.is_number() ? v.get<double>() : kNaN);
        series.push_back(std::move(l));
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
    return "<figure class=\"group\" id=\"mu-" + Esc(design_point) + "\"><figcaption>" + Esc(design_point) +
           "</figcaption>" + render::LinePlot(spec, series) + "</figure>";
  }
  return "<p class=\"error\">no design point " + Esc(design_point) + "</p>";
}

std::string HilRunView(const json& run) {
  const json& t = run["trace"];
  std::string out = "<div class=\"hil-run-view\" id=\"run-" + std::to_string(run.value("id", 0)) + "\" data-run=\"" +
                    std::to_string(run.value("id", 0)) + "\">";
  out += "<h4>HIL run " + std::to_string(run.value("id", 0)) + ": " + Esc(run.value("point_label", "")) + " — rig " +
         StatusCell(run.value("verdict", "")) + (run.value("station", "").empty() ? "" : " on station " + Esc(run["station"].get<std::string>())) +
         (run.value("fault", "").empty() ? "" : " (fault: " + Esc(run["fault"].get<std::string>()) + ")") + "</h4>";
  out += "<div class=\"muted\">" + ParamsText(run.value("params", json::object())) + "</div>";
  // The criteria judged on the rig trace beside the linear model's judgement of the same runs.
  std::vector<std::vector<std::string>> rows;
  const json details = run.value("details", json::object());
  const json runs = details.value("runs", json::array());
  const json model_runs = details.value("model_runs", json::array());
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const json& r = runs[k];
    const json m = k < model_runs.size() ? model_runs[k].value("verdicts", json::object()) : json::object();
    const json man = r.value("manoeuvre", json::object());
    const json verdicts = r.value("verdicts", json::object());
    for (const auto& [c, v] : verdicts.items()) {
      const json mv = m.value(c, json::object());
      rows.push_back({std::to_string(k + 1) + ". " + Esc(man.value("kind", "")), Esc(c),
                      v.value("pass", false) ? "pass" : "<b class=\"over\">fail</b>", Fmt(Num(v, "margin")),
                      mv.empty() ? "–" : mv.value("pass", false) ? "pass" : "fail", Fmt(Num(mv, "margin")),
                      Esc(r.value("outcome", ""))});
    }
  }
  if (rows.empty())
    for (const json& v : run.value("verdicts", json::array()))
      rows.push_back({"–", Esc(v.value("criterion", "")), v.value("pass", false) ? "pass" : "<b class=\"over\">fail</b>",
                      Fmt(Num(v, "margin")), run["model"].value("pass", false) ? "pass" : "fail",
                      Fmt(Num(run["model"], "margin")), ""});
  out += render::Table({"run", "criterion", "rig", "rig margin", "model", "model margin", "outcome"}, rows, "hil-criteria");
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
  for (const std::string& u : units) {
    std::vector<render::Series> series;
    for (const std::string& c : by_unit[u]) {
      render::Series s;
      s.label = c;
      s.x = time;
      s.width = 1.4;
      for (const json& v : t["values"][c]) s.y.push_back(v.is_number() ? v.get<double>() : kNaN);
      series.push_back(std::move(s));
    }
    render::PlotSpec spec;
    spec.width = 420;
    spec.height = 200;
    spec.x_label = "rig time (s)";
    spec.y_label = u;
    spec.css_class = "trace";
    spec.data = {{"run", std::to_string(run.value("id", 0))}, {"unit", u}};
    out += render::LinePlot(spec, series);
  }
  out += "</div>";
  return out + "</div>";
}

std::string CampaignView(DataSource& data, const json& campaign) {
  std::string out;
  const json progress = campaign.value("progress", json::object());
  out += "<div class=\"provenance muted\">campaign " + std::to_string(campaign.value("id", 0)) + " · status " +
         StatusCell(campaign.value("status", "")) + " · seed " + Fmt(campaign.value("seed", json())) + " · text hash " +
         Esc(campaign.value("text_hash", "")) + " · created " + Esc(campaign.value("created_utc", "")) +
         (campaign["finished_utc"].is_string() ? " · finished " + Esc(campaign["finished_utc"].get<std::string>()) : "") +
         " · progress " + Fmt(progress.value("done", json())) + "/" + Fmt(progress.value("total", json())) +
         (campaign.value("source_path", "").empty() ? "" : " · " + Esc(campaign["source_path"].get<std::string>())) +
         "</div>";
  std::vector<VerdictLine> lines;
  std::vector<std::string> regions;
  for (const json& stage : campaign["stages"]) {
    for (VerdictLine& l : StageVerdicts(data, campaign, stage)) lines.push_back(std::move(l));
    for (std::string& r : NotClearedRegions(data, campaign, stage)) regions.push_back(std::move(r));
  }
  out += "<h3>Verdict</h3>" + VerdictTable(lines);
  if (campaign.value("status", "") != "completed")
    out += "<p class=\"warning\">The campaign is " + Esc(campaign.value("status", "")) +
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
  const std::int64_t cid = campaign["id"].get<std::int64_t>(), sid = stage["id"].get<std::int64_t>();
  const std::string method = stage.value("method", "");
  const json& n = stage["counts"];
  std::string out = SummaryTable(stage);
  if (HasMap(stage)) {
    auto [x, y] = DefaultAxes(stage);
    if (!o.x.empty()) x = o.x;
    if (!o.y.empty()) y = o.y;
    std::vector<std::string> criteria = o.criteria;
    if (criteria.empty()) {
      criteria.push_back("");
      if (o.report && n.value("boxes", 0) == 0 && stage["criteria"].size() > 1 && method != "nominal")
        for (const json& c : stage["criteria"]) criteria.push_back(c.get<std::string>());
    }
    std::optional<std::pair<double, double>> nominal;
    double nx = kNaN, ny = kNaN;
    for (const json& p : stage["parameters"]) {
      if (p.value("name", "") == x) nx = Num(p, "nominal");
      if (p.value("name", "") == y) ny = Num(p, "nominal");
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
  if (n.value("probabilities", 0) > 0)
    if (const auto prob = data.Probabilities(cid, sid)) out += "<div class=\"row\">" + ProbabilityFigure(*prob) + ProbabilityTable(*prob) + "</div>";
  if (method == "mu") {
    const json& summary = stage["summary"];
    if (summary.contains("points")) out += MuTable(stage);
    out += SensitivityBars(summary);
    // A few design points: their curves inline (dashboard and report); many: the table links
    // to them (the dashboard opens one on click, the report has them all in its appendix).
    if (n.value("mu_points", 0) > 0)
      if (const auto mu = data.Mu(cid, sid)) {
        const json& dps = (*mu)["design_points"];
        if (dps.size() <= kInlineMuCurves) {
          out += "<div class=\"row\">";
          for (const json& dp : dps) out += MuCurvesView(*mu, dp.value("name", ""));
          out += "</div>";
        } else if (o.report) {
          out += "<p class=\"muted\">The mu curves of the " + std::to_string(dps.size()) +
                 " design points are in the appendix (<a href=\"#mu-appendix-" + std::to_string(sid) +
                 "\">stage " + std::to_string(sid) + "</a>); the design point names link to them.</p>";
        }
      }
  }
  if (n.value("failing_samples", 0) > 0 && method != "hil")
    if (const auto s = data.Samples(cid, sid, "fail", 10, 0)) {
      std::vector<std::vector<std::string>> rows;
      for (const json& it : (*s)["items"]) {
        std::string failed;
        for (const json& v : it["verdicts"])
          if (!v.value("pass", true)) failed += (failed.empty() ? "" : ", ") + Esc(v.value("criterion", ""));
        rows.push_back({std::to_string(it.value("index", 0)), ParamsText(it["params"]), Fmt(Num(it, "min_margin")), failed});
      }
      out += "<div><strong>Worst failing samples (" + std::to_string(rows.size()) + " of " +
             std::to_string(s->value("total", 0)) + ")</strong>" +
             render::Table({"#", "parameters", "min margin", "failed criteria"}, rows, "samples") + "</div>";
    }
  if (n.value("hil_runs", 0) > 0)
    if (const auto runs = data.HilRuns(cid, sid, 1000, 0)) {
      out += HilTable(*runs);
      if (o.report) {
        // The worst runs first, each with its traces.
        std::vector<std::pair<double, std::int64_t>> order;
        for (const json& r : (*runs)["items"]) {
          const double m = Num(r, "margin");
          order.emplace_back(std::isfinite(m) ? m : -std::numeric_limits<double>::infinity(), r.value("id", std::int64_t{0}));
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
  std::string out = "<div class=\"compare\"><p>" + Esc(report["campaign"].value("message", "")) + "</p><p>" +
                    (report.value("regression", false) ? "<b class=\"over\">REGRESSION</b>" : "no regression") +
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
    rows.push_back({Esc(s.value("name", "")), Esc(s.value("method", "")), Fmt(s.value("baseline_status", json())),
                    Fmt(s.value("candidate_status", json())), s.value("comparable", false) ? "yes" : "no",
                    std::to_string(s.value("regressions", json::array()).size()), Esc(s.value("reason", ""))});
  out += render::Table({"stage", "method", "baseline", "candidate", "compared", "regressions", "reason"}, rows,
                       "compare-table");
  return out + "</div>";
}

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
    const auto b = baseline.find(id);
    if (b != baseline.end()) body += "<h3>Against the baseline</h3>" + CompareView(b->second);
    for (const json& stage : (*c)["stages"]) {
      StageViewOptions o;
      o.report = true;
      body += "<section class=\"stage\" id=\"stage-" + std::to_string(stage.value("id", 0)) + "\" data-stage=\"" +
              std::to_string(stage.value("id", 0)) + "\" data-method=\"" + Esc(stage.value("method", "")) + "\"><h3>" +
              std::to_string(stage.value("index", 0) + 1) + ". " + Esc(stage.value("name", "")) + " <span class=\"muted\">" +
              Esc(stage.value("method", "")) + " · stage id " + std::to_string(stage.value("id", 0)) + " · " +
              std::to_string(stage.value("evaluation_count", 0)) + " evaluations</span> " +
              StatusCell(stage.value("status", "")) + "</h3>" + StageView(data, *c, stage, o) + "</section>";
    }
    body += "</section>";
    for (const json& stage : (*c)["stages"]) {
      if (stage.value("method", "") != "mu" || stage["counts"].value("mu_points", 0) == 0) continue;
      const auto mu = data.Mu(id, stage["id"].get<std::int64_t>());
      if (!mu || (*mu)["design_points"].size() <= kInlineMuCurves) continue;
      appendix += "<h3 id=\"mu-appendix-" + std::to_string(stage.value("id", 0)) + "\">mu curves of stage " +
                  std::to_string(stage.value("id", 0)) + " (" + Esc(stage.value("name", "")) + ", campaign " +
                  std::to_string(id) + ")</h3><div class=\"row mu-appendix\">";
      for (const json& dp : (*mu)["design_points"]) appendix += MuCurvesView(*mu, dp.value("name", ""));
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
