#include "db/sqlite_store.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "db/codec.h"
#include "db/rows.h"
#include "db/sample_chunks.h"
#include "db/schema.h"

namespace clearrig::db {

using clearance::BoxRecord;
using clearance::CampaignRecord;
using clearance::CampaignStatus;
using clearance::HilRunRecord;
using clearance::MuPointRecord;
using clearance::ProbabilityRecord;
using clearance::SampleRecord;
using clearance::StageRecord;
using clearance::StageStatus;

namespace {

const char* const kNow = "strftime('%Y-%m-%dT%H:%M:%fZ','now')";

template <typename T>
std::string JsonArray(const std::vector<T>& v) {
  return nlohmann::json(v).dump();
}

std::vector<std::string> NamesFromJson(const std::string& text) {
  return nlohmann::json::parse(text).get<std::vector<std::string>>();
}

std::vector<double> DoublesFromJson(const std::string& text) {
  std::vector<double> out;
  for (const auto& e : nlohmann::json::parse(text))
    out.push_back(e.is_number() ? e.get<double>() : std::numeric_limits<double>::quiet_NaN());
  return out;
}

clearance::CriteriaPass CriteriaPassFromJson(const std::string& text) {
  clearance::CriteriaPass out;
  for (const auto& e : nlohmann::json::parse(text))
    if (e.is_array() && e.size() == 2) out.emplace_back(e[0].get<std::string>(), e[1].get<bool>());
  return out;
}

void CheckJsonObject(const std::string& text, const char* what) {
  auto j = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded() || !j.is_object())
    throw std::invalid_argument(std::string(what) + " is not a JSON object: " + text.substr(0, 80));
}

CampaignRecord CampaignFromRow(const Statement& s) {
  CampaignRecord c;
  c.id = s.Int(0);
  c.name = s.Text(1);
  c.text_hash = s.Text(2);
  c.text = s.Text(3);
  c.source_path = s.Text(4);
  c.seed = static_cast<std::uint64_t>(s.Int(5));
  c.status = clearance::ParseCampaignStatus(s.Text(6)).value_or(CampaignStatus::kFailed);
  c.created_utc = s.Text(7);
  c.finished_utc = s.Text(8);
  c.progress_done = s.Int(9);
  c.progress_total = s.Int(10);
  c.shard_index = static_cast<int>(s.Int(11));
  c.shard_count = static_cast<int>(s.Int(12));
  return c;
}

}  // namespace

SqliteStore::SqliteStore(const std::string& path, StoreOptions options)
    : conn_(path, /*read_only=*/false) {
  conn_.Exec("PRAGMA busy_timeout = " + std::to_string(options.busy_timeout_ms));
  // 16 KiB pages (new files only): chunk blobs span fewer overflow pages and WAL frames, which
  // measured ~30% less CPU per stored sample than 4 KiB (docs/benchmarks.md).
  conn_.Exec("PRAGMA page_size = 16384");
  conn_.Exec(options.bulk_load ? "PRAGMA journal_mode = OFF" : "PRAGMA journal_mode = WAL");
  conn_.Exec(options.bulk_load          ? "PRAGMA synchronous = OFF"
             : options.synchronous_full ? "PRAGMA synchronous = FULL"
                                        : "PRAGMA synchronous = NORMAL");
  conn_.Exec("PRAGMA foreign_keys = ON");
  conn_.Exec("PRAGMA cache_size = -65536");  // 64 MiB: keeps the margin index in memory
  Migrate(conn_);
}

SqliteStore::~SqliteStore() = default;

void SqliteStore::RequireCampaign(std::int64_t campaign_id) {
  Statement& s = conn_.Use("SELECT 1 FROM campaigns WHERE id = ?1");
  s.Bind(1, campaign_id);
  bool found = s.Step();
  s.Reset();
  if (!found) throw std::invalid_argument("unknown campaign id " + std::to_string(campaign_id));
}

