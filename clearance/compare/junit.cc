#include "clearance/compare/junit.h"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <sstream>
#include <vector>

#include "clearance/compare/detail.h"
#include "clearance/compare/findings.h"

namespace clearance::compare {

using namespace detail;  // NOLINT: the helpers of this library

std::string UtcNow() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  return buf;
}

namespace {

constexpr int kWorstInMessage = 3;  // points named in the one-line message
constexpr int kWorstInBody = 10;    // points listed in the failure text


std::string Host() {
  char buf[256] = {0};
  if (gethostname(buf, sizeof buf - 1) != 0) return "localhost";
  return buf[0] ? buf : "localhost";
}


std::string Seconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", std::isfinite(s) && s > 0 ? s : 0.0);
  return buf;
}


constexpr std::size_t kParamsInMessage = 6;  // parameters named per point in the message

/// "name=value unit, ..." for a parameter vector in stage order: the parameters `dims` (all when
/// empty), at most `limit` of them.
std::string Where(const JUnitRun& run, const StoredStage& st, const std::vector<double>& v,
                  const std::vector<std::size_t>& dims = {}, std::size_t limit = 1000) {
  const std::vector<std::string>& names = run.parameter_names;
  std::string s;
  std::size_t shown = 0;
  for (std::size_t k = 0; k < st.parameters.size() && k < v.size(); ++k) {
    if (!dims.empty() && std::find(dims.begin(), dims.end(), k) == dims.end()) continue;
    if (shown++ == limit) {
      s += ", ...";
      break;
    }
    s += (s.empty() ? "" : ", ") + st.parameters[k] + "=" + G(v[k], 6);
    const auto it = std::find(names.begin(), names.end(), st.parameters[k]);
    if (it != names.end()) {
      const std::size_t u = static_cast<std::size_t>(it - names.begin());
      if (u < run.units.size() && !run.units[u].empty() && run.units[u] != "-") s += " " + run.units[u];
    }
  }
  return s;
}

/// One testcase as it goes into the XML.
struct Case {
  std::string name;
  double seconds = 0.0;
  enum class Kind { kPass, kFailure, kError, kSkipped } kind = Kind::kPass;
  std::string type;     // failure/error type
  std::string message;  // one line
  std::string body;     // details
  std::string station;  // the rig station that flew a hil point ("" otherwise): its system-out
};

/// Failure of a sample-based criterion: which points fail it, worst margin first.
void SampleFailure(const JUnitRun& run, const StoredStage& st, int k, Case* c) {
  const std::vector<const SampleRecord*> failing = FailingSamples(st, static_cast<std::size_t>(k));
  const auto margin = [k](const SampleRecord* s) {
    const double m = s->verdicts[static_cast<std::size_t>(k)].margin;
    return std::isnan(m) ? -INFINITY : m;
  };
  const std::size_t n = st.samples.size();
  const std::string what = st.method == "probabilistic" ? "samples" : st.method == "nominal" ? "nominal point" : "points";
  std::ostringstream msg, body;
  if (st.method == "nominal") {
    msg << "the nominal point fails '" << c->name << "'";
  } else {
    msg << failing.size() << " of " << n << " " << what << " fail '" << c->name << "' ("
        << Pct(n ? static_cast<double>(failing.size()) / static_cast<double>(n) : 0.0) << ")";
  }
  if (!failing.empty()) msg << "; worst margin " << G(margin(failing[0]));
  const std::vector<std::size_t> dims = VaryingDims(st);
  for (std::size_t i = 0; i < failing.size() && static_cast<int>(i) < kWorstInMessage; ++i)
    msg << (i ? "; " : " at ") << "#" << failing[i]->index << " ("
        << Where(run, st, failing[i]->params, dims, kParamsInMessage) << ")";
  if (static_cast<int>(failing.size()) > kWorstInMessage) msg << "; ...";
  body << "stage '" << st.name << "' (" << st.method << "), criterion '" << c->name << "': "
       << failing.size() << " of " << n << " " << what << " fail (margin < 0 is outside the requirement, in the criterion's units)\n";
  for (const auto& p : st.probabilities)
    if (p.criterion == c->name && p.candidate.empty() && std::abs(p.rho - 1.0) < 1e-12)
      body << "empirical probability of meeting it: " << G(p.p_hat) << ", " << G(100 * p.confidence, 3)
           << "% Clopper-Pearson interval [" << G(p.ci_lo) << ", " << G(p.ci_hi) << "] over " << p.n << " samples\n";
  body << "worst " << std::min<std::size_t>(failing.size(), kWorstInBody) << ", lowest margin first:\n";
  for (std::size_t i = 0; i < failing.size() && static_cast<int>(i) < kWorstInBody; ++i)
    body << "  #" << failing[i]->index << "  margin " << G(margin(failing[i]), 6) << "  at "
         << Where(run, st, failing[i]->params) << "\n";
  c->kind = Case::Kind::kFailure;
  c->type = "ClearanceCriterionFailed";
  c->message = msg.str();
  c->body = body.str();
}

