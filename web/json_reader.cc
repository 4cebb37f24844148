#include "web/json_reader.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <string_view>
#include <vector>

#include "clearance/geometry/map_slice.h"
#include "clearance/results/records.h"
#include "db/rows.h"
#include "db/sample_chunks.h"
#include "web/json_text.h"

namespace clearrig::web {

using nlohmann::json;
using db::CampaignRow;
using db::HilRunRow;
using db::MuPeak;
using db::MuPointRow;
using db::StageRow;
namespace geometry = clearance::geometry;

namespace {


/// A finite double as a JSON number, anything else as null.
json Num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }


void CheckPage(std::int64_t limit, std::int64_t offset) {
  if (limit < 0 || limit > kMaxLimit)
    throw BadQuery("limit must be between 0 and " + std::to_string(kMaxLimit) + ", got " +
                   std::to_string(limit));
  if (offset < 0) throw BadQuery("offset must be >= 0, got " + std::to_string(offset));
}

double At(const std::vector<double>& v, std::size_t k) {
  return k < v.size() ? v[k] : std::numeric_limits<double>::quiet_NaN();
}

json Page(json items, std::int64_t total, std::int64_t limit, std::int64_t offset) {
  return json{{"items", std::move(items)}, {"total", total}, {"limit", limit}, {"offset", offset}};
}

/// The fields a campaign list item and a campaign document share.
json CampaignJson(const CampaignRow& r) {
  const std::int64_t done = r.progress_done, all = r.progress_total;
  return {{"id", r.id},
          {"name", r.name},
          {"status", r.status},
          {"seed", r.seed},
          {"source_path", r.source_path},
          {"text_hash", r.text_hash},
          {"created_utc", r.created_utc},
          {"finished_utc", r.finished_utc ? json(*r.finished_utc) : json(nullptr)},
          {"progress",
           {{"done", done},
            {"total", all},
            {"fraction", all > 0 ? json(static_cast<double>(done) / static_cast<double>(all))
                                 : json(nullptr)}}}};
}

json ParamsObject(const std::vector<std::string>& names, const std::vector<double>& values) {
  json o = json::object();
  for (std::size_t k = 0; k < names.size() && k < values.size(); ++k) o[names[k]] = Num(values[k]);
  return o;
}

json VerdictsArray(const std::vector<std::string>& names,
                   const std::vector<clearance::CriterionVerdict>& v) {
  json a = json::array();
  for (std::size_t k = 0; k < v.size(); ++k)
    a.push_back({{"criterion", k < names.size() ? names[k] : std::to_string(k)},
                 {"pass", v[k].pass},
                 {"margin", Num(v[k].margin)}});
  return a;
}

std::size_t IndexOf(const std::vector<double>& sorted, double v) {
  return static_cast<std::size_t>(std::lower_bound(sorted.begin(), sorted.end(), v) -
                                  sorted.begin());
}

}  // namespace

VerdictFilter ParseVerdictFilter(const std::string& s) {
  if (s == "fail") return VerdictFilter::kFail;
  if (s == "pass") return VerdictFilter::kPass;
  if (s == "all") return VerdictFilter::kAll;
  throw BadQuery("verdict must be one of fail, pass, all; got '" + s + "'");
}

JsonReader::JsonReader(const std::string& path, int busy_timeout_ms) : reader_(path, busy_timeout_ms) {}

std::optional<std::string> JsonReader::CompletedStageTag(std::int64_t campaign_id,
                                                         std::int64_t stage_id) {
  return reader_.Snapshot(
      [&](db::Connection& c) { return db::CompletedStageTag(c, campaign_id, stage_id); });
}

json JsonReader::ListCampaigns(std::int64_t limit, std::int64_t offset) {
  CheckPage(limit, offset);
  return reader_.Snapshot([&](db::Connection& conn_) -> json {
    const std::int64_t total = CountCampaigns(conn_);
    json items = json::array();
    for (const CampaignRow& r : ReadCampaigns(conn_, limit, offset)) {
      json item = CampaignJson(r);
      item["stage_count"] = r.stage_count;
      items.push_back(std::move(item));
    }
    return Page(std::move(items), total, limit, offset);
  });
}