const SqliteStore::StageShape& SqliteStore::Shape(std::int64_t stage_id) {
  auto it = shapes_.find(stage_id);
  if (it != shapes_.end()) return it->second;
  Statement& s = conn_.Use("SELECT parameters, criteria FROM stages WHERE id = ?1");
  s.Bind(1, stage_id);
  if (!s.Step()) {
    s.Reset();
    throw std::invalid_argument("unknown stage id " + std::to_string(stage_id));
  }
  StageShape shape{NamesFromJson(s.Text(0)).size(), NamesFromJson(s.Text(1)).size()};
  s.Reset();
  return shapes_.emplace(stage_id, shape).first->second;
}

// ---- campaigns ----

std::int64_t SqliteStore::BeginCampaign(const CampaignRecord& campaign) {
  std::lock_guard<std::mutex> lock(mu_);
  Statement& s = conn_.Use(
      std::string("INSERT INTO campaigns (name, text_hash, text, source_path, seed, status, "
                  "created_utc, progress_done, progress_total, shard_index, shard_count) VALUES "
                  "(?1, ?2, ?3, ?4, ?5, 'running', ") + kNow + ", ?6, ?7, ?8, ?9)");
  s.Bind(1, campaign.name)
      .Bind(2, campaign.text_hash)
      .Bind(3, campaign.text)
      .Bind(4, campaign.source_path)
      .Bind(5, static_cast<std::int64_t>(campaign.seed))
      .Bind(6, campaign.progress_done)
      .Bind(7, campaign.progress_total)
      .Bind(8, static_cast<std::int64_t>(campaign.shard_index))
      .Bind(9, static_cast<std::int64_t>(campaign.shard_count));
  s.Run();
  return conn_.LastInsertId();
}

std::optional<CampaignRecord> SqliteStore::FindCampaign(const std::string& text_hash) {
  std::lock_guard<std::mutex> lock(mu_);
  Statement& s = conn_.Use(
      "SELECT id, name, text_hash, text, source_path, seed, status, created_utc, finished_utc, "
      "progress_done, progress_total, shard_index, shard_count FROM campaigns WHERE text_hash = ?1 "
      "ORDER BY id DESC LIMIT 1");
  s.Bind(1, text_hash);
  std::optional<CampaignRecord> out;
  if (s.Step()) out = CampaignFromRow(s);
  s.Reset();
  return out;
}

void SqliteStore::ReopenCampaign(std::int64_t campaign_id) {
  std::lock_guard<std::mutex> lock(mu_);
  RequireCampaign(campaign_id);
  Statement& s = conn_.Use(
      "UPDATE campaigns SET status = 'running', finished_utc = NULL WHERE id = ?1");
  s.Bind(1, campaign_id).Run();
}

void SqliteStore::UpdateProgress(std::int64_t campaign_id, std::int64_t done, std::int64_t total) {
  std::lock_guard<std::mutex> lock(mu_);
  Statement& s =
      conn_.Use("UPDATE campaigns SET progress_done = ?2, progress_total = ?3 WHERE id = ?1");
  s.Bind(1, campaign_id).Bind(2, done).Bind(3, total).Run();
}

void SqliteStore::FinishCampaign(std::int64_t campaign_id, CampaignStatus status) {
  std::lock_guard<std::mutex> lock(mu_);
  RequireCampaign(campaign_id);
  Statement& s = conn_.Use(std::string("UPDATE campaigns SET status = ?2, finished_utc = ") +
                           kNow + " WHERE id = ?1");
  s.Bind(1, campaign_id).Bind(2, std::string(clearance::ToString(status))).Run();
}

// ---- stages ----

