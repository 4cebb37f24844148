// Schema versioning: a version-1 file written with raw SQL is upgraded in place with its data
// kept; a newer or foreign file is refused with a message naming the file and the versions.

#include <sqlite3.h>

#include <gtest/gtest.h>

#include "db/queries.h"
#include "web/json_reader.h"
#include "db/schema.h"
#include "db/sqlite_store.h"
#include "tests/unit/db/db_test_util.h"

namespace clearrig::db {
namespace {

using testing::TempDir;

void RawExec(const std::string& path, const std::string& sql) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  char* err = nullptr;
  const int rc = sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &err);
  EXPECT_EQ(rc, SQLITE_OK) << (err ? err : "");
  sqlite3_free(err);
  sqlite3_close(db);
}

int RawUserVersion(const std::string& path) {
  sqlite3* db = nullptr;
  sqlite3_open(path.c_str(), &db);
  sqlite3_stmt* s = nullptr;
  sqlite3_prepare_v2(db, "PRAGMA user_version", -1, &s, nullptr);
  sqlite3_step(s);
  const int v = sqlite3_column_int(s, 0);
  sqlite3_finalize(s);
  sqlite3_close(db);
  return v;
}

// The version-1 schema as the first release wrote it, with one campaign, one grid stage and two
// samples (params blob: 2 little-endian float64; verdicts: 1 float64 margin + 1 pass byte).
const char* const kVersion1File = R"SQL(
CREATE TABLE campaigns (id INTEGER PRIMARY KEY, name TEXT NOT NULL, text_hash TEXT NOT NULL,
  text TEXT NOT NULL, source_path TEXT NOT NULL, seed INTEGER NOT NULL, status TEXT NOT NULL,
  created_utc TEXT NOT NULL, finished_utc TEXT);
CREATE INDEX campaigns_by_hash ON campaigns(text_hash);
CREATE TABLE stages (id INTEGER PRIMARY KEY, campaign_id INTEGER NOT NULL REFERENCES campaigns(id),
  idx INTEGER NOT NULL, name TEXT NOT NULL, method TEXT NOT NULL, settings TEXT NOT NULL,
  parameters TEXT NOT NULL, criteria TEXT NOT NULL, status TEXT NOT NULL, summary TEXT NOT NULL,
  evaluations INTEGER NOT NULL DEFAULT 0, UNIQUE (campaign_id, idx));
CREATE TABLE samples (stage_id INTEGER NOT NULL, idx INTEGER NOT NULL, pass INTEGER NOT NULL,
  min_margin REAL, params BLOB NOT NULL, verdicts BLOB NOT NULL, PRIMARY KEY (stage_id, idx))
  WITHOUT ROWID;
CREATE INDEX samples_by_margin ON samples(stage_id, min_margin);
INSERT INTO campaigns VALUES (1, 'old', 'abc', 'name: old', 'old.yaml', 42, 'completed',
  '2026-01-01T00:00:00.000Z', '2026-01-01T00:01:00.000Z');
INSERT INTO stages VALUES (1, 1, 0, 'grid', 'grid', '{}', '["a","b"]', '["stab"]', 'completed',
  '{"cells":2}', 2);
-- a = 1.0 (0x3FF0000000000000), b = 2.0 (0x4000000000000000); margin -0.5 (0xBFE0000000000000)
INSERT INTO samples VALUES (1, 0, 0, -0.5, x'000000000000F03F0000000000000040',
  x'000000000000E0BF00');
INSERT INTO samples VALUES (1, 1, 1, 0.5, x'00000000000000400000000000000040',
  x'000000000000E03F01');
PRAGMA user_version = 1;
)SQL";

