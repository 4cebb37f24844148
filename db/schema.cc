#include "db/schema.h"

#include <string>

namespace clearrig::db {

namespace {

// Version 1: campaigns, stages and per-sample verdicts. Sample vectors are packed blobs
// (params: n float64; verdicts: n float64 margins then n pass bytes) so a batch insert is one
// row per sample; the margin index serves "worst samples first" for every verdict filter.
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

// Version 2: progress, the stage parameter space (JSON arrays), and the tables of the later
// methods: map boxes, probability estimates, mu curve points, HIL runs and traces.
const char* const kV2 = R"SQL(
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

const char* const kMigrations[] = {kV1, kV2};  // kMigrations[v] takes version v to v + 1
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
    c.Exec(kMigrations[v]);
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
