#include "db/schema.h"

#include <string>
#include <vector>

#include "db/codec.h"
#include "db/sample_chunks.h"

namespace clearrig::db {

namespace {

// Version 1: campaigns, stages and one row per sample (params: n float64; verdicts: n float64
// margins then n pass bytes) with a margin index. Version 2 replaced the per-sample rows: the
// random-order margin index dirtied one page per insert and cost ~4x the row itself.
const char* const kV1 = R"SQL(
CREATE TABLE campaigns (
  id INTEGER PRIMARY KEY,
  name TEXT NOT NULL,
  text_hash TEXT NOT NULL,
  text TEXT NOT NULL,
  source_path TEXT NOT NULL,
  seed INTEGER NOT NULL,
  status TEXT NOT NULL,
  created_utc TEXT NOT NULL,
  finished_utc TEXT
);
CREATE INDEX campaigns_by_hash ON campaigns(text_hash);
CREATE TABLE stages (
  id INTEGER PRIMARY KEY,
  campaign_id INTEGER NOT NULL REFERENCES campaigns(id),
  idx INTEGER NOT NULL,
  name TEXT NOT NULL,
  method TEXT NOT NULL,
  settings TEXT NOT NULL,
  parameters TEXT NOT NULL,
  criteria TEXT NOT NULL,
  status TEXT NOT NULL,
  summary TEXT NOT NULL,
  evaluations INTEGER NOT NULL DEFAULT 0,
  UNIQUE (campaign_id, idx)
);
CREATE TABLE samples (
  stage_id INTEGER NOT NULL,
  idx INTEGER NOT NULL,
  pass INTEGER NOT NULL,
  min_margin REAL,
  params BLOB NOT NULL,
  verdicts BLOB NOT NULL,
  PRIMARY KEY (stage_id, idx)
) WITHOUT ROWID;
CREATE INDEX samples_by_margin ON samples(stage_id, min_margin);
)SQL";

// Version 2: samples packed into chunk rows (db/codec.h: one row per written batch, columnar,
// ranking prefix first), progress, the stage parameter space (JSON arrays), and the tables of
// the later methods: map boxes, probability estimates, mu curve points, HIL runs and traces.
const char* const kV2 = R"SQL(
CREATE TABLE sample_chunks (
  id INTEGER PRIMARY KEY,
  stage_id INTEGER NOT NULL,
  first_idx INTEGER NOT NULL,
  n INTEGER NOT NULL,
  failing INTEGER NOT NULL,
  data BLOB NOT NULL
);
CREATE INDEX sample_chunks_by_stage ON sample_chunks(stage_id, first_idx);
ALTER TABLE campaigns ADD COLUMN progress_done INTEGER NOT NULL DEFAULT 0;
ALTER TABLE campaigns ADD COLUMN progress_total INTEGER NOT NULL DEFAULT 0;
ALTER TABLE stages ADD COLUMN parameter_nominal TEXT NOT NULL DEFAULT '[]';
ALTER TABLE stages ADD COLUMN parameter_lo TEXT NOT NULL DEFAULT '[]';
ALTER TABLE stages ADD COLUMN parameter_hi TEXT NOT NULL DEFAULT '[]';
CREATE TABLE boxes (
  stage_id INTEGER NOT NULL,
  idx INTEGER NOT NULL,
  label TEXT NOT NULL,
  margin REAL,
  fit_error REAL,
  depth INTEGER NOT NULL,
  lo BLOB NOT NULL,
  hi BLOB NOT NULL,
  PRIMARY KEY (stage_id, idx)
) WITHOUT ROWID;
CREATE TABLE probabilities (
  stage_id INTEGER NOT NULL,
  candidate TEXT NOT NULL,
  criterion TEXT NOT NULL,
  rho REAL NOT NULL,
  n INTEGER NOT NULL,
  passes INTEGER NOT NULL,
  p_hat REAL,
  ci_lo REAL,
  ci_hi REAL,
  confidence REAL,
  chernoff_eps REAL,
  PRIMARY KEY (stage_id, candidate, criterion, rho)
) WITHOUT ROWID;
CREATE TABLE mu_points (
  id INTEGER PRIMARY KEY,
  stage_id INTEGER NOT NULL,
  design_point TEXT NOT NULL,
  curve TEXT NOT NULL,
  frequency_rad_s REAL NOT NULL,
  upper REAL,
  lower REAL,
  UNIQUE (stage_id, design_point, curve, frequency_rad_s)
);
CREATE TABLE hil_runs (
  id INTEGER PRIMARY KEY AUTOINCREMENT,
  stage_id INTEGER NOT NULL,
  point_index INTEGER NOT NULL,
  point_label TEXT NOT NULL,
  params BLOB NOT NULL,
  verdict TEXT NOT NULL,
  margin REAL,
  verdicts BLOB NOT NULL,
  model_pass INTEGER NOT NULL,
  model_margin REAL,
  fault TEXT NOT NULL,
  details TEXT NOT NULL,
  channels TEXT NOT NULL,
  UNIQUE (stage_id, point_index)
);
CREATE TABLE hil_trace (
  run_id INTEGER NOT NULL,
  step INTEGER NOT NULL,
  time_s REAL NOT NULL,
  vals BLOB NOT NULL,
  PRIMARY KEY (run_id, step)
) WITHOUT ROWID;
)SQL";