/// Failure of a polynomial (box map) criterion: the boxes that are not cleared.
void BoxFailure(const StoredStage& st, Case* c) {
  const std::vector<std::size_t> dims = ActiveDims(st, st);
  auto volume = [&](const BoxRecord& b) { return BoxVolume(b, nullptr, st, dims); };
  const std::array<double, 3> frac = LabelFractions(st, st, dims);
  const std::vector<const BoxRecord*> bad = UnclearedBoxes(st);
  auto bounds = [&](const BoxRecord& b) {
    std::string s;
    for (std::size_t d : dims)
      s += (s.empty() ? "" : ", ") + st.parameters[d] + " in [" + G(b.lo[d], 5) + ", " + G(b.hi[d], 5) + "]";
    return s;
  };
  std::ostringstream msg, body;
  msg << "cleared " << Pct(frac[0]) << " of the box (not cleared " << Pct(frac[1]) << ", undetermined "
      << Pct(frac[2]) << ") in " << bad.size() << " boxes";
  for (std::size_t i = 0; i < bad.size() && static_cast<int>(i) < kWorstInMessage; ++i)
    msg << (i ? "; " : ": ") << "#" << bad[i]->index << " " << ToString(bad[i]->label) << " (" << bounds(*bad[i]) << ")";
  if (static_cast<int>(bad.size()) > kWorstInMessage) msg << "; ...";
  body << "stage '" << st.name << "' (polynomial), criterion '" << c->name << "': " << bad.size()
       << " of " << st.boxes.size() << " boxes are not cleared\n";
  for (std::size_t i = 0; i < bad.size() && static_cast<int>(i) < kWorstInBody; ++i)
    body << "  box #" << bad[i]->index << "  " << ToString(bad[i]->label) << "  centre margin "
         << G(bad[i]->margin) << "  " << Pct(volume(*bad[i])) << " of the box  " << bounds(*bad[i]) << "\n";
  c->kind = Case::Kind::kFailure;
  c->type = "ClearanceCriterionFailed";
  c->message = msg.str();
  c->body = body.str();
}

/// Failure of a mu criterion: the design points whose peak is not below 1.
void MuFailure(const StoredStage& st, Case* c) {
  const std::string curve = c->name == "mu" ? "mu_peak" : c->name;
  std::size_t total = 0;
  const std::vector<const StoredMuPeak*> bad = MuPeaksNotBelowOne(st, curve, &total);
  std::ostringstream msg, body;
  msg << bad.size() << " of " << total << " design points have a " << curve << " peak >= 1";
  for (std::size_t i = 0; i < bad.size() && static_cast<int>(i) < kWorstInMessage; ++i)
    msg << (i ? "; " : ": ") << bad[i]->design_point << " " << G(bad[i]->upper) << " at "
        << G(bad[i]->frequency_rad_s) << " rad/s";
  if (static_cast<int>(bad.size()) > kWorstInMessage) msg << "; ...";
  body << "stage '" << st.name << "' (mu), criterion '" << c->name << "' (peak < 1 required; margin = 1 - peak)\n";
  for (std::size_t i = 0; i < bad.size() && static_cast<int>(i) < kWorstInBody; ++i)
    body << "  " << bad[i]->design_point << "  peak " << G(bad[i]->upper, 6) << " (lower bound "
         << G(bad[i]->lower, 6) << ") at " << G(bad[i]->frequency_rad_s, 6) << " rad/s  margin "
         << G(1.0 - bad[i]->upper) << "\n";
  c->kind = Case::Kind::kFailure;
  c->type = "ClearanceCriterionFailed";
  c->message = msg.str();
  c->body = body.str();
}

/// Failure of a criterion of a HIL stage: the points that failed on the rig.
void HilCriterionFailure(const JUnitRun& run, const StoredStage& st, Case* c) {
  const std::vector<const StoredHilRun*> bad = FailedHilRuns(st);
  std::ostringstream msg, body;
  msg << bad.size() << " of " << st.hil_runs.size() << " points fail on the rig";
  for (std::size_t i = 0; i < bad.size() && static_cast<int>(i) < kWorstInMessage; ++i)
    msg << (i ? "; " : ": ") << "point " << bad[i]->point_index << " '" << bad[i]->label << "' margin " << G(bad[i]->margin);
  body << "stage '" << st.name << "' (hil), criterion '" << c->name << "'\n";
  for (const auto* r : bad)
    body << "  point " << r->point_index << " '" << r->label << "'  rig margin " << G(r->margin)
         << "  at " << Where(run, st, r->params) << "\n";
  c->kind = Case::Kind::kFailure;
  c->type = "ClearanceCriterionFailed";
  c->message = msg.str();
  c->body = body.str();
}

