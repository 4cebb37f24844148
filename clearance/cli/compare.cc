#include "clearance/cli/compare.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

#include "clearance/cli/command.h"
#include "db/queries.h"
#include "db/sample_chunks.h"
#include "db/schema.h"
#include "db/sqlite_store.h"
#include "db/sqlite_util.h"

namespace clearance::cli {

using nlohmann::json;
namespace fs = std::filesystem;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// ---------------------------------------------------------------------------------------------
// Loading
// ---------------------------------------------------------------------------------------------

/// A finite double as JSON, anything else as null.
json Num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }
/// JSON number or null as double (NaN for null).
double Dbl(const json& j) { return j.is_number() ? j.get<double>() : kNaN; }
std::string Str(const json& j, const char* key) {
  return j.contains(key) && j[key].is_string() ? j[key].get<std::string>() : std::string();
}

/// The path to read `path` through: itself when it is at the current schema, else an upgraded
/// copy in a temporary directory (removed with this object). The original is never written.
class ReadablePath {
 public:
  explicit ReadablePath(const std::string& path) : path_(path) {
    if (!fs::exists(path))
      throw std::invalid_argument("results database '" + path + "' does not exist");
    int version = 0;
    {
      clearrig::db::Connection c(path, /*read_only=*/true);
      version = c.UserVersion();
    }
    if (version >= clearrig::db::kSchemaVersion) return;  // a newer one: Reader says so
    std::string tmpl = (fs::temp_directory_path() / "clearrig-compare-XXXXXX").string();
    if (mkdtemp(tmpl.data()) == nullptr)
      throw std::runtime_error("cannot create a temporary directory to upgrade '" + path + "'");
    tmp_ = tmpl;
    const std::string copy = tmp_ + "/upgraded.db";
    fs::copy_file(path, copy);
    for (const char* suffix : {"-wal", "-shm"})
      if (fs::exists(path + suffix)) fs::copy_file(path + suffix, copy + suffix);
    { clearrig::db::SqliteStore upgrade(copy); }  // migrates the copy
    path_ = copy;
  }
  ~ReadablePath() {
    std::error_code ec;
    if (!tmp_.empty()) fs::remove_all(tmp_, ec);
  }
  ReadablePath(const ReadablePath&) = delete;
  ReadablePath& operator=(const ReadablePath&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::string tmp_;
};

std::vector<std::string> Names(const json& j) {
  std::vector<std::string> out;
  if (j.is_array())
    for (const auto& e : j) out.push_back(e.is_string() ? e.get<std::string>() : e.dump());
  return out;
}

std::vector<double> ParamVector(const json& obj, const std::vector<std::string>& names) {
  std::vector<double> v;
  for (const auto& n : names) v.push_back(obj.contains(n) ? Dbl(obj[n]) : kNaN);
  return v;
}

StoredStage ReadStage(clearrig::db::Reader& reader, clearrig::db::Connection& conn,
                      std::int64_t campaign_id, const json& st) {
  StoredStage s;
  s.id = st.at("id").get<std::int64_t>();
  s.index = st.at("index").get<int>();
  s.name = Str(st, "name");
  s.method = Str(st, "method");
  s.status = Str(st, "status");
  s.settings = st.value("settings", json::object());
  s.summary = st.value("summary", json::object());
  for (const auto& p : st.at("parameters")) {
    s.parameters.push_back(p.at("name").get<std::string>());
    s.nominal.push_back(Dbl(p.value("nominal", json())));
    s.lo.push_back(Dbl(p.value("lo", json())));
    s.hi.push_back(Dbl(p.value("hi", json())));
  }
  s.criteria = Names(st.at("criteria"));
  const json& counts = st.value("counts", json::object());

  if (counts.value("samples", 0) > 0) {
    clearrig::db::ReadTransaction tx(conn);
    clearrig::db::ForEachSample(conn, s.id, s.parameters.size(), s.criteria.size(),
                                [&](SampleRecord r) { s.samples.push_back(std::move(r)); });
    std::sort(s.samples.begin(), s.samples.end(),
              [](const SampleRecord& a, const SampleRecord& b) { return a.index < b.index; });
  }
  if (counts.value("boxes", 0) > 0) {
    // The Reader serves boxes only as 2-D map slices; the gate needs every box whole.
    clearrig::db::ReadTransaction tx(conn);
    clearrig::db::Statement& q = conn.Use(
        "SELECT idx, label, margin, fit_error, depth, lo, hi FROM boxes WHERE stage_id = ?1 "
        "ORDER BY idx");
    q.Bind(1, s.id);
    while (q.Step()) {
      BoxRecord b;
      b.index = q.Int(0);
      b.label = ParseBoxLabel(q.Text(1)).value_or(BoxLabel::kUndetermined);
      b.margin = q.Real(2);
      b.fit_error = q.Real(3);
      b.depth = static_cast<int>(q.Int(4));
      b.lo = q.Doubles(5);
      b.hi = q.Doubles(6);
      s.boxes.push_back(std::move(b));
    }
  }
  if (counts.value("probabilities", 0) > 0) {
    const auto p = reader.Probabilities(campaign_id, s.id);
    if (p)
      for (const auto& e : (*p)["items"]) {
        ProbabilityRecord r;
        r.candidate = Str(e, "candidate");
        r.criterion = Str(e, "criterion");
        r.rho = Dbl(e["rho"]);
        r.n = e.value("n", std::int64_t{0});
        r.passes = e.value("passes", std::int64_t{0});
        r.p_hat = Dbl(e["p_hat"]);
        r.ci_lo = Dbl(e["ci_lo"]);
        r.ci_hi = Dbl(e["ci_hi"]);
        r.confidence = Dbl(e["confidence"]);
        r.chernoff_eps = Dbl(e["chernoff_eps"]);
        s.probabilities.push_back(std::move(r));
      }
  }
  if (counts.value("mu_points", 0) > 0) {
    const auto m = reader.Mu(campaign_id, s.id);
    if (m)
      for (const auto& dp : (*m)["design_points"])
        for (const auto& kv : dp["peaks"].items())
          s.mu_peaks.push_back({Str(dp, "name"), kv.key(), Dbl(kv.value()["upper"]),
                                Dbl(kv.value()["lower"]), Dbl(kv.value()["frequency_rad_s"])});
  }
  const std::int64_t n_hil = counts.value("hil_runs", std::int64_t{0});
  for (std::int64_t off = 0; off < n_hil; off += clearrig::db::kMaxLimit) {
    const auto h = reader.HilRuns(campaign_id, s.id, clearrig::db::kMaxLimit, off);
    if (!h) break;
    for (const auto& e : (*h)["items"]) {
      StoredHilRun r;
      r.id = e.value("id", std::int64_t{0});
      r.point_index = e.value("point_index", std::int64_t{0});
      r.label = Str(e, "point_label");
      r.params = ParamVector(e.value("params", json::object()), s.parameters);
      r.verdict = Str(e, "verdict");
      r.margin = Dbl(e.value("margin", json()));
      r.model_pass = e.value("model", json::object()).value("pass", false);
      r.model_margin = Dbl(e.value("model", json::object()).value("margin", json()));
      r.fault = Str(e, "fault");
      s.hil_runs.push_back(std::move(r));
    }
    if ((*h)["items"].empty()) break;
  }
  return s;
}

std::int64_t SelectCampaign(clearrig::db::Reader& reader, const RunRef& ref) {
  const json list = reader.ListCampaigns(clearrig::db::kMaxLimit, 0);  // newest first
  const json& items = list["items"];
  if (items.empty())
    throw std::invalid_argument("results database '" + ref.db + "' holds no campaigns");
  if (ref.campaign.empty()) return items[0]["id"].get<std::int64_t>();
  const bool numeric = std::all_of(ref.campaign.begin(), ref.campaign.end(),
                                   [](unsigned char ch) { return std::isdigit(ch) != 0; });
  for (const auto& it : items) {
    if (numeric && std::to_string(it["id"].get<std::int64_t>()) == ref.campaign)
      return it["id"].get<std::int64_t>();
    if (!numeric && it["name"] == ref.campaign) return it["id"].get<std::int64_t>();
  }
  std::string known;
  for (std::size_t i = 0; i < items.size() && i < 10; ++i)
    known += (i ? ", " : "") + std::to_string(items[i]["id"].get<std::int64_t>()) + " '" +
             items[i]["name"].get<std::string>() + "'";
  if (items.size() > 10) known += ", ...";
  throw std::invalid_argument("results database '" + ref.db + "' has no campaign '" +
                              ref.campaign + "' (campaigns, newest first: " + known + ")");
}

// ---------------------------------------------------------------------------------------------
// Campaign text relation
// ---------------------------------------------------------------------------------------------

bool ParseNumber(const std::string& s, double* out) {
  if (s.empty()) return false;
  char* end = nullptr;
  *out = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size();
}

bool SameYaml(const YAML::Node& a, const YAML::Node& b) {
  if (a.Type() != b.Type()) return false;
  switch (a.Type()) {
    case YAML::NodeType::Null:
    case YAML::NodeType::Undefined:
      return true;
    case YAML::NodeType::Scalar: {
      if (a.Scalar() == b.Scalar()) return true;
      double x = 0, y = 0;
      return ParseNumber(a.Scalar(), &x) && ParseNumber(b.Scalar(), &y) && x == y;
    }
    case YAML::NodeType::Sequence: {
      if (a.size() != b.size()) return false;
      for (std::size_t i = 0; i < a.size(); ++i)
        if (!SameYaml(a[i], b[i])) return false;
      return true;
    }
    case YAML::NodeType::Map: {
      if (a.size() != b.size()) return false;
      for (const auto& kv : a) {
        const YAML::Node other = b[kv.first.as<std::string>()];
        if (!other.IsDefined() || !SameYaml(kv.second, other)) return false;
      }
      return true;
    }
  }
  return false;
}

std::string Compact(const YAML::Node& n) {
  if (!n.IsDefined()) return "(absent)";
  std::string s;
  if (n.IsScalar()) {
    s = n.Scalar();
  } else {
    YAML::Emitter e;
    e.SetMapFormat(YAML::Flow);
    e.SetSeqFormat(YAML::Flow);
    e << n;
    s = e.c_str();
  }
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  for (char& ch : s)
    if (ch == '\n') ch = ' ';
  if (s.size() > 120) s = s.substr(0, 117) + "...";
  return s;
}

// ---------------------------------------------------------------------------------------------
// Comparison helpers
// ---------------------------------------------------------------------------------------------

json ParamsObject(const std::vector<std::string>& names, const std::vector<double>& v) {
  json o = json::object();
  for (std::size_t k = 0; k < names.size() && k < v.size(); ++k) o[names[k]] = Num(v[k]);
  return o;
}

bool Close(double a, double b) {
  if (std::isnan(a) && std::isnan(b)) return true;
  return std::abs(a - b) <= 1e-9 * (1.0 + std::max(std::abs(a), std::abs(b)));
}

bool SameVector(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t k = 0; k < a.size(); ++k)
    if (!Close(a[k], b[k])) return false;
  return true;
}