std::optional<json> JsonReader::Campaign(std::int64_t campaign_id) {
  return reader_.Snapshot([&](db::Connection& conn_) -> std::optional<json> {
    const std::optional<CampaignRow> c = ReadCampaign(conn_, campaign_id);
    if (!c) return std::nullopt;
    json out = CampaignJson(*c);
    out["text"] = c->text;
    json stages = json::array();
    for (const StageRow& st : ReadStages(conn_, campaign_id)) {
      json params = json::array();
      for (std::size_t k = 0; k < st.parameters.size(); ++k)
        params.push_back({{"name", st.parameters[k]},
                          {"nominal", Num(st.nominal[k])},
                          {"lo", Num(st.lo[k])},
                          {"hi", Num(st.hi[k])}});
      stages.push_back({{"id", st.id},
                        {"index", st.index},
                        {"name", st.name},
                        {"method", st.method},
                        {"settings", db::StoredJson(st.settings)},
                        {"parameters", std::move(params)},
                        {"criteria", st.criteria},
                        {"status", st.status},
                        {"summary", db::StoredJson(st.summary)},
                        {"evaluation_count", st.evaluations},
                        {"counts",
                         {{"samples", st.counts.samples},
                          {"failing_samples", st.counts.failing_samples},
                          {"boxes", st.counts.boxes},
                          {"probabilities", st.counts.probabilities},
                          {"mu_points", st.counts.mu_points},
                          {"hil_runs", st.counts.hil_runs}}}});
    }
    out["stages"] = std::move(stages);
    return out;
  });
}