void WriteCase(std::ostringstream& x, const std::string& classname, const Case& c) {
  x << "    <testcase classname=\"" << XmlEscape(classname) << "\" name=\"" << XmlEscape(c.name)
    << "\" time=\"" << Seconds(c.seconds) << "\"";
  // Provenance of a flown point, not part of its name: the same point keeps its test case
  // whichever station flies it (the schema's testcase has no properties; system-out it has).
  if (c.kind == Case::Kind::kPass && c.station.empty()) {
    x << "/>\n";
    return;
  }
  x << ">\n";
  switch (c.kind) {
    case Case::Kind::kPass:
      break;
    case Case::Kind::kSkipped:
      x << "      <skipped message=\"" << XmlEscape(c.message) << "\"/>\n";
      break;
    case Case::Kind::kFailure:
    case Case::Kind::kError:
      x << "      <" << (c.kind == Case::Kind::kFailure ? "failure" : "error") << " type=\""
        << XmlEscape(c.type) << "\" message=\"" << XmlEscape(c.message) << "\">" << XmlEscape(c.body)
        << "</" << (c.kind == Case::Kind::kFailure ? "failure" : "error") << ">\n";
      break;
  }
  if (!c.station.empty()) x << "      <system-out>station: " << XmlEscape(c.station) << "</system-out>\n";
  x << "    </testcase>\n";
}

struct Suite {
  std::string name;
  std::vector<std::pair<std::string, std::string>> properties;
  std::vector<Case> cases;
  double seconds = 0.0;
  std::string out;
};

}  // namespace

std::string XmlEscape(const std::string& text) {
  std::string s;
  s.reserve(text.size());
  for (unsigned char ch : text) {
    switch (ch) {
      case '&': s += "&amp;"; break;
      case '<': s += "&lt;"; break;
      case '>': s += "&gt;"; break;
      case '"': s += "&quot;"; break;
      case '\'': s += "&apos;"; break;
      case '\n': s += "&#10;"; break;
      case '\r': s += "&#13;"; break;
      case '\t': s += "&#9;"; break;
      default: s += ch < 0x20 || ch == 0x7f ? '?' : static_cast<char>(ch);
    }
  }
  return s;
}

