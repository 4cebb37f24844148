#include "clearance/compare/stored_run.h"

#include <stdlib.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <stdexcept>

#include "db/sample_chunks.h"
#include "db/schema.h"
#include "db/sqlite_store.h"

namespace clearance::compare {

namespace fs = std::filesystem;
using nlohmann::json;

ReadablePath::ReadablePath(const std::string& path) : path_(path) {
  if (!fs::exists(path))
    throw std::invalid_argument("results database '" + path + "' does not exist");
  int version = 0;
  {
    clearrig::db::Connection c(path, /*read_only=*/true);
    version = c.UserVersion();
  }
  if (version >= clearrig::db::kSchemaVersion) return;  // a newer one: the schema check says so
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

ReadablePath::~ReadablePath() {
  std::error_code ec;
  if (!tmp_.empty()) fs::remove_all(tmp_, ec);
}

namespace {

StoredStage ReadStage(clearrig::db::Connection& conn, const clearrig::db::StageRow& row) {
  namespace db = clearrig::db;
  StoredStage s;
  s.id = row.id;
  s.index = row.index;
  s.name = row.name;
  s.method = row.method;
  s.status = row.status;
  s.settings = clearrig::db::StoredJson(row.settings);
  s.summary = clearrig::db::StoredJson(row.summary);
  s.parameters = row.parameters;
  s.nominal = row.nominal;
  s.lo = row.lo;
  s.hi = row.hi;
  s.criteria = row.criteria;
  if (row.counts.samples > 0) {
    db::ForEachSample(conn, s.id, s.parameters.size(), s.criteria.size(),
                      [&](SampleRecord r) { s.samples.push_back(std::move(r)); });
    std::sort(s.samples.begin(), s.samples.end(),
              [](const SampleRecord& a, const SampleRecord& b) { return a.index < b.index; });
  }
  if (row.counts.boxes > 0) s.boxes = db::ReadBoxes(conn, s.id);
  if (row.counts.probabilities > 0) s.probabilities = db::ReadProbabilities(conn, s.id);
  if (row.counts.mu_points > 0) s.mu_peaks = db::MuPeaks(db::ReadMuPoints(conn, s.id));
  if (row.counts.hil_runs > 0) s.hil_runs = db::ReadHilRuns(conn, s.id, row.counts.hil_runs, 0);
  return s;
}

/// The id of the campaign `ref` names (newest when it names none).
std::int64_t SelectCampaign(clearrig::db::Connection& conn, const RunRef& ref) {
  const std::int64_t total = clearrig::db::CountCampaigns(conn);
  const auto items = clearrig::db::ReadCampaigns(conn, std::max<std::int64_t>(total, 1), 0);
  if (items.empty())
    throw std::invalid_argument("results database '" + ref.db + "' holds no campaigns");
  if (ref.campaign.empty()) return items[0].id;
  const bool numeric = std::all_of(ref.campaign.begin(), ref.campaign.end(),
                                   [](unsigned char ch) { return std::isdigit(ch) != 0; });
  for (const auto& it : items) {
    if (numeric && std::to_string(it.id) == ref.campaign) return it.id;
    if (!numeric && it.name == ref.campaign) return it.id;
  }
  std::string known;
  for (std::size_t i = 0; i < items.size() && i < 10; ++i)
    known += (i ? ", " : "") + std::to_string(items[i].id) + " '" + items[i].name + "'";
  if (items.size() > 10) known += ", ...";
  throw std::invalid_argument("results database '" + ref.db + "' has no campaign '" +
                              ref.campaign + "' (campaigns, newest first: " + known + ")");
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
  if (r.db.empty())
    throw std::invalid_argument("'" + text + "': empty database path (expected DB[:CAMPAIGN])");
  return r;
}

StoredRun LoadRun(clearrig::db::Connection& conn, std::int64_t campaign_id,
                  const std::string& label) {
  const auto c = clearrig::db::ReadCampaign(conn, campaign_id);
  if (!c)
    throw std::invalid_argument("results database '" + label + "' has no campaign " +
                                std::to_string(campaign_id));
  StoredRun r;
  r.db = label;
  r.id = campaign_id;
  r.name = c->name;
  r.text_hash = c->text_hash;
  r.text = c->text;
  r.status = c->status;
  r.created_utc = c->created_utc;
  for (const auto& st : clearrig::db::ReadStages(conn, campaign_id))
    r.stages.push_back(ReadStage(conn, st));
  return r;
}

StoredRun LoadRun(const RunRef& ref) {
  const ReadablePath readable(ref.db);
  clearrig::db::Connection conn(readable.path(), /*read_only=*/true);
  conn.Exec("PRAGMA busy_timeout = 5000");  // a campaign may be writing (WAL)
  clearrig::db::RequireCurrentSchema(conn);
  clearrig::db::ReadTransaction tx(conn);
  return LoadRun(conn, SelectCampaign(conn, ref), ref.db);
}

StoredStage LoadStage(const std::string& db, std::int64_t campaign_id, std::int64_t stage_id) {
  const ReadablePath readable(db);
  clearrig::db::Connection conn(readable.path(), /*read_only=*/true);
  conn.Exec("PRAGMA busy_timeout = 5000");  // a campaign may be writing (WAL)
  clearrig::db::RequireCurrentSchema(conn);
  clearrig::db::ReadTransaction tx(conn);
  for (const auto& st : clearrig::db::ReadStages(conn, campaign_id))
    if (st.id == stage_id) return ReadStage(conn, st);
  throw std::invalid_argument("results database '" + db + "' has no stage " +
                              std::to_string(stage_id) + " in campaign " +
                              std::to_string(campaign_id));
}

}  // namespace clearance::compare