std::int64_t SqliteStore::BeginStage(const StageRecord& stage) {
  std::lock_guard<std::mutex> lock(mu_);
  CheckJsonObject(stage.settings_json, "stage settings");
  CheckJsonObject(stage.summary_json, "stage summary");
  const std::size_t np = stage.parameter_names.size();
  auto sized = [np](const std::vector<double>& v) { return v.empty() || v.size() == np; };
  if (!sized(stage.parameter_nominal) || !sized(stage.parameter_lo) || !sized(stage.parameter_hi))
    throw std::invalid_argument("stage '" + stage.name +
                                "': parameter nominal/lo/hi must be empty or one per parameter");
  WriteTransaction tx(conn_);
  RequireCampaign(stage.campaign_id);
  Statement& find = conn_.Use(
      "SELECT id, method, parameters, criteria FROM stages WHERE campaign_id = ?1 AND idx = ?2");
  find.Bind(1, stage.campaign_id).Bind(2, stage.index);
  if (find.Step()) {
    const std::int64_t id = find.Int(0);
    const bool same = find.Text(1) == clearance::ToString(stage.method) &&
                      NamesFromJson(find.Text(2)) == stage.parameter_names &&
                      NamesFromJson(find.Text(3)) == stage.criterion_names;
    find.Reset();
    if (!same)
      throw std::invalid_argument("stage " + std::to_string(stage.index) + " ('" + stage.name +
                                  "') of campaign " + std::to_string(stage.campaign_id) +
                                  " is stored with another method, parameters or criteria");
    conn_.Use("UPDATE stages SET status = 'running' WHERE id = ?1").Bind(1, id).Run();
    tx.Commit();
    return id;
  }
  find.Reset();
  Statement& s = conn_.Use(
      "INSERT INTO stages (campaign_id, idx, name, method, settings, parameters, criteria, "
      "status, summary, evaluations, parameter_nominal, parameter_lo, parameter_hi, shard_part) "
      "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, 'running', ?8, ?9, ?10, ?11, ?12, ?13)");
  s.Bind(1, stage.campaign_id)
      .Bind(2, stage.index)
      .Bind(3, stage.name)
      .Bind(4, std::string(clearance::ToString(stage.method)))
      .Bind(5, stage.settings_json)
      .Bind(6, JsonArray(stage.parameter_names))
      .Bind(7, JsonArray(stage.criterion_names))
      .Bind(8, stage.summary_json)
      .Bind(9, stage.evaluation_count)
      .Bind(10, JsonArray(stage.parameter_nominal))
      .Bind(11, JsonArray(stage.parameter_lo))
      .Bind(12, JsonArray(stage.parameter_hi))
      .Bind(13, stage.shard_part);
  s.Run();
  const std::int64_t id = conn_.LastInsertId();
  tx.Commit();
  return id;
}

std::vector<StageRecord> SqliteStore::Stages(std::int64_t campaign_id) {
  std::lock_guard<std::mutex> lock(mu_);
  Statement& s = conn_.Use(
      "SELECT id, campaign_id, idx, name, method, settings, parameters, criteria, status, "
      "summary, evaluations, parameter_nominal, parameter_lo, parameter_hi, criteria_pass, "
      "shard_part FROM stages WHERE campaign_id = ?1 ORDER BY idx");
  s.Bind(1, campaign_id);
  std::vector<StageRecord> out;
  while (s.Step()) {
    StageRecord r;
    r.id = s.Int(0);
    r.campaign_id = s.Int(1);
    r.index = static_cast<int>(s.Int(2));
    r.name = s.Text(3);
    r.method = clearance::ParseMethodKind(s.Text(4)).value_or(clearance::MethodKind::kNominal);
    r.settings_json = s.Text(5);
    r.parameter_names = NamesFromJson(s.Text(6));
    r.criterion_names = NamesFromJson(s.Text(7));
    r.status = clearance::ParseStageStatus(s.Text(8)).value_or(StageStatus::kFailed);
    r.summary_json = s.Text(9);
    r.evaluation_count = s.Int(10);
    r.parameter_nominal = DoublesFromJson(s.Text(11));
    r.parameter_lo = DoublesFromJson(s.Text(12));
    r.parameter_hi = DoublesFromJson(s.Text(13));
    r.criteria_pass = CriteriaPassFromJson(s.Text(14));
    r.shard_part = s.Text(15);
    out.push_back(std::move(r));
  }
  return out;
}

