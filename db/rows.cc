#include "db/rows.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include <nlohmann/json.hpp>

#include "db/codec.h"

namespace clearrig::db {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double At(const std::vector<double>& v, std::size_t k) { return k < v.size() ? v[k] : kNaN; }

std::int64_t CountWhere(Connection& c, const std::string& sql, std::int64_t id) {
  Statement& s = c.Use(sql);
  s.Bind(1, id);
  s.Step();
  const std::int64_t n = s.Int(0);
  s.Reset();
  return n;
}

}  // namespace

std::vector<std::string> StoredNames(const std::string& json_text) {
  const nlohmann::json j = nlohmann::json::parse(json_text, nullptr, /*allow_exceptions=*/false);
  std::vector<std::string> out;
  if (j.is_array())
    for (const auto& e : j) out.push_back(e.is_string() ? e.get<std::string>() : e.dump());
  return out;
}

std::vector<double> StoredDoubles(const std::string& json_text) {
  const nlohmann::json j = nlohmann::json::parse(json_text, nullptr, /*allow_exceptions=*/false);
  std::vector<double> out;
  if (j.is_array())
    for (const auto& e : j) out.push_back(e.is_number() ? e.get<double>() : kNaN);
  return out;
}

nlohmann::json StoredJson(const std::string& json_text) {
  nlohmann::json j = nlohmann::json::parse(json_text, nullptr, /*allow_exceptions=*/false);
  return j.is_discarded() ? nlohmann::json(json_text) : j;
}

std::int64_t CountCampaigns(Connection& c) {
  Statement& s = c.Use("SELECT count(*) FROM campaigns");
  s.Step();
  const std::int64_t n = s.Int(0);
  s.Reset();
  return n;
}

namespace {

// The campaign columns of both queries below, in this order.
constexpr const char* kCampaignColumns =
    "id, name, status, seed, source_path, text_hash, %TEXT%, created_utc, finished_utc, "
    "progress_done, progress_total, (SELECT count(*) FROM stages WHERE campaign_id = "
    "campaigns.id)";

std::string CampaignQuery(bool with_text, const std::string& rest) {
  std::string cols = kCampaignColumns;
  cols.replace(cols.find("%TEXT%"), 6, with_text ? "text" : "''");
  return "SELECT " + cols + " FROM campaigns " + rest;
}

CampaignRow CampaignFrom(const Statement& s) {
  CampaignRow r;
  r.id = s.Int(0);
  r.name = s.Text(1);
  r.status = s.Text(2);
  r.seed = static_cast<std::uint64_t>(s.Int(3));
  r.source_path = s.Text(4);
  r.text_hash = s.Text(5);
  r.text = s.Text(6);
  r.created_utc = s.Text(7);
  if (!s.IsNull(8)) r.finished_utc = s.Text(8);
  r.progress_done = s.Int(9);
  r.progress_total = s.Int(10);
  r.stage_count = s.Int(11);
  return r;
}

}  // namespace

std::vector<CampaignRow> ReadCampaigns(Connection& c, std::int64_t limit, std::int64_t offset) {
  Statement& s = c.Use(CampaignQuery(false, "ORDER BY id DESC LIMIT ?1 OFFSET ?2"));
  s.Bind(1, limit).Bind(2, offset);
  std::vector<CampaignRow> out;
  while (s.Step()) out.push_back(CampaignFrom(s));
  return out;
}

std::optional<CampaignRow> ReadCampaign(Connection& c, std::int64_t campaign_id) {
  Statement& s = c.Use(CampaignQuery(true, "WHERE id = ?1"));
  s.Bind(1, campaign_id);
  if (!s.Step()) {
    s.Reset();
    return std::nullopt;
  }
  CampaignRow r = CampaignFrom(s);
  s.Reset();
  return r;
}

std::vector<StageRow> ReadStages(Connection& c, std::int64_t campaign_id) {
  Statement& s = c.Use(
      "SELECT id, campaign_id, idx, name, method, settings, parameters, parameter_nominal, "
      "parameter_lo, parameter_hi, criteria, status, summary, evaluations, "
      "(SELECT coalesce(sum(n), 0) FROM sample_chunks WHERE stage_id = stages.id), "
      "(SELECT coalesce(sum(failing), 0) FROM sample_chunks WHERE stage_id = stages.id), "
      "(SELECT count(*) FROM boxes WHERE stage_id = stages.id), "
      "(SELECT count(*) FROM probabilities WHERE stage_id = stages.id), "
      "(SELECT count(*) FROM mu_points WHERE stage_id = stages.id), "
      "(SELECT count(*) FROM hil_runs WHERE stage_id = stages.id) "
      "FROM stages WHERE campaign_id = ?1 ORDER BY idx");
  s.Bind(1, campaign_id);
  std::vector<StageRow> out;
  while (s.Step()) {
    StageRow r;
    r.id = s.Int(0);
    r.campaign_id = s.Int(1);
    r.index = static_cast<int>(s.Int(2));
    r.name = s.Text(3);
    r.method = s.Text(4);
    r.settings = s.Text(5);
    r.parameters = StoredNames(s.Text(6));
    const std::vector<double> nominal = StoredDoubles(s.Text(7));
    const std::vector<double> lo = StoredDoubles(s.Text(8));
    const std::vector<double> hi = StoredDoubles(s.Text(9));
    for (std::size_t k = 0; k < r.parameters.size(); ++k) {
      r.nominal.push_back(At(nominal, k));
      r.lo.push_back(At(lo, k));
      r.hi.push_back(At(hi, k));
    }
    r.criteria = StoredNames(s.Text(10));
    r.status = s.Text(11);
    r.summary = s.Text(12);
    r.evaluations = s.Int(13);
    r.counts = {s.Int(14), s.Int(15), s.Int(16), s.Int(17), s.Int(18), s.Int(19)};
    out.push_back(std::move(r));
  }
  return out;
}