TEST(MigrationTest, version_1_file_is_upgraded_keeping_its_data) {
  TempDir dir;
  const std::string path = dir.File("v1.db");
  RawExec(path, kVersion1File);
  ASSERT_EQ(RawUserVersion(path), 1);

  EXPECT_THROW(Reader{path}, SchemaError);  // a reader cannot upgrade
  {
    SqliteStore store(path);
    EXPECT_EQ(store.IntegrityCheck(), "ok");
    // old rows are readable through the store and new tables are writable for old stages
    auto worst = store.WorstSamples(1, 10);
    ASSERT_EQ(worst.size(), 1u);
    EXPECT_EQ(worst[0].params, (std::vector<double>{1.0, 2.0}));
    EXPECT_DOUBLE_EQ(worst[0].verdicts[0].margin, -0.5);
    EXPECT_FALSE(worst[0].verdicts[0].pass);
    clearance::BoxRecord b;
    b.lo = {0, 0};
    b.hi = {1, 1};
    store.WriteBoxes(1, {b});
  }
  EXPECT_EQ(RawUserVersion(path), kSchemaVersion);

  web::JsonReader reader(path);
  auto c = reader.Campaign(1);
  ASSERT_TRUE(c);
  EXPECT_EQ((*c)["name"], "old");
  EXPECT_EQ((*c)["seed"], 42);
  EXPECT_EQ((*c)["progress"]["done"], 0);  // column added with its default
  EXPECT_EQ((*c)["stages"][0]["summary"]["cells"], 2);
  EXPECT_TRUE((*c)["stages"][0]["parameters"][0]["nominal"].is_null());
  EXPECT_EQ((*c)["stages"][0]["counts"]["samples"], 2);
  EXPECT_EQ((*c)["stages"][0]["counts"]["boxes"], 1);
  auto s = reader.Samples(1, 1, web::VerdictFilter::kAll, 10, 0);
  EXPECT_EQ((*s)["items"][1]["params"]["a"], 2.0);
  // no nominal stored for a 2-parameter stage is fine: there is nothing to slice
  auto map = reader.MapSlice(1, 1, "a", "b", {}, 10, 0);
  EXPECT_EQ((*map)["kind"], "boxes");
}

TEST(MigrationTest, newer_file_is_refused_naming_file_and_versions) {
  TempDir dir;
  const std::string path = dir.File("future.db");
  RawExec(path, "CREATE TABLE campaigns (id INTEGER PRIMARY KEY); PRAGMA user_version = 7;");
  try {
    SqliteStore store(path);
    FAIL() << "expected SchemaError";
  } catch (const SchemaError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(path), std::string::npos) << msg;
    EXPECT_NE(msg.find("version 7"), std::string::npos) << msg;
    EXPECT_NE(msg.find("version " + std::to_string(kSchemaVersion)), std::string::npos) << msg;
  }
  EXPECT_THROW(Reader{path}, SchemaError);
  EXPECT_EQ(RawUserVersion(path), 7);  // untouched
}

TEST(MigrationTest, foreign_database_is_refused) {
  TempDir dir;
  const std::string path = dir.File("other.db");
  RawExec(path, "CREATE TABLE notes (t TEXT);");
  EXPECT_THROW(SqliteStore{path}, SchemaError);
}

TEST(MigrationTest, new_file_is_created_at_current_version_in_wal_mode) {
  TempDir dir;
  const std::string path = dir.File("new.db");
  { SqliteStore store(path); }
  EXPECT_EQ(RawUserVersion(path), kSchemaVersion);
  sqlite3* db = nullptr;
  sqlite3_open(path.c_str(), &db);
  sqlite3_stmt* s = nullptr;
  sqlite3_prepare_v2(db, "PRAGMA journal_mode", -1, &s, nullptr);
  sqlite3_step(s);
  EXPECT_STREQ(reinterpret_cast<const char*>(sqlite3_column_text(s, 0)), "wal");
  sqlite3_finalize(s);
  sqlite3_close(db);
}

TEST(MigrationTest, unopenable_path_error_names_the_file) {
  try {
    SqliteStore store("/nonexistent-dir/x/results.db");
    FAIL() << "expected DbError";
  } catch (const DbError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-dir/x/results.db"), std::string::npos);
  }
}

}  // namespace
}  // namespace clearrig::db