void SqliteStore::FinishStage(std::int64_t stage_id, StageStatus status,
                              const std::string& summary_json, std::int64_t evaluation_count,
                              const clearance::CriteriaPass& criteria_pass) {
  std::lock_guard<std::mutex> lock(mu_);
  CheckJsonObject(summary_json, "stage summary");
  Shape(stage_id);
  nlohmann::json flags = nlohmann::json::array();
  for (const auto& [name, pass] : criteria_pass) flags.push_back({name, pass});
  Statement& s = conn_.Use(
      "UPDATE stages SET status = ?2, summary = ?3, evaluations = ?4, criteria_pass = ?5 "
      "WHERE id = ?1");
  s.Bind(1, stage_id)
      .Bind(2, std::string(clearance::ToString(status)))
      .Bind(3, summary_json)
      .Bind(4, evaluation_count)
      .Bind(5, flags.dump())
      .Run();
}

// ---- batches ----

SqliteStore::IntervalSet& SqliteStore::Stored(std::int64_t stage_id, const StageShape& shape) {
  auto it = stored_.find(stage_id);
  if (it != stored_.end()) return it->second;
  IntervalSet set;
  for (std::int64_t i : db::StoredSampleIndices(conn_, stage_id, shape.parameters, shape.criteria)) {
    if (!set.empty() && std::prev(set.end())->second == i) std::prev(set.end())->second = i + 1;
    else set.emplace(i, i + 1);
  }
  return stored_.emplace(stage_id, std::move(set)).first->second;
}

namespace {
bool Contains(const std::map<std::int64_t, std::int64_t>& set, std::int64_t i) {
  auto it = set.upper_bound(i);
  if (it == set.begin()) return false;
  --it;
  return i < it->second;
}
void Insert(std::map<std::int64_t, std::int64_t>& set, std::int64_t i) {
  auto next = set.upper_bound(i);
  if (next != set.begin()) {
    auto prev = std::prev(next);
    if (i < prev->second) return;
    if (prev->second == i) {
      prev->second = i + 1;
      if (next != set.end() && next->first == i + 1) {
        prev->second = next->second;
        set.erase(next);
      }
      return;
    }
  }
  if (next != set.end() && next->first == i + 1) {
    const std::int64_t last = next->second;
    set.erase(next);
    set.emplace(i, last);
    return;
  }
  set.emplace(i, i + 1);
}
}  // namespace

void SqliteStore::WriteSamples(std::int64_t stage_id, const std::vector<SampleRecord>& samples) {
  std::lock_guard<std::mutex> lock(mu_);
  const StageShape shape = Shape(stage_id);
  for (const auto& r : samples)
    if (r.params.size() != shape.parameters || r.verdicts.size() != shape.criteria)
      throw std::invalid_argument("sample " + std::to_string(r.index) + " of stage " +
                                  std::to_string(stage_id) + " has " +
                                  std::to_string(r.params.size()) + " params and " +
                                  std::to_string(r.verdicts.size()) + " verdicts, expected " +
                                  std::to_string(shape.parameters) + " and " +
                                  std::to_string(shape.criteria));
  IntervalSet& stored = Stored(stage_id, shape);
  // Drop indices already stored or repeated in this batch (results are deterministic).
  IntervalSet batch_set;
  std::vector<const SampleRecord*> fresh;
  fresh.reserve(samples.size());
  for (const auto& r : samples) {
    if (Contains(stored, r.index) || Contains(batch_set, r.index)) continue;
    Insert(batch_set, r.index);
    fresh.push_back(&r);
  }
  if (fresh.empty()) return;
  WriteTransaction tx(conn_);
  Statement& s = conn_.Use(
      "INSERT INTO sample_chunks (stage_id, first_idx, n, failing, data) VALUES (?1, ?2, ?3, ?4, "
      "?5)");
  for (std::size_t at = 0; at < fresh.size(); at += kChunkSamples) {
    const std::vector<const SampleRecord*> chunk(
        fresh.begin() + static_cast<std::ptrdiff_t>(at),
        fresh.begin() + static_cast<std::ptrdiff_t>(std::min(fresh.size(), at + kChunkSamples)));
    std::int64_t first = chunk[0]->index, failing = 0;
    for (const auto* r : chunk) {
      first = std::min(first, r->index);
      failing += r->pass ? 0 : 1;
    }
    EncodeChunk(chunk, shape.parameters, shape.criteria, buf_);
    s.Bind(1, stage_id)
        .Bind(2, first)
        .Bind(3, static_cast<std::int64_t>(chunk.size()))
        .Bind(4, failing);
    s.BindBlobStatic(5, buf_.data(), buf_.size());
    s.Run();
    s.Reset();
  }
  tx.Commit();
  for (const auto* r : fresh) Insert(stored, r->index);
}