/// Why two stages of the same name and method cannot be compared point by point ("" if they can).
std::string StageMismatch(const StoredStage& b, const StoredStage& c) {
  if (b.parameters != c.parameters) return "the stages have different parameters";
  if (!SameVector(b.lo, c.lo) || !SameVector(b.hi, c.hi))
    return "the stages have different parameter ranges";
  if (b.settings != c.settings)
    return "the stage settings differ (" + b.settings.dump() + " vs " + c.settings.dump() + ")";
  return "";
}

int IndexOf(const std::vector<std::string>& v, const std::string& s) {
  auto it = std::find(v.begin(), v.end(), s);
  return it == v.end() ? -1 : static_cast<int>(it - v.begin());
}

std::string Pct(double f) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f%%", 100.0 * f);
  return buf;
}
std::string G(double v, int digits = 4) {
  if (!std::isfinite(v)) return std::isnan(v) ? "n/a" : (v > 0 ? "inf" : "-inf");
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}
std::string G(const json& v, int digits = 4) { return G(Dbl(v), digits); }

/// "name=value ..." in `order` (then any other keys of `params`).
std::string ParamsText(const json& params, const std::vector<std::string>& order = {}) {
  std::string s;
  for (const auto& n : order)
    if (params.contains(n)) s += (s.empty() ? "" : " ") + n + "=" + G(params[n], 6);
  for (const auto& kv : params.items())
    if (std::find(order.begin(), order.end(), kv.key()) == order.end())
      s += (s.empty() ? "" : " ") + kv.key() + "=" + G(kv.value(), 6);
  return s;
}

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