std::optional<std::string> JsonReader::MapSliceText(std::int64_t campaign_id, std::int64_t stage_id,
                                               const std::string& x, const std::string& y,
                                               const std::map<std::string, double>& at,
                                               std::int64_t limit, std::int64_t offset,
                                               const std::string& criterion) {
  CheckPage(limit, offset);
  return reader_.Snapshot([&](db::Connection& conn_) -> std::optional<std::string> {
    auto st = db::ReadStageKey(conn_, campaign_id, stage_id);
    if (!st) return std::nullopt;
    const auto& names = st->parameters;
    const std::size_t np = names.size(), nc = st->criteria.size();
    // The criterion whose verdict and margin label the samples ("" = all together, the
    // sample's verdict and min_margin). Boxes carry the stage's one verdict whatever is asked.
    std::size_t ci = nc;
    if (!criterion.empty()) {
      const auto it = std::find(st->criteria.begin(), st->criteria.end(), criterion);
      if (it == st->criteria.end()) {
        std::string known;
        for (const std::string& c : st->criteria) known += (known.empty() ? "" : ", ") + c;
        throw BadQuery("criterion: '" + criterion + "' is not a criterion of this stage (" + known + ")");
      }
      ci = static_cast<std::size_t>(it - st->criteria.begin());
    }
    geometry::MapSlice plane;
    try {
      plane = geometry::ResolveMapSlice(names, st->nominal, x, y, at);
    } catch (const std::invalid_argument& e) {
      throw BadQuery(e.what());
    }
    const std::size_t ix = plane.x, iy = plane.y;
    const std::vector<std::size_t>& others = plane.others;
    std::vector<double>& slice = plane.at;
    // The document is streamed as text (keys in nlohmann's sorted order, so it reads like the
    // dump of the equivalent json); "counts" precedes "items" but is known only after the scan,
    // so the items go to their own buffer first.
    std::string items;
    std::int64_t total = 0, emitted = 0;
    // Label counts in first-seen order after the fixed labels of the kind; printed sorted.
    std::vector<std::pair<std::string, std::int64_t>> counts;
    auto count = [&](std::string_view label) {
      for (auto& c : counts)
        if (c.first == label) {
          ++c.second;
          return;
        }
      counts.emplace_back(std::string(label), 1);
    };
    // True when the item at this position belongs to the requested page.
    auto on_page = [&] {
      if (total++ < offset || emitted >= limit) return false;
      items += emitted++ > 0 ? ",{" : "{";
      return true;
    };
    auto pair = [&](const char* key, double a, double b) {
      items += key;
      items += '[';
      AppendNumber(items, a);
      items += ',';
      AppendNumber(items, b);
      items += ']';
    };
    const char* kind = nullptr;

    const std::int64_t n_boxes = db::CountBoxes(conn_, stage_id);
    if (n_boxes > 0) {
      kind = "boxes";
      counts = {{"cleared", 0}, {"not_cleared", 0}, {"undetermined", 0}};
      items.reserve(static_cast<std::size_t>(std::min(n_boxes, limit)) * 140);
      db::ForEachBoxView(conn_, stage_id, [&](const db::BoxView& b) {
        if (b.np != np) return;
        const auto lo = [&](std::size_t k) { return b.Lo(k); };
        const auto hi = [&](std::size_t k) { return b.Hi(k); };
        if (!geometry::HoldsSlice(others, slice, lo, hi, geometry::Faces::kClosed, hi)) return;
        count(b.label);
        if (!on_page()) return;
        items += "\"depth\":";
        AppendInt(items, b.depth);
        items += ",\"fit_error\":";
        AppendNumber(items, b.fit_error);
        items += ",\"index\":";
        AppendInt(items, b.index);
        items += ",\"label\":";
        AppendString(items, b.label);
        items += ",\"margin\":";
        AppendNumber(items, b.margin);
        pair(",\"x\":", b.Lo(ix), b.Hi(ix));
        pair(",\"y\":", b.Lo(iy), b.Hi(iy));
        items += '}';
      });
    } else {
      // Samples read in place from the chunks; only what the map prints is kept.
      struct Point {
        std::int64_t index;
        bool pass;
        double margin, xv, yv;
      };
      std::vector<Point> pts;
      const bool cells = st->method == "grid" || st->method == "nominal";
      std::vector<double> xs, ys;
      std::vector<std::pair<double, double>> xb, yb;
      if (cells) {
        kind = "cells";
        // Pass 1: snap each slice value to the nearest stored grid value.
        std::vector<std::set<double>> values(names.size());
        db::ForEachSampleView(conn_, stage_id, np, nc, [&](const db::SampleView& r) {
          for (std::size_t k : others) values[k].insert(r.param(k));
          values[ix].insert(r.param(ix));
          values[iy].insert(r.param(iy));
        });
        for (std::size_t k : others) slice[k] = geometry::NearestValue(values[k], slice[k]);
        // Pass 2 (below): the samples on the slice, with bounds from the grid values on each axis.
        xs.assign(values[ix].begin(), values[ix].end());
        ys.assign(values[iy].begin(), values[iy].end());
        if (!xs.empty()) xb = geometry::CellBounds(xs, At(st->lo, ix), At(st->hi, ix));
        if (!ys.empty()) yb = geometry::CellBounds(ys, At(st->lo, iy), At(st->hi, iy));
      } else {
        kind = "points";
      }
      counts = {{"cleared", 0}, {"not_cleared", 0}};
      db::ForEachSampleView(conn_, stage_id, np, nc, [&](const db::SampleView& r) {
        if (cells)
          for (std::size_t k : others)
            if (r.param(k) != slice[k]) return;
        if (ci < nc)
          pts.push_back({r.index, r.criterion_pass(ci), r.criterion_margin(ci), r.param(ix), r.param(iy)});
        else
          pts.push_back({r.index, r.pass, r.min_margin, r.param(ix), r.param(iy)});
      });
      std::sort(pts.begin(), pts.end(),
                [](const Point& a, const Point& b) { return a.index < b.index; });
      items.reserve(std::min(pts.size(), static_cast<std::size_t>(limit)) * 150);
      for (const Point& r : pts) {
        const char* label = r.pass ? "cleared" : "not_cleared";
        count(label);
        if (!on_page()) continue;
        items += "\"index\":";
        AppendInt(items, r.index);
        items += ",\"label\":\"";
        items += label;
        items += "\",\"margin\":";
        AppendNumber(items, r.margin);
        if (cells) {
          const auto& bx = xb[IndexOf(xs, r.xv)];
          const auto& by = yb[IndexOf(ys, r.yv)];
          pair(",\"x\":", bx.first, bx.second);
          items += ",\"x_value\":";
          AppendNumber(items, r.xv);
          pair(",\"y\":", by.first, by.second);
          items += ",\"y_value\":";
          AppendNumber(items, r.yv);
        } else {
          items += ",\"x_value\":";
          AppendNumber(items, r.xv);
          items += ",\"y_value\":";
          AppendNumber(items, r.yv);
        }
        items += '}';
      }
    }

    std::string out;
    out.reserve(items.size() + 512);
    auto axis = [&](const char* key, std::size_t k) {
      out += key;
      out += "{\"hi\":";
      AppendNumber(out, At(st->hi, k));
      out += ",\"lo\":";
      AppendNumber(out, At(st->lo, k));
      out += ",\"name\":";
      AppendString(out, names[k]);
      out += '}';
    };
    // "at": the slice values of the other parameters, by name.
    std::vector<std::size_t> by_name = others;
    std::sort(by_name.begin(), by_name.end(),
              [&](std::size_t a, std::size_t b) { return names[a] < names[b]; });
    out += "{\"at\":{";
    for (std::size_t j = 0; j < by_name.size(); ++j) {
      if (j > 0) out += ',';
      AppendString(out, names[by_name[j]]);
      out += ':';
      AppendNumber(out, slice[by_name[j]]);
    }
    out += "},\"campaign_id\":";
    AppendInt(out, campaign_id);
    out += ",\"counts\":{";
    std::sort(counts.begin(), counts.end());
    for (std::size_t j = 0; j < counts.size(); ++j) {
      if (j > 0) out += ',';
      AppendString(out, counts[j].first);
      out += ':';
      AppendInt(out, counts[j].second);
    }
    out += "},\"criterion\":";
    if (ci < nc)
      AppendString(out, st->criteria[ci]);
    else
      out += "null";
    out += ",\"items\":[";
    out += items;
    out += "],\"kind\":\"";
    out += kind;
    out += "\",\"limit\":";
    AppendInt(out, limit);
    out += ",\"method\":";
    AppendString(out, st->method);
    out += ",\"offset\":";
    AppendInt(out, offset);
    out += ",\"stage_id\":";
    AppendInt(out, stage_id);
    out += ",\"total\":";
    AppendInt(out, total);
    axis(",\"x\":", ix);
    axis(",\"y\":", iy);
    out += '}';
    return out;
  });
}