// Version 1 -> 2 data step: packs each stage's sample rows into chunks, then drops them.
void PackVersion1Samples(Connection& c) {
  std::vector<std::int64_t> stages;
  {
    Statement& s = c.Use("SELECT DISTINCT stage_id FROM samples ORDER BY stage_id");
    while (s.Step()) stages.push_back(s.Int(0));
  }
  std::vector<clearance::SampleRecord> rows;
  std::vector<unsigned char> blob;
  auto flush = [&](std::int64_t stage_id) {
    if (rows.empty()) return;
    std::vector<const clearance::SampleRecord*> ptrs;
    std::int64_t failing = 0;
    for (const auto& r : rows) {
      ptrs.push_back(&r);
      failing += r.pass ? 0 : 1;
    }
    EncodeChunk(ptrs, rows[0].params.size(), rows[0].verdicts.size(), blob);
    Statement& ins = c.Use(
        "INSERT INTO sample_chunks (stage_id, first_idx, n, failing, data) VALUES (?1, ?2, ?3, "
        "?4, ?5)");
    ins.Bind(1, stage_id).Bind(2, rows[0].index).Bind(3, static_cast<std::int64_t>(rows.size()));
    ins.Bind(4, failing).BindBlobStatic(5, blob.data(), blob.size());
    ins.Run();
    rows.clear();
  };
  for (std::int64_t stage_id : stages) {
    Statement& s = c.Use(
        "SELECT idx, pass, min_margin, params, verdicts FROM samples WHERE stage_id = ?1 "
        "ORDER BY idx");
    s.Bind(1, stage_id);
    while (s.Step()) {
      clearance::SampleRecord r;
      r.index = s.Int(0);
      r.pass = s.Int(1) != 0;
      r.min_margin = s.Real(2);
      r.params = s.Doubles(3);
      r.verdicts = DecodeVerdicts(s.Bytes(4));
      if (!rows.empty() && (r.params.size() != rows[0].params.size() ||
                            r.verdicts.size() != rows[0].verdicts.size()))
        throw SchemaError("results database '" + c.path() + "': stage " +
                          std::to_string(stage_id) + " has samples of different sizes");
      rows.push_back(std::move(r));
      if (rows.size() == kChunkSamples) flush(stage_id);
    }
    flush(stage_id);
  }
  c.Exec("DROP INDEX samples_by_margin; DROP TABLE samples;");
}

// Version 3: cluster shards (docs/cluster.md): which share of the campaign a file holds, which
// part of each stage it ran, and the per-criterion flags of a finished stage (a resumed or
// merged campaign takes a completed stage's outcome from the store).
const char* const kV3 = R"SQL(
ALTER TABLE campaigns ADD COLUMN shard_index INTEGER NOT NULL DEFAULT 0;
ALTER TABLE campaigns ADD COLUMN shard_count INTEGER NOT NULL DEFAULT 0;
ALTER TABLE stages ADD COLUMN criteria_pass TEXT NOT NULL DEFAULT '[]';
ALTER TABLE stages ADD COLUMN shard_part TEXT NOT NULL DEFAULT '';
)SQL";

// Version 4: several rig stations (docs/hil.md): the station that flew each stored HIL point.
const char* const kV4 = R"SQL(
ALTER TABLE hil_runs ADD COLUMN station TEXT NOT NULL DEFAULT '';
)SQL";

struct Migration {
  const char* sql;             // schema change
  void (*data)(Connection&);   // data step after it, or nullptr
};
// kMigrations[v] takes version v to v + 1.
const Migration kMigrations[] = {{kV1, nullptr}, {kV2, PackVersion1Samples}, {kV3, nullptr}, {kV4, nullptr}};
static_assert(sizeof(kMigrations) / sizeof(kMigrations[0]) == kSchemaVersion,
              "one migration per schema version");

bool HasTables(Connection& c) {
  Statement& s = c.Use("SELECT count(*) FROM sqlite_master WHERE type = 'table'");
  s.Step();
  bool any = s.Int(0) > 0;
  s.Reset();
  return any;
}

std::string NewerMessage(const Connection& c, int v) {
  return "results database '" + c.path() + "' has schema version " + std::to_string(v) +
         ", newer than version " + std::to_string(kSchemaVersion) +
         " this build of ClearRig understands; use a newer ClearRig or another --db";
}

}  // namespace

void Migrate(Connection& c) {
  for (;;) {
    WriteTransaction tx(c);  // re-read the version under the write lock
    const int v = c.UserVersion();
    if (v == kSchemaVersion) {
      tx.Commit();
      return;
    }
    if (v > kSchemaVersion) throw SchemaError(NewerMessage(c, v));
    if (v < 0 || (v == 0 && HasTables(c)))
      throw SchemaError("'" + c.path() + "' is not a ClearRig results database (user_version " +
                        std::to_string(v) + " with foreign tables)");
    c.Exec(kMigrations[v].sql);
    if (kMigrations[v].data) kMigrations[v].data(c);
    c.Exec("PRAGMA user_version = " + std::to_string(v + 1));
    tx.Commit();
  }
}

void RequireCurrentSchema(Connection& c) {
  const int v = c.UserVersion();
  if (v > kSchemaVersion) throw SchemaError(NewerMessage(c, v));
  if (v < kSchemaVersion)
    throw SchemaError("results database '" + c.path() + "' has schema version " +
                      std::to_string(v) + ", older than version " +
                      std::to_string(kSchemaVersion) +
                      "; open it once for writing (e.g. clearance run --db) to upgrade it");
}

}  // namespace clearrig::db