std::int64_t SqliteStore::ImportSampleChunks(std::int64_t stage_id, Connection& from, std::int64_t from_stage) {
  std::lock_guard<std::mutex> lock(mu_);
  const StageShape shape = Shape(stage_id);
  IntervalSet& stored = Stored(stage_id, shape);
  std::vector<std::int64_t> added;
  WriteTransaction tx(conn_);
  Statement& ins = conn_.Use(
      "INSERT INTO sample_chunks (stage_id, first_idx, n, failing, data) VALUES (?1, ?2, ?3, ?4, ?5)");
  Statement& sel = from.Use("SELECT first_idx, n, failing, data FROM sample_chunks WHERE stage_id = ?1 ORDER BY first_idx, id");
  sel.Bind(1, from_stage);
  IntervalSet fresh;
  while (sel.Step()) {
    const ChunkLayout L{static_cast<std::size_t>(sel.Int(1)), shape.parameters, shape.criteria};
    std::size_t bytes = 0;
    const unsigned char* data = sel.Blob(3, &bytes);
    if (bytes != L.total_bytes())
      throw std::invalid_argument("'" + from.path() + "': a sample chunk of stage " + std::to_string(from_stage) +
                                  " does not fit stage " + std::to_string(stage_id) + " (" +
                                  std::to_string(shape.parameters) + " parameters, " +
                                  std::to_string(shape.criteria) + " criteria)");
    for (std::size_t i = 0; i < L.n; ++i) {
      const auto index = static_cast<std::int64_t>(GetU64(data + 8 * i));
      if (Contains(stored, index) || Contains(fresh, index))
        throw std::invalid_argument("'" + from.path() + "': sample " + std::to_string(index) +
                                    " is already stored for stage " + std::to_string(stage_id));
      Insert(fresh, index);
      added.push_back(index);
    }
    ins.Bind(1, stage_id).Bind(2, sel.Int(0)).Bind(3, sel.Int(1)).Bind(4, sel.Int(2));
    ins.BindBlobStatic(5, data, bytes);
    ins.Run();
    ins.Reset();
  }
  sel.Reset();
  tx.Commit();
  for (std::int64_t i : added) Insert(stored, i);
  return static_cast<std::int64_t>(added.size());
}

void SqliteStore::WriteBoxes(std::int64_t stage_id, const std::vector<BoxRecord>& boxes) {
  std::lock_guard<std::mutex> lock(mu_);
  const StageShape shape = Shape(stage_id);
  for (const auto& b : boxes)
    if (b.lo.size() != shape.parameters || b.hi.size() != shape.parameters)
      throw std::invalid_argument("box " + std::to_string(b.index) + " of stage " +
                                  std::to_string(stage_id) + " has bounds of size " +
                                  std::to_string(b.lo.size()) + "/" + std::to_string(b.hi.size()) +
                                  ", expected " + std::to_string(shape.parameters));
  WriteTransaction tx(conn_);
  Statement& s = conn_.Use(
      "INSERT OR IGNORE INTO boxes (stage_id, idx, label, margin, fit_error, depth, lo, hi) "
      "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8)");
  const std::size_t half = 8 * shape.parameters;
  for (const auto& b : boxes) {
    buf_.clear();
    AppendDoubles(b.lo, buf_);
    AppendDoubles(b.hi, buf_);
    s.Bind(1, stage_id)
        .Bind(2, b.index)
        .Bind(3, std::string(clearance::ToString(b.label)))
        .Bind(4, b.margin)
        .Bind(5, b.fit_error)
        .Bind(6, b.depth);
    s.BindBlobStatic(7, buf_.data(), half);
    s.BindBlobStatic(8, buf_.data() + half, half);
    s.Run();
    s.Reset();
  }
  tx.Commit();
}