std::optional<json> JsonReader::MapSlice(std::int64_t campaign_id, std::int64_t stage_id,
                                     const std::string& x, const std::string& y,
                                     const std::map<std::string, double>& at, std::int64_t limit,
                                     std::int64_t offset, const std::string& criterion) {
  std::optional<std::string> text = MapSliceText(campaign_id, stage_id, x, y, at, limit, offset, criterion);
  if (!text) return std::nullopt;
  return json::parse(*text);
}

std::optional<json> JsonReader::Probabilities(std::int64_t campaign_id, std::int64_t stage_id) {
  return reader_.Snapshot([&](db::Connection& conn_) -> std::optional<json> {
    if (!db::ReadStageKey(conn_, campaign_id, stage_id)) return std::nullopt;
    json items = json::array(), curves = json::array();
    for (const clearance::ProbabilityRecord& r : ReadProbabilities(conn_, stage_id)) {
      json e = {{"candidate", r.candidate}, {"criterion", r.criterion}, {"rho", Num(r.rho)},
                {"n", r.n},                 {"passes", r.passes},       {"p_hat", Num(r.p_hat)},
                {"ci_lo", Num(r.ci_lo)},    {"ci_hi", Num(r.ci_hi)},
                {"confidence", Num(r.confidence)}, {"chernoff_eps", Num(r.chernoff_eps)}};
      if (curves.empty() || curves.back()["candidate"] != e["candidate"] ||
          curves.back()["criterion"] != e["criterion"])
        curves.push_back({{"candidate", e["candidate"]},
                          {"criterion", e["criterion"]},
                          {"points", json::array()}});
      curves.back()["points"].push_back({{"rho", e["rho"]},
                                         {"n", e["n"]},
                                         {"passes", e["passes"]},
                                         {"p_hat", e["p_hat"]},
                                         {"ci_lo", e["ci_lo"]},
                                         {"ci_hi", e["ci_hi"]}});
      items.push_back(std::move(e));
    }
    return json{{"campaign_id", campaign_id},
                {"stage_id", stage_id},
                {"items", std::move(items)},
                {"curves", std::move(curves)}};
  });
}