std::vector<clearance::BoxRecord> ReadBoxes(Connection& c, std::int64_t stage_id) {
  Statement& q = c.Use(
      "SELECT idx, label, margin, fit_error, depth, lo, hi FROM boxes WHERE stage_id = ?1 "
      "ORDER BY idx");
  q.Bind(1, stage_id);
  std::vector<clearance::BoxRecord> out;
  while (q.Step()) {
    clearance::BoxRecord b;
    b.index = q.Int(0);
    b.label = clearance::ParseBoxLabel(q.Text(1)).value_or(clearance::BoxLabel::kUndetermined);
    b.margin = q.Real(2);
    b.fit_error = q.Real(3);
    b.depth = static_cast<int>(q.Int(4));
    b.lo = q.Doubles(5);
    b.hi = q.Doubles(6);
    out.push_back(std::move(b));
  }
  return out;
}

std::vector<clearance::ProbabilityRecord> ReadProbabilities(Connection& c, std::int64_t stage_id) {
  Statement& s = c.Use(
      "SELECT candidate, criterion, rho, n, passes, p_hat, ci_lo, ci_hi, confidence, "
      "chernoff_eps FROM probabilities WHERE stage_id = ?1 ORDER BY candidate, criterion, rho");
  s.Bind(1, stage_id);
  std::vector<clearance::ProbabilityRecord> out;
  while (s.Step()) {
    clearance::ProbabilityRecord r;
    r.candidate = s.Text(0);
    r.criterion = s.Text(1);
    r.rho = s.Real(2);
    r.n = s.Int(3);
    r.passes = s.Int(4);
    r.p_hat = s.Real(5);
    r.ci_lo = s.Real(6);
    r.ci_hi = s.Real(7);
    r.confidence = s.Real(8);
    r.chernoff_eps = s.Real(9);
    out.push_back(std::move(r));
  }
  return out;
}

std::vector<MuPointRow> ReadMuPoints(Connection& c, std::int64_t stage_id) {
  Statement& s = c.Use(
      "SELECT design_point, curve, frequency_rad_s, upper, lower FROM mu_points WHERE "
      "stage_id = ?1 ORDER BY id");
  s.Bind(1, stage_id);
  std::vector<MuPointRow> out;
  while (s.Step()) out.push_back({s.Text(0), s.Text(1), s.Real(2), s.Real(3), s.Real(4)});
  return out;
}

std::vector<MuPeak> MuPeaks(const std::vector<MuPointRow>& points) {
  std::vector<std::string> order;                               // design points, first stored
  std::map<std::string, std::map<std::string, const MuPointRow*>> peak;  // dp -> curve -> peak
  for (const MuPointRow& p : points) {
    if (!peak.count(p.design_point)) order.push_back(p.design_point);
    const MuPointRow*& best = peak[p.design_point][p.curve];
    // The largest finite upper value; of equal ones, the lowest frequency (the order a
    // frequency-sorted scan keeps).
    if (std::isfinite(p.upper) &&
        (!best || p.upper > best->upper ||
         (p.upper == best->upper && p.frequency_rad_s < best->frequency_rad_s)))
      best = &p;
  }
  std::vector<MuPeak> out;
  for (const std::string& dp : order)
    for (const auto& kv : peak[dp])
      if (kv.second)
        out.push_back({dp, kv.first, kv.second->upper, kv.second->lower,
                       kv.second->frequency_rad_s});
  return out;
}

double BoxView::Lo(std::size_t k) const { return GetF64(lo + 8 * k); }
double BoxView::Hi(std::size_t k) const { return GetF64(hi + 8 * k); }