std::string JUnitXml(const JUnitRun& run, const JUnitTimings& timings,
                     const std::string& db_path) {
  std::vector<Suite> suites;
  for (std::size_t i = 0; i < run.stages.size(); ++i) {
    const JUnitStage& o = run.stages[i];
    const StoredStage st = LoadStage(db_path, run.campaign_id, o.stage_id);
    Suite s;
    s.name = run.name + "." + o.name;
    const auto secs = timings.stage_seconds.find(o.name);
    s.seconds = secs == timings.stage_seconds.end() ? 0.0 : secs->second;
    s.properties = {{"campaign", run.name},
                    {"campaign_hash", run.hash},
                    {"campaign_id", std::to_string(run.campaign_id)},
                    {"stage", o.name},
                    {"stage_id", std::to_string(o.stage_id)},
                    {"method", ToString(o.kind)},
                    {"status", ToString(o.status)},
                    {"evaluations", std::to_string(o.evaluations)},
                    {"db", db_path}};
    s.out = o.summary_json;
    std::vector<std::pair<std::string, bool>> crits = o.criteria_pass;
    if (crits.empty()) crits.push_back({"stage", o.status == StageStatus::kCompleted});
    const bool hil = !st.hil_runs.empty();
    const std::size_t n_cases = crits.size() + st.hil_runs.size();
    for (const auto& cp : crits) {
      Case c;
      c.name = cp.first;
      c.seconds = s.seconds / static_cast<double>(n_cases);
      if (o.status != StageStatus::kCompleted) {
        c.kind = Case::Kind::kError;
        c.type = "StageNotCompleted";
        c.message = "stage '" + o.name + "' " + ToString(o.status) + " after " + std::to_string(o.evaluations) +
                    " evaluations: the criterion was not fully evaluated";
        c.body = c.message + "\n";
      } else if (!cp.second) {
        const auto k = std::find(st.criteria.begin(), st.criteria.end(), cp.first);
        if (hil) HilCriterionFailure(run, st, &c);
        else if (!st.boxes.empty()) BoxFailure(st, &c);
        else if (!st.mu_peaks.empty()) MuFailure(st, &c);
        else if (k != st.criteria.end() && !st.samples.empty())
          SampleFailure(run, st, static_cast<int>(k - st.criteria.begin()), &c);
        else {
          c.kind = Case::Kind::kFailure;
          c.type = "ClearanceCriterionFailed";
          c.message = "criterion '" + cp.first + "' is not met in stage '" + o.name + "'";
          c.body = c.message + "; stage summary: " + o.summary_json + "\n";
        }
      }
      s.cases.push_back(std::move(c));
    }
    for (const auto& r : st.hil_runs) {
      Case c;
      c.name = "point " + std::to_string(r.point_index) + (r.label.empty() ? "" : " " + r.label);
      c.seconds = s.seconds / static_cast<double>(n_cases);
      c.station = r.station;
      const std::string at = Where(run, st, r.params) + (r.station.empty() ? "" : " (station " + r.station + ")");
      const std::string model = std::string("linear model: ") + (r.model_pass ? "pass" : "fail") +
                                ", margin " + G(r.model_margin);
      if (r.verdict == "fail") {
        c.kind = Case::Kind::kFailure;
        c.type = "RigPointFailed";
        c.message = "fails on the rig with margin " + G(r.margin) + " (" + model + ") at " + at;
        c.body = c.message + "\nrun id " + std::to_string(r.id) + ": GET /api/v1/hil-runs/" + std::to_string(r.id) + " for the trace\n";
      } else if (r.verdict != "pass") {
        c.kind = Case::Kind::kError;
        c.type = "RigFault";
        c.message = "rig fault: " + (r.fault.empty() ? r.verdict : r.fault) + " at " + at;
        c.body = c.message + "\n";
      }
      s.cases.push_back(std::move(c));
    }
    suites.push_back(std::move(s));
  }
  // Stages the run did not reach.
  for (const auto& u : run.unreached) {
    Suite s;
    s.name = run.name + "." + u.first;
    s.properties = {{"campaign", run.name}, {"campaign_hash", run.hash},
                    {"stage", u.first}, {"method", ToString(u.second)},
                    {"status", "not_run"}};
    Case c;
    c.name = "stage";
    c.kind = Case::Kind::kSkipped;
    c.message = std::string("not run: the campaign was ") + ToString(run.status) + " before this stage";
    s.cases.push_back(std::move(c));
    suites.push_back(std::move(s));
  }

  int tests = 0, failures = 0, errors = 0, skipped = 0;
  for (const auto& s : suites)
    for (const auto& c : s.cases) {
      ++tests;
      failures += c.kind == Case::Kind::kFailure;
      errors += c.kind == Case::Kind::kError;
      skipped += c.kind == Case::Kind::kSkipped;
    }
  const std::string ts = timings.started_utc.empty() ? UtcNow() : timings.started_utc;
  const std::string host = Host();
  std::ostringstream x;
  x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  x << "<testsuites name=\"" << XmlEscape("clearance " + run.name) << "\" tests=\"" << tests
    << "\" failures=\"" << failures << "\" errors=\"" << errors << "\" skipped=\"" << skipped
    << "\" time=\"" << Seconds(timings.total_seconds) << "\">\n";
  for (std::size_t i = 0; i < suites.size(); ++i) {
    const Suite& s = suites[i];
    int f = 0, e = 0, k = 0;
    for (const auto& c : s.cases) {
      f += c.kind == Case::Kind::kFailure;
      e += c.kind == Case::Kind::kError;
      k += c.kind == Case::Kind::kSkipped;
    }
    x << "  <testsuite name=\"" << XmlEscape(s.name) << "\" tests=\"" << s.cases.size()
      << "\" failures=\"" << f << "\" errors=\"" << e << "\" skipped=\"" << k << "\" time=\""
      << Seconds(s.seconds) << "\" timestamp=\"" << ts << "\" hostname=\"" << XmlEscape(host)
      << "\" id=\"" << i << "\" package=\"" << XmlEscape(run.name) << "\">\n";
    x << "    <properties>\n";
    for (const auto& p : s.properties)
      x << "      <property name=\"" << XmlEscape(p.first) << "\" value=\"" << XmlEscape(p.second) << "\"/>\n";
    x << "    </properties>\n";
    for (const auto& c : s.cases) WriteCase(x, s.name, c);
    if (!s.out.empty()) x << "    <system-out>" << XmlEscape(s.out) << "</system-out>\n";
    x << "  </testsuite>\n";
  }
  x << "</testsuites>\n";
  return x.str();
}

}  // namespace clearance::compare