void SqliteStore::WriteProbabilities(std::int64_t stage_id,
                                     const std::vector<ProbabilityRecord>& estimates) {
  std::lock_guard<std::mutex> lock(mu_);
  Shape(stage_id);
  WriteTransaction tx(conn_);
  Statement& s = conn_.Use(
      "INSERT OR REPLACE INTO probabilities (stage_id, candidate, criterion, rho, n, passes, "
      "p_hat, ci_lo, ci_hi, confidence, chernoff_eps) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, "
      "?9, ?10, ?11)");
  for (const auto& p : estimates) {
    if (std::isnan(p.rho))
      throw std::invalid_argument("probability estimate for '" + p.criterion + "' has NaN rho");
    s.Bind(1, stage_id)
        .Bind(2, p.candidate)
        .Bind(3, p.criterion)
        .Bind(4, p.rho)
        .Bind(5, p.n)
        .Bind(6, p.passes)
        .Bind(7, p.p_hat)
        .Bind(8, p.ci_lo)
        .Bind(9, p.ci_hi)
        .Bind(10, p.confidence)
        .Bind(11, p.chernoff_eps);
    s.Run();
    s.Reset();
  }
  tx.Commit();
}

void SqliteStore::WriteMu(std::int64_t stage_id, const std::vector<MuPointRecord>& points) {
  std::lock_guard<std::mutex> lock(mu_);
  Shape(stage_id);
  WriteTransaction tx(conn_);
  Statement& s = conn_.Use(
      "INSERT INTO mu_points (stage_id, design_point, curve, frequency_rad_s, upper, lower) "
      "VALUES (?1, ?2, ?3, ?4, ?5, ?6) ON CONFLICT (stage_id, design_point, curve, "
      "frequency_rad_s) DO UPDATE SET upper = excluded.upper, lower = excluded.lower");
  for (const auto& p : points) {
    if (!std::isfinite(p.frequency_rad_s))
      throw std::invalid_argument("mu point of curve '" + p.curve + "' has a non-finite frequency");
    s.Bind(1, stage_id)
        .Bind(2, p.design_point)
        .Bind(3, p.curve)
        .Bind(4, p.frequency_rad_s)
        .Bind(5, p.upper)
        .Bind(6, p.lower);
    s.Run();
    s.Reset();
  }
  tx.Commit();
}