std::optional<json> JsonReader::Samples(std::int64_t campaign_id, std::int64_t stage_id,
                                    VerdictFilter verdict, std::int64_t limit,
                                    std::int64_t offset) {
  CheckPage(limit, offset);
  return reader_.Snapshot([&](db::Connection& conn_) -> std::optional<json> {
    auto st = db::ReadStageKey(conn_, campaign_id, stage_id);
    if (!st) return std::nullopt;
    const db::PassFilter filter = verdict == VerdictFilter::kFail   ? db::PassFilter::kFailing
                              : verdict == VerdictFilter::kPass ? db::PassFilter::kPassing
                                                                : db::PassFilter::kAll;
    std::int64_t total = 0;
    const auto rows = db::RankedSamples(conn_, stage_id, st->parameters.size(), st->criteria.size(),
                                    filter, limit, offset, &total);
    json items = json::array();
    for (const auto& r : rows)
      items.push_back({{"index", r.index},
                       {"pass", r.pass},
                       {"min_margin", Num(r.min_margin)},
                       {"params", ParamsObject(st->parameters, r.params)},
                       {"verdicts", VerdictsArray(st->criteria, r.verdicts)}});
    json out = Page(std::move(items), total, limit, offset);
    out["verdict"] = verdict == VerdictFilter::kFail   ? "fail"
                     : verdict == VerdictFilter::kPass ? "pass"
                                                       : "all";
    out["campaign_id"] = campaign_id;
    out["stage_id"] = stage_id;
    return out;
  });
}

std::optional<json> JsonReader::Mu(std::int64_t campaign_id, std::int64_t stage_id) {
  return reader_.Snapshot([&](db::Connection& conn_) -> std::optional<json> {
    if (!db::ReadStageKey(conn_, campaign_id, stage_id)) return std::nullopt;
    const std::vector<MuPointRow> rows = ReadMuPoints(conn_, stage_id);
    std::vector<std::string> order;
    std::map<std::string, std::map<std::string, std::vector<const MuPointRow*>>> data;
    for (const MuPointRow& p : rows) {
      if (!data.count(p.design_point)) order.push_back(p.design_point);
      data[p.design_point][p.curve].push_back(&p);
    }
    std::map<std::string, json> peaks;
    for (const MuPeak& p : MuPeaks(rows))
      peaks[p.design_point][p.curve] = {{"upper", p.upper}, {"lower", Num(p.lower)},
                                        {"frequency_rad_s", p.frequency_rad_s}};
    json points = json::array();
    for (const auto& dp : order) {
      json curves = json::object();
      for (auto& kv : data[dp]) {
        auto& pts = kv.second;
        std::sort(pts.begin(), pts.end(), [](const MuPointRow* a, const MuPointRow* b) {
          return a->frequency_rad_s < b->frequency_rad_s;
        });
        json w = json::array(), up = json::array(), lo = json::array();
        for (const MuPointRow* p : pts) {
          w.push_back(Num(p->frequency_rad_s));
          up.push_back(Num(p->upper));
          lo.push_back(Num(p->lower));
        }
        curves[kv.first] = {{"frequency_rad_s", std::move(w)}, {"upper", std::move(up)},
                            {"lower", std::move(lo)}};
      }
      points.push_back({{"name", dp},
                        {"curves", std::move(curves)},
                        {"peaks", peaks.count(dp) ? peaks[dp] : json::object()}});
    }
    return json{{"campaign_id", campaign_id}, {"stage_id", stage_id},
                {"design_points", std::move(points)}};
  });
}