/// Active dimensions of a set of boxes: stage range > 0 and some box extends along it.
std::vector<std::size_t> ActiveDims(const StoredStage& b, const StoredStage& c) {
  std::vector<std::size_t> dims;
  for (std::size_t d = 0; d < b.parameters.size(); ++d) {
    if (d >= b.lo.size() || !(b.hi[d] > b.lo[d])) continue;
    bool extends = false;
    for (const auto* s : {&b, &c})
      for (const auto& x : s->boxes)
        if (d < x.lo.size() && d < x.hi.size() && x.hi[d] > x.lo[d]) extends = true;
    if (extends) dims.push_back(d);
  }
  return dims;
}

/// Volume of a box (or of the intersection of two) as a fraction of the stage box on `dims`.
double Volume(const BoxRecord& x, const BoxRecord* y, const StoredStage& st,
              const std::vector<std::size_t>& dims) {
  double v = 1.0;
  for (std::size_t d : dims) {
    double lo = x.lo[d], hi = x.hi[d];
    if (y) {
      lo = std::max(lo, y->lo[d]);
      hi = std::min(hi, y->hi[d]);
    }
    if (!(hi > lo)) return 0.0;
    v *= (hi - lo) / (st.hi[d] - st.lo[d]);
  }
  return v;
}

bool BoxFits(const BoxRecord& x, std::size_t np) { return x.lo.size() == np && x.hi.size() == np; }