std::int64_t SqliteStore::WriteHilRun(std::int64_t stage_id, const HilRunRecord& run) {
  std::lock_guard<std::mutex> lock(mu_);
  const StageShape shape = Shape(stage_id);
  if (run.params.size() != shape.parameters)
    throw std::invalid_argument("HIL run of point " + std::to_string(run.point_index) + " has " +
                                std::to_string(run.params.size()) + " params, expected " +
                                std::to_string(shape.parameters));
  CheckJsonObject(run.details_json, "HIL run details");
  for (const auto& t : run.trace)
    if (t.values.size() != run.channel_names.size())
      throw std::invalid_argument("HIL trace step " + std::to_string(t.step) + " has " +
                                  std::to_string(t.values.size()) + " values for " +
                                  std::to_string(run.channel_names.size()) + " channels");
  WriteTransaction tx(conn_);
  // A retried point keeps only its last attempt.
  Statement& old = conn_.Use("SELECT id FROM hil_runs WHERE stage_id = ?1 AND point_index = ?2");
  old.Bind(1, stage_id).Bind(2, run.point_index);
  if (old.Step()) {
    const std::int64_t old_id = old.Int(0);
    old.Reset();
    conn_.Use("DELETE FROM hil_trace WHERE run_id = ?1").Bind(1, old_id).Run();
    conn_.Use("DELETE FROM hil_runs WHERE id = ?1").Bind(1, old_id).Run();
  }
  old.Reset();
  std::vector<unsigned char> params, verdicts;
  AppendDoubles(run.params, params);
  AppendVerdicts(run.verdicts, verdicts);
  Statement& s = conn_.Use(
      "INSERT INTO hil_runs (stage_id, point_index, point_label, params, verdict, margin, "
      "verdicts, model_pass, model_margin, fault, details, channels, station) VALUES (?1, ?2, ?3, ?4, ?5, "
      "?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13)");
  s.Bind(1, stage_id).Bind(2, run.point_index).Bind(3, run.point_label);
  s.BindBlobStatic(4, params.data(), params.size());
  s.Bind(5, std::string(clearance::ToString(run.verdict))).Bind(6, run.margin);
  s.BindBlobStatic(7, verdicts.data(), verdicts.size());
  s.Bind(8, run.model_pass ? 1 : 0)
      .Bind(9, run.model_margin)
      .Bind(10, run.fault)
      .Bind(11, run.details_json)
      .Bind(12, JsonArray(run.channel_names))
      .Bind(13, run.station);
  s.Run();
  s.Reset();
  const std::int64_t id = conn_.LastInsertId();
  Statement& t = conn_.Use(
      "INSERT OR REPLACE INTO hil_trace (run_id, step, time_s, vals) VALUES (?1, ?2, ?3, ?4)");
  for (const auto& step : run.trace) {
    buf_.clear();
    AppendDoubles(step.values, buf_);
    t.Bind(1, id).Bind(2, step.step).Bind(3, step.time_s);
    t.BindBlobStatic(4, buf_.data(), buf_.size());
    t.Run();
    t.Reset();
  }
  tx.Commit();
  return id;
}

// ---- resume queries ----

std::vector<std::int64_t> SqliteStore::StoredSampleIndices(std::int64_t stage_id) {
  std::lock_guard<std::mutex> lock(mu_);
  const StageShape shape = Shape(stage_id);
  return db::StoredSampleIndices(conn_, stage_id, shape.parameters, shape.criteria);
}

std::vector<clearance::ProbabilityRecord> SqliteStore::StoredProbabilities(std::int64_t stage_id) {
  std::lock_guard<std::mutex> lock(mu_);
  return ReadProbabilities(conn_, stage_id);
}

std::vector<clearance::HilRunRecord> SqliteStore::StoredHilRuns(std::int64_t stage_id) {
  std::lock_guard<std::mutex> lock(mu_);
  Statement& s = conn_.Use(
      "SELECT id, point_index, point_label, verdict, margin, model_pass, model_margin, fault, station "
      "FROM hil_runs WHERE stage_id = ?1 ORDER BY point_index");
  s.Bind(1, stage_id);
  std::vector<clearance::HilRunRecord> out;
  while (s.Step()) {
    clearance::HilRunRecord r;
    r.id = s.Int(0);
    r.point_index = s.Int(1);
    r.point_label = s.Text(2);
    const auto verdict = clearance::ParseHilVerdict(s.Text(3));
    if (!verdict) throw CorruptError(path() + ": hil run " + std::to_string(r.id) + " has verdict '" + s.Text(3) + "'");
    r.verdict = *verdict;
    r.margin = s.Real(4);
    r.model_pass = s.Int(5) != 0;
    r.model_margin = s.Real(6);
    r.fault = s.Text(7);
    r.station = s.Text(8);
    out.push_back(std::move(r));
  }
  return out;
}

std::vector<SampleRecord> SqliteStore::WorstSamples(std::int64_t stage_id, std::int64_t limit) {
  std::lock_guard<std::mutex> lock(mu_);
  const StageShape shape = Shape(stage_id);
  ReadTransaction tx(conn_);
  return RankedSamples(conn_, stage_id, shape.parameters, shape.criteria, PassFilter::kFailing,
                       limit, 0, nullptr);
}

std::string SqliteStore::IntegrityCheck() {
  std::lock_guard<std::mutex> lock(mu_);
  Statement& s = conn_.Use("PRAGMA integrity_check");
  std::string out = s.Step() ? s.Text(0) : std::string("no result");
  s.Reset();
  return out;
}

}  // namespace clearrig::db