std::optional<json> JsonReader::HilRuns(std::int64_t campaign_id, std::int64_t stage_id,
                                    std::int64_t limit, std::int64_t offset) {
  CheckPage(limit, offset);
  return reader_.Snapshot([&](db::Connection& conn_) -> std::optional<json> {
    auto st = db::ReadStageKey(conn_, campaign_id, stage_id);
    if (!st) return std::nullopt;
    const std::int64_t total = CountHilRuns(conn_, stage_id);
    json items = json::array();
    for (const HilRunRow& r : ReadHilRuns(conn_, stage_id, limit, offset))
      items.push_back({{"id", r.id},
                       {"point_index", r.point_index},
                       {"point_label", r.label},
                       {"params", ParamsObject(st->parameters, r.params)},
                       {"verdict", r.verdict},
                       {"margin", Num(r.margin)},
                       {"model", {{"pass", r.model_pass}, {"margin", Num(r.model_margin)}}},
                       {"agreement", r.verdict == "rig_fault"
                                         ? json(nullptr)
                                         : json((r.verdict == "pass") == r.model_pass)},
                       {"fault", r.fault},
                       {"station", r.station}});
    json out = Page(std::move(items), total, limit, offset);
    out["campaign_id"] = campaign_id;
    out["stage_id"] = stage_id;
    return out;
  });
}

std::optional<json> JsonReader::HilRun(std::int64_t run_id) {
  return reader_.Snapshot([&](db::Connection& conn) -> std::optional<json> {
    const std::optional<db::HilRunDetail> d = db::ReadHilRunDetail(conn, run_id);
    if (!d) return std::nullopt;
    const db::HilRunRow& r = d->run;
    json out = {{"id", r.id},
                {"stage_id", d->stage_id},
                {"campaign_id", d->campaign_id},
                {"point_index", r.point_index},
                {"point_label", r.label},
                {"params", ParamsObject(d->parameters, r.params)},
                {"verdict", r.verdict},
                {"margin", Num(r.margin)},
                {"verdicts", VerdictsArray(d->criteria, d->verdicts)},
                {"model", {{"pass", r.model_pass}, {"margin", Num(r.model_margin)}}},
                {"agreement", r.verdict == "rig_fault" ? json(nullptr)
                                                       : json((r.verdict == "pass") == r.model_pass)},
                {"fault", r.fault},
                {"station", r.station},
                {"details", db::StoredJson(d->details)}};
    json steps = json::array(), times = json::array();
    std::vector<json> cols(d->channels.size(), json::array());
    db::ForEachTraceSample(conn, run_id,
                           [&](std::int64_t step, double time_s, const std::vector<double>& v) {
                             steps.push_back(step);
                             times.push_back(Num(time_s));
                             for (std::size_t k = 0; k < cols.size(); ++k)
                               cols[k].push_back(Num(At(v, k)));
                           });
    json values = json::object();
    for (std::size_t k = 0; k < d->channels.size(); ++k) values[d->channels[k]] = std::move(cols[k]);
    out["trace"] = {{"channels", d->channels}, {"step", std::move(steps)},
                    {"time_s", std::move(times)}, {"values", std::move(values)}};
    return out;
  });
}

}  // namespace clearrig::web