std::optional<StageKey> ReadStageKey(Connection& c, std::int64_t campaign_id,
                                     std::int64_t stage_id) {
  Statement& s = c.Use(
      "SELECT id, campaign_id, method, parameters, parameter_nominal, parameter_lo, "
      "parameter_hi, criteria FROM stages WHERE id = ?1 AND campaign_id = ?2");
  s.Bind(1, stage_id).Bind(2, campaign_id);
  if (!s.Step()) {
    s.Reset();
    return std::nullopt;
  }
  StageKey st;
  st.id = s.Int(0);
  st.campaign_id = s.Int(1);
  st.method = s.Text(2);
  st.parameters = StoredNames(s.Text(3));
  st.nominal = StoredDoubles(s.Text(4));
  st.lo = StoredDoubles(s.Text(5));
  st.hi = StoredDoubles(s.Text(6));
  st.criteria = StoredNames(s.Text(7));
  s.Reset();
  return st;
}

std::int64_t CountBoxes(Connection& c, std::int64_t stage_id) {
  return CountWhere(c, "SELECT count(*) FROM boxes WHERE stage_id = ?1", stage_id);
}

std::optional<HilRunDetail> ReadHilRunDetail(Connection& c, std::int64_t run_id) {
  Statement& s = c.Use(
      "SELECT r.id, r.stage_id, s.campaign_id, r.point_index, r.point_label, r.params, "
      "r.verdict, r.margin, r.verdicts, r.model_pass, r.model_margin, r.fault, r.details, "
      "r.channels, s.parameters, s.criteria, r.station FROM hil_runs r JOIN stages s ON s.id = r.stage_id "
      "WHERE r.id = ?1");
  s.Bind(1, run_id);
  if (!s.Step()) {
    s.Reset();
    return std::nullopt;
  }
  HilRunDetail d;
  d.run.id = s.Int(0);
  d.stage_id = s.Int(1);
  d.campaign_id = s.Int(2);
  d.run.point_index = s.Int(3);
  d.run.label = s.Text(4);
  d.run.params = s.Doubles(5);
  d.run.verdict = s.Text(6);
  d.run.margin = s.Real(7);
  d.verdicts = DecodeVerdicts(s.Bytes(8));
  d.run.model_pass = s.Int(9) != 0;
  d.run.model_margin = s.Real(10);
  d.run.fault = s.Text(11);
  d.details = s.Text(12);
  d.channels = StoredNames(s.Text(13));
  d.parameters = StoredNames(s.Text(14));
  d.criteria = StoredNames(s.Text(15));
  d.run.station = s.Text(16);
  s.Reset();
  return d;
}

std::optional<std::string> CompletedStageTag(Connection& c, std::int64_t campaign_id,
                                             std::int64_t stage_id) {
  Statement& s = c.Use(
      "SELECT c.status, s.status, c.text_hash, c.created_utc, c.finished_utc, s.evaluations, "
      "(SELECT count(*) FROM boxes WHERE stage_id = s.id), "
      "(SELECT coalesce(sum(n), 0) FROM sample_chunks WHERE stage_id = s.id) "
      "FROM stages s JOIN campaigns c ON c.id = s.campaign_id WHERE s.id = ?1 AND "
      "s.campaign_id = ?2");
  s.Bind(1, stage_id).Bind(2, campaign_id);
  std::optional<std::string> tag;
  if (s.Step() && s.Text(0) == "completed" && s.Text(1) == "completed")
    tag = std::to_string(campaign_id) + "/" + std::to_string(stage_id) + "/" + s.Text(2) + "/" +
          s.Text(3) + "/" + s.Text(4) + "/" + std::to_string(s.Int(5)) + "/" +
          std::to_string(s.Int(6)) + "/" + std::to_string(s.Int(7));
  s.Reset();
  return tag;
}

std::int64_t CountHilRuns(Connection& c, std::int64_t stage_id) {
  return CountWhere(c, "SELECT count(*) FROM hil_runs WHERE stage_id = ?1", stage_id);
}

std::vector<HilRunRow> ReadHilRuns(Connection& c, std::int64_t stage_id, std::int64_t limit,
                                   std::int64_t offset) {
  Statement& s = c.Use(
      "SELECT id, point_index, point_label, params, verdict, margin, model_pass, model_margin, "
      "fault, station FROM hil_runs WHERE stage_id = ?1 ORDER BY point_index LIMIT ?2 OFFSET ?3");
  s.Bind(1, stage_id).Bind(2, limit).Bind(3, offset);
  std::vector<HilRunRow> out;
  while (s.Step()) {
    HilRunRow r;
    r.id = s.Int(0);
    r.point_index = s.Int(1);
    r.label = s.Text(2);
    r.params = s.Doubles(3);
    r.verdict = s.Text(4);
    r.margin = s.Real(5);
    r.model_pass = s.Int(6) != 0;
    r.model_margin = s.Real(7);
    r.fault = s.Text(8);
    r.station = s.Text(9);
    out.push_back(std::move(r));
  }
  return out;
}

}  // namespace clearrig::db