json CompareBoxes(const StoredStage& b, const StoredStage& c, const CompareOptions& o,
                  std::vector<std::string>* regressions, std::vector<std::string>* improvements) {
  const std::size_t np = b.parameters.size();
  const std::vector<std::size_t> dims = ActiveDims(b, c);
  auto fractions = [&](const StoredStage& s) {
    json f = {{"cleared", 0.0}, {"not_cleared", 0.0}, {"undetermined", 0.0}};
    for (const auto& x : s.boxes)
      if (BoxFits(x, np)) f[ToString(x.label)] = f[ToString(x.label)].get<double>() + Volume(x, nullptr, b, dims);
    return f;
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
      const double vx = Volume(x, nullptr, b, dims);
      if (vx <= 0) continue;
      double covered = 0.0;
      std::set<std::string> labels;
      for (const auto& y : to.boxes) {
        if (!BoxFits(y, np)) continue;
        const double v = Volume(x, &y, b, dims);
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

json CompareProbabilities(const StoredStage& b, const StoredStage& c, const CompareOptions& o,
                          std::vector<std::string>* regressions,
                          std::vector<std::string>* improvements) {
  json out = json::array();
  auto est = [](const ProbabilityRecord& r) {
    return json{{"n", r.n}, {"passes", r.passes}, {"p_hat", Num(r.p_hat)},
                {"ci_lo", Num(r.ci_lo)}, {"ci_hi", Num(r.ci_hi)}, {"confidence", Num(r.confidence)}};
  };
  for (const auto& pb : b.probabilities) {
    const ProbabilityRecord* pc = nullptr;
    for (const auto& x : c.probabilities)
      if (x.candidate == pb.candidate && x.criterion == pb.criterion && Close(x.rho, pb.rho)) pc = &x;
    json e = {{"gain_candidate", pb.candidate}, {"criterion", pb.criterion}, {"rho", Num(pb.rho)},
              {"baseline", est(pb)}};
    std::string what = "stage '" + b.name + "' (" + b.method + "), P(" + pb.criterion + ")";
    if (!pb.candidate.empty()) what += " of '" + pb.candidate + "'";
    if (!Close(pb.rho, 1.0)) what += " at rho " + G(pb.rho);
    if (!pc) {
      e["candidate"] = nullptr;
      e["significant"] = true;
      e["regression"] = true;
      regressions->push_back(what + ": estimate missing in the candidate");
      out.push_back(std::move(e));
      continue;
    }
    // Two estimates differ significantly only when their Clopper-Pearson intervals are disjoint.
    const bool lower = pc->ci_hi < pb.ci_lo, higher = pc->ci_lo > pb.ci_hi;
    const double delta = pc->p_hat - pb.p_hat;
    const bool regression = lower && -delta > o.tolerance_probability;
    e["candidate"] = est(*pc);
    e["delta"] = Num(delta);
    e["significant"] = lower || higher;
    e["regression"] = regression;
    const std::string detail = G(pb.p_hat) + " [" + G(pb.ci_lo) + ", " + G(pb.ci_hi) + "] -> " +
                               G(pc->p_hat) + " [" + G(pc->ci_lo) + ", " + G(pc->ci_hi) + "]";
    if (regression)
      regressions->push_back(what + ": dropped significantly " + detail + " (drop " + G(-delta) +
                             " > tolerance " + G(o.tolerance_probability) + ")");
    if (higher) improvements->push_back(what + ": rose significantly " + detail);
    out.push_back(std::move(e));
  }
  return out;
}

bool IsRobustnessCurve(const std::string& curve) {
  return curve == "j_rs" || curve == "j_np" || curve == "j_rp" || curve == "mu_peak";
}

json CompareMu(const StoredStage& b, const StoredStage& c, std::vector<std::string>* regressions,
               std::vector<std::string>* improvements, std::int64_t* unchanged) {
  json out = json::array();
  for (const auto& mb : b.mu_peaks) {
    const StoredMuPeak* mc = nullptr;
    for (const auto& x : c.mu_peaks)
      if (x.design_point == mb.design_point && x.curve == mb.curve) mc = &x;
    const bool robust = IsRobustnessCurve(mb.curve);
    const bool cleared_b = robust && mb.upper < 1.0;
    const bool cleared_c = robust && mc && mc->upper < 1.0;
    const bool regression = cleared_b && !cleared_c;
    const std::string what = "stage '" + b.name + "' (mu), " + mb.design_point + " " + mb.curve + " peak";
    if (mc && Close(mb.upper, mc->upper) && !regression) {
      ++*unchanged;
      continue;
    }
    json e = {{"design_point", mb.design_point},
              {"curve", mb.curve},
              {"robustness", robust},
              {"baseline", {{"upper", Num(mb.upper)}, {"lower", Num(mb.lower)}, {"frequency_rad_s", Num(mb.frequency_rad_s)}}},
              {"candidate", mc ? json{{"upper", Num(mc->upper)}, {"lower", Num(mc->lower)}, {"frequency_rad_s", Num(mc->frequency_rad_s)}} : json(nullptr)},
              {"delta", mc ? Num(mc->upper - mb.upper) : json(nullptr)},
              {"regression", regression}};
    if (regression)
      regressions->push_back(what + (mc ? " rose from " + G(mb.upper) + " to " + G(mc->upper) + " (was < 1, is not now)"
                                        : " missing in the candidate"));
    if (robust && !cleared_b && cleared_c)
      improvements->push_back(what + " fell from " + G(mb.upper) + " to " + G(mc->upper) + " (< 1 now)");
    out.push_back(std::move(e));
  }
  return out;
}

json CompareHil(const StoredStage& b, const StoredStage& c, std::vector<std::string>* regressions,
                std::vector<std::string>* improvements, json* unmatched) {
  json out = json::array();
  std::vector<bool> used(c.hil_runs.size(), false);
  for (const auto& rb : b.hil_runs) {
    const StoredHilRun* rc = nullptr;
    for (std::size_t j = 0; j < c.hil_runs.size(); ++j)
      if (!used[j] && SameVector(rb.params, c.hil_runs[j].params)) {
        rc = &c.hil_runs[j];
        used[j] = true;
        break;
      }
    const json params = ParamsObject(b.parameters, rb.params);
    if (!rc) {
      (*unmatched)["baseline_only"].push_back({{"point_index", rb.point_index}, {"label", rb.label},
                                               {"verdict", rb.verdict}, {"params", params}});
      continue;
    }
    const bool regression = rb.verdict == "pass" && rc->verdict != "pass";
    const bool improvement = rb.verdict != "pass" && rc->verdict == "pass";
    json e = {{"point_index", rb.point_index},
              {"candidate_point_index", rc->point_index},
              {"label", rb.label},
              {"params", params},
              {"baseline", {{"verdict", rb.verdict}, {"margin", Num(rb.margin)}, {"fault", rb.fault}}},
              {"candidate", {{"verdict", rc->verdict}, {"margin", Num(rc->margin)}, {"fault", rc->fault}}},
              {"changed", rb.verdict != rc->verdict},
              {"regression", regression}};
    const std::string what = "stage '" + b.name + "' (hil), point " + std::to_string(rb.point_index) +
                             " '" + rb.label + "' [" + ParamsText(params, b.parameters) + "]";
    if (regression)
      regressions->push_back(what + ": " + rb.verdict + " -> " + rc->verdict +
                             (rc->verdict == "rig_fault" ? " (" + rc->fault + ")" : " (rig margin " + G(rb.margin) + " -> " + G(rc->margin) + ")"));
    if (improvement) improvements->push_back(what + ": " + rb.verdict + " -> pass");
    out.push_back(std::move(e));
  }
  for (std::size_t j = 0; j < c.hil_runs.size(); ++j)
    if (!used[j])
      (*unmatched)["candidate_only"].push_back(
          {{"point_index", c.hil_runs[j].point_index}, {"label", c.hil_runs[j].label},
           {"verdict", c.hil_runs[j].verdict}, {"params", ParamsObject(c.parameters, c.hil_runs[j].params)}});
  return out;
}

/// Replaces every JSON string equal to `from` by `to` (recursively).
void RenameStrings(json* j, const std::string& from, const std::string& to) {
  if (j->is_string() && j->get<std::string>() == from) *j = to;
  if (j->is_array() || j->is_object())
    for (auto& e : *j) RenameStrings(&e, from, to);
}

/// Replaces every '/'-separated segment equal to `from` by `to`.
std::string RenameSegments(const std::string& path, const std::string& from, const std::string& to) {
  std::string out, seg;
  std::istringstream in(path);
  bool first = true;
  while (std::getline(in, seg, '/')) {
    out += (first ? "" : "/") + (seg == from ? to : seg);
    first = false;
  }
  return out;
}

/// When only the control law differs, stage settings and mu design point names that echo the
/// law's name (e.g. the mu study's schedule) are renamed to the baseline's so the stages match.
StoredRun WithBaselineLawName(StoredRun c, const std::string& from, const std::string& to) {
  for (auto& st : c.stages) {
    RenameStrings(&st.settings, from, to);
    for (auto& p : st.mu_peaks) p.design_point = RenameSegments(p.design_point, from, to);
  }
  return c;
}

json RunInfo(const StoredRun& r) {
  return {{"db", r.db},           {"campaign_id", r.id}, {"name", r.name},
          {"text_hash", r.text_hash}, {"status", r.status}, {"created_utc", r.created_utc}};
}

}  // namespace

RunRef ParseRunRef(const std::string& text) {
  RunRef r;
  r.db = text;
  const std::size_t colon = text.rfind(':');
  if (colon != std::string::npos && !fs::exists(text) && colon + 1 < text.size() &&
      text.find('/', colon) == std::string::npos) {
    r.db = text.substr(0, colon);
    r.campaign = text.substr(colon + 1);
  }
  if (r.db.empty()) throw std::invalid_argument("'" + text + "': empty database path (expected DB[:CAMPAIGN])");
  return r;
}

StoredRun LoadRun(const RunRef& ref) {
  const ReadablePath readable(ref.db);
  clearrig::db::Reader reader(readable.path());
  clearrig::db::Connection conn(readable.path(), /*read_only=*/true);
  const std::int64_t id = SelectCampaign(reader, ref);
  const auto c = reader.Campaign(id);
  if (!c) throw std::invalid_argument("results database '" + ref.db + "' has no campaign " + std::to_string(id));
  StoredRun r;
  r.db = ref.db;
  r.id = id;
  r.name = Str(*c, "name");
  r.text_hash = Str(*c, "text_hash");
  r.text = Str(*c, "text");
  r.status = Str(*c, "status");
  r.created_utc = Str(*c, "created_utc");
  for (const auto& st : (*c)["stages"]) r.stages.push_back(ReadStage(reader, conn, id, st));
  return r;
}

StoredStage LoadStage(const std::string& db, std::int64_t campaign_id, std::int64_t stage_id) {
  const ReadablePath readable(db);
  clearrig::db::Reader reader(readable.path());
  clearrig::db::Connection conn(readable.path(), /*read_only=*/true);
  const auto c = reader.Campaign(campaign_id);
  if (c)
    for (const auto& st : (*c)["stages"])
      if (st["id"].get<std::int64_t>() == stage_id) return ReadStage(reader, conn, campaign_id, st);
  throw std::invalid_argument("results database '" + db + "' has no stage " + std::to_string(stage_id) +
                              " in campaign " + std::to_string(campaign_id));
}

CampaignRelation RelateCampaigns(const StoredRun& baseline, const StoredRun& candidate) {
  CampaignRelation rel;
  rel.same_text = baseline.text_hash == candidate.text_hash;
  if (rel.same_text) {
    rel.comparable = true;
    return rel;
  }
  YAML::Node a, b;
  try {
    a = YAML::Load(baseline.text);
    b = YAML::Load(candidate.text);
  } catch (const YAML::Exception&) {
    rel.differences.push_back({{"key", "(text)"}, {"baseline", baseline.text_hash}, {"candidate", candidate.text_hash}});
    return rel;
  }
  if (!a.IsMap() || !b.IsMap()) {
    rel.differences.push_back({{"key", "(text)"}, {"baseline", baseline.text_hash}, {"candidate", candidate.text_hash}});
    return rel;
  }
  std::vector<std::string> keys;
  for (const auto& kv : a) keys.push_back(kv.first.as<std::string>());
  for (const auto& kv : b) {
    const std::string k = kv.first.as<std::string>();
    if (std::find(keys.begin(), keys.end(), k) == keys.end()) keys.push_back(k);
  }
  bool only_law = true;
  const YAML::Node& ca = a;
  const YAML::Node& cb = b;
  for (const auto& k : keys) {
    const YAML::Node x = ca[k], y = cb[k];
    if (x.IsDefined() && y.IsDefined() && SameYaml(x, y)) continue;
    if (!x.IsDefined() && !y.IsDefined()) continue;
    rel.differences.push_back({{"key", k}, {"baseline", Compact(x)}, {"candidate", Compact(y)}});
    if (k != "scas" && k != "description") only_law = false;
  }
  rel.comparable = only_law;
  return rel;
}

json CompareRuns(const StoredRun& baseline, const StoredRun& candidate_as_stored, const CompareOptions& o) {
  const CampaignRelation rel = RelateCampaigns(baseline, candidate_as_stored);
  StoredRun candidate = candidate_as_stored;
  for (const auto& d : rel.differences)
    if (d["key"] == "scas" && rel.comparable)
      candidate = WithBaselineLawName(candidate_as_stored, d["candidate"].get<std::string>(),
                                      d["baseline"].get<std::string>());
  json report = {{"baseline", RunInfo(baseline)},
                 {"candidate", RunInfo(candidate)},
                 {"tolerances", {{"area", o.tolerance_area}, {"probability", o.tolerance_probability}}}};
  std::string law;
  for (const auto& d : rel.differences)
    if (d["key"] == "scas") law = d["baseline"].get<std::string>() + " -> " + d["candidate"].get<std::string>();
  std::string message;
  if (rel.same_text) {
    message = "same campaign text (hash " + baseline.text_hash + ")";
  } else if (rel.comparable) {
    message = "same campaign, " + (law.empty() ? std::string("texts differ only in description or formatting")
                                              : "control law differs (scas " + law + ")") +
              "; hashes " + baseline.text_hash + " vs " + candidate.text_hash;
  } else {
    std::string keys;
    for (const auto& d : rel.differences) keys += (keys.empty() ? "" : ", ") + d["key"].get<std::string>();
    message = "not comparable: different campaigns (hash " + baseline.text_hash + " vs " +
              candidate.text_hash + "; differing keys: " + keys + ")";
    if (o.allow_different) message += "; comparing the matching stages anyway (--allow-different)";
  }
  report["campaign"] = {{"same_text", rel.same_text},
                        {"comparable", rel.comparable},
                        {"differences", rel.differences},
                        {"message", message}};
  report["comparable"] = rel.comparable || o.allow_different;
  std::vector<std::string> regressions, improvements, notes;
  json stages = json::array();
  if (report["comparable"].get<bool>()) {
    if (baseline.status != "completed")
      notes.push_back("the baseline campaign is " + baseline.status + ", not completed");
    for (const auto& b : baseline.stages) {
      const StoredStage* c = nullptr;
      for (const auto& x : candidate.stages)
        if (x.name == b.name && x.method == b.method) c = &x;
      json st = {{"name", b.name}, {"method", b.method}, {"baseline_status", b.status},
                 {"parameters", b.parameters}};
      if (!c) {
        st["comparable"] = false;
        st["candidate_status"] = nullptr;
        st["reason"] = "no stage '" + b.name + "' (" + b.method + ") in the candidate";
        if (rel.comparable) regressions.push_back("stage '" + b.name + "' (" + b.method + ") is missing in the candidate");
        stages.push_back(std::move(st));
        continue;
      }
      st["candidate_status"] = c->status;
      std::string mismatch = StageMismatch(b, *c);
      std::vector<std::string> stage_reg;
      if (b.status == "completed" && c->status != "completed")
        stage_reg.push_back("stage '" + b.name + "' (" + b.method + ") is " + c->status +
                            " in the candidate (completed in the baseline)");
      if (mismatch.empty()) {
        const bool boxes = !b.boxes.empty() || !c->boxes.empty();
        if (boxes) {
          st["criteria"] = json::array({CompareBoxes(b, *c, o, &stage_reg, &improvements)});
        } else if (!b.samples.empty() && b.method != "polynomial") {
          const bool gated = b.method != "probabilistic";
          st["criteria"] = ComparePoints(b, *c, o, gated, &stage_reg, &improvements, &mismatch);
        }
        if (!b.probabilities.empty())
          st["probabilities"] = CompareProbabilities(b, *c, o, &stage_reg, &improvements);
        if (!b.mu_peaks.empty()) {
          std::int64_t unchanged = 0;
          st["mu_peaks"] = CompareMu(b, *c, &stage_reg, &improvements, &unchanged);
          st["mu_peaks_unchanged"] = unchanged;
        }
        if (!b.hil_runs.empty() || !c->hil_runs.empty()) {
          json unmatched = {{"baseline_only", json::array()}, {"candidate_only", json::array()}};
          st["hil"] = CompareHil(b, *c, &stage_reg, &improvements, &unmatched);
          st["hil_unmatched"] = std::move(unmatched);
        }
      }
      st["comparable"] = mismatch.empty();
      if (!mismatch.empty()) {
        st["reason"] = mismatch;
        st.erase("criteria");
        notes.push_back("stage '" + b.name + "' (" + b.method + ") not compared: " + mismatch);
      }
      st["regressions"] = stage_reg;
      regressions.insert(regressions.end(), stage_reg.begin(), stage_reg.end());
      stages.push_back(std::move(st));
    }
    for (const auto& x : candidate.stages) {
      bool found = false;
      for (const auto& b : baseline.stages) found = found || (x.name == b.name && x.method == b.method);
      if (!found) notes.push_back("stage '" + x.name + "' (" + x.method + ") is new in the candidate");
    }
  }
  report["stages"] = std::move(stages);
  report["regression"] = !regressions.empty();
  report["regressions"] = regressions;
  report["improvements"] = improvements;
  report["notes"] = notes;
  return report;
}

std::string FormatCompareReport(const json& r) {
  std::ostringstream os;
  auto run = [&](const char* label, const json& x) {
    os << label << x["db"].get<std::string>() << " campaign " << x["campaign_id"].get<std::int64_t>()
       << " '" << x["name"].get<std::string>() << "' (" << x["status"].get<std::string>() << ", "
       << x["created_utc"].get<std::string>() << ")\n";
  };
  run("baseline:  ", r["baseline"]);
  run("candidate: ", r["candidate"]);
  os << "campaign:  " << r["campaign"]["message"].get<std::string>() << "\n";
  for (const auto& d : r["campaign"]["differences"]) {
    os << "           " << d["key"].get<std::string>() << ": ";
    if (d["key"] == "description") os << "differs (free text)\n";
    else os << d["baseline"].get<std::string>() << " -> " << d["candidate"].get<std::string>() << "\n";
  }
  if (!r["comparable"].get<bool>()) {
    os << "result:    NOT COMPARABLE (use --allow-different to compare the matching stages)\n";
    return os.str();
  }
  for (const auto& st : r["stages"]) {
    os << "\nstage '" << st["name"].get<std::string>() << "' (" << st["method"].get<std::string>() << "): "
       << st["baseline_status"].get<std::string>() << " -> "
       << (st["candidate_status"].is_string() ? st["candidate_status"].get<std::string>() : std::string("missing"))
       << "\n";
    if (!st["comparable"].get<bool>()) {
      os << "  not compared: " << st["reason"].get<std::string>() << "\n";
      continue;
    }
    const std::vector<std::string> order = st.value("parameters", std::vector<std::string>{});
    for (const auto& e : st.value("criteria", json::array())) {
      const std::string flag = e["regression"].get<bool>() ? "  REGRESSION" : "";
      if (e["kind"] == "points") {
        const auto& b = e["baseline"];
        const auto& c = e["candidate"];
        os << "  " << e["criterion"].get<std::string>() << ": cleared " << b["cleared"] << "/" << b["n"]
           << " (" << Pct(Dbl(b["fraction"])) << ") -> " << c["cleared"] << "/" << c["n"] << " ("
           << Pct(Dbl(c["fraction"])) << "); lost " << e["lost"] << ", gained " << e["gained"]
           << (e["gated"].get<bool>() ? "" : e["criterion"] == "all" ? " (conjunction)" : " (listed, not gated: probabilistic stage)") << flag << "\n";
        const bool conjunction = e["criterion"] == "all" && !e["gated"].get<bool>();  // points listed above
        for (const auto& p : conjunction ? json::array() : e["lost_points"])
          os << "      lost   #" << p["index"] << " " << ParamsText(p["params"], order) << "  margin "
             << G(p["baseline_margin"]) << " -> " << (p["missing"].get<bool>() ? std::string("missing") : G(p["candidate_margin"])) << "\n";
        if (!conjunction && e["lost"].get<std::size_t>() > e["lost_points"].size())
          os << "      ... " << e["lost"].get<std::size_t>() - e["lost_points"].size() << " more lost\n";
        for (const auto& p : conjunction ? json::array() : e["gained_points"])
          os << "      gained #" << p["index"] << " " << ParamsText(p["params"], order) << "  margin "
             << G(p["baseline_margin"]) << " -> " << G(p["candidate_margin"]) << "\n";
      } else {
        os << "  " << e["criterion"].get<std::string>() << ": cleared volume "
           << Pct(e["baseline"]["cleared"].get<double>()) << " -> " << Pct(e["candidate"]["cleared"].get<double>())
           << " (not cleared " << Pct(e["baseline"]["not_cleared"].get<double>()) << " -> "
           << Pct(e["candidate"]["not_cleared"].get<double>()) << ", undetermined "
           << Pct(e["baseline"]["undetermined"].get<double>()) << " -> "
           << Pct(e["candidate"]["undetermined"].get<double>()) << "); lost "
           << Pct(e["lost_volume_fraction"].get<double>()) << ", gained "
           << Pct(e["gained_volume_fraction"].get<double>()) << flag << "\n";
        for (const auto& x : e["lost_boxes"]) {
          os << "      lost   box #" << x["index"];
          for (const auto& n : e["axes"])
            os << " " << n.get<std::string>() << "=[" << G(x["bounds"][n.get<std::string>()][0], 5) << ", "
               << G(x["bounds"][n.get<std::string>()][1], 5) << "]";
          os << " now " << x["candidate_labels"].dump() << " (" << Pct(x["changed_fraction_of_box"].get<double>())
             << " of the box)\n";
        }
        for (const auto& x : e["gained_boxes"]) {
          os << "      gained box #" << x["index"];
          for (const auto& n : e["axes"])
            os << " " << n.get<std::string>() << "=[" << G(x["bounds"][n.get<std::string>()][0], 5) << ", "
               << G(x["bounds"][n.get<std::string>()][1], 5) << "]";
          os << " was " << x["baseline_labels"].dump() << "\n";
        }
      }
    }
    for (const auto& p : st.value("probabilities", json::array())) {
      os << "  P(" << p["criterion"].get<std::string>() << ")";
      if (!Str(p, "gain_candidate").empty()) os << " of '" << Str(p, "gain_candidate") << "'";
      if (std::abs(Dbl(p["rho"]) - 1.0) > 1e-12) os << " at rho " << G(p["rho"]);
      os << ": " << G(p["baseline"]["p_hat"]) << " [" << G(p["baseline"]["ci_lo"])
         << ", " << G(p["baseline"]["ci_hi"]) << "]";
      if (p["candidate"].is_null()) {
        os << " -> missing";
      } else {
        os << " -> " << G(p["candidate"]["p_hat"]) << " [" << G(p["candidate"]["ci_lo"]) << ", "
           << G(p["candidate"]["ci_hi"]) << "]  delta " << G(p["delta"])
           << (p["significant"].get<bool>() ? " significant" : " (intervals overlap)");
      }
      os << (p["regression"].get<bool>() ? "  REGRESSION" : "") << "\n";
    }
    if (st.contains("mu_peaks")) {
      // Robustness peaks one per line; the other curves (magnitudes) only counted (see --json).
      std::set<std::string> other;
      std::size_t n_other = 0;
      for (const auto& m : st["mu_peaks"]) {
        if (!m["robustness"].get<bool>()) {
          ++n_other;
          other.insert(m["curve"].get<std::string>());
          continue;
        }
        const double b = Dbl(m["baseline"]["upper"]);
        const double c = m["candidate"].is_null() ? kNaN : Dbl(m["candidate"]["upper"]);
        os << "  " << m["design_point"].get<std::string>() << " " << m["curve"].get<std::string>()
           << " peak " << G(b) << " -> " << (m["candidate"].is_null() ? std::string("missing") : G(c))
           << (m["regression"].get<bool>() ? "  REGRESSION (was < 1)"
               : b >= 1 && c < 1             ? "  (now < 1)"
                                             : "")
           << "\n";
      }
      os << "  " << st["mu_peaks_unchanged"] << " mu peaks unchanged";
      if (n_other) {
        std::string names;
        for (const auto& n : other) names += (names.empty() ? "" : ", ") + n;
        os << "; " << n_other << " other curve peaks changed (" << names << ")";
      }
      os << "\n";
    }
    if (st.contains("hil")) {
      std::int64_t same = 0;
      for (const auto& h : st["hil"]) {
        if (!h["changed"].get<bool>()) {
          ++same;
          continue;
        }
        os << "  point " << h["point_index"] << " '" << h["label"].get<std::string>() << "' "
           << ParamsText(h["params"], order) << ": " << h["baseline"]["verdict"].get<std::string>() << " -> "
           << h["candidate"]["verdict"].get<std::string>() << " (rig margin " << G(h["baseline"]["margin"])
           << " -> " << G(h["candidate"]["margin"]) << ")"
           << (h["regression"].get<bool>() ? "  REGRESSION" : "") << "\n";
      }
      os << "  " << same << " HIL points with the same verdict";
      const auto& u = st["hil_unmatched"];
      if (!u["baseline_only"].empty() || !u["candidate_only"].empty())
        os << "; " << u["baseline_only"].size() << " flown only in the baseline, "
           << u["candidate_only"].size() << " only in the candidate (different worst cases)";
      os << "\n";
    }
  }
  for (const auto& n : r["notes"]) os << "note: " << n.get<std::string>() << "\n";
  const auto& regs = r["regressions"];
  if (regs.empty()) {
    os << "\nresult:    no regression";
    if (!r["improvements"].empty()) os << " (" << r["improvements"].size() << " improvements)";
    os << "\n";
  } else {
    os << "\nresult:    REGRESSION (" << regs.size() << ")\n";
    for (const auto& x : regs) os << "  - " << x.get<std::string>() << "\n";
  }
  return os.str();
}

int CompareExitCode(const json& report, bool fail_on_regression) {
  if (!report.value("comparable", false)) return kExitBadInput;
  if (fail_on_regression && report.value("regression", false)) return kExitRegression;
  return kExitOk;
}

}  // namespace clearance::cli
