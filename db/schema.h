#pragma once
// The versioned result-store schema and its migrations (PRAGMA user_version). Version 1 held
// campaigns, stages and samples (the core issue); version 2 adds progress, the stage parameter
// space, map boxes, probability estimates, mu curve points, HIL runs and their traces; version 3
// adds the cluster shard of a campaign, the shard part of a stage and its per-criterion flags;
// version 4 the rig station of each HIL run.

#include "db/sqlite_util.h"

namespace clearrig::db {

/// The schema version this build writes and reads.
inline constexpr int kSchemaVersion = 4;

/// Brings the database to kSchemaVersion, one migration per transaction: an empty file is
/// created at the current version, an older one is upgraded in place keeping its data.
/// Throws SchemaError when the file is newer than kSchemaVersion or is not a ClearRig database
/// (the message names the file and the versions), DbError on any other failure.
void Migrate(Connection& c);

/// Throws SchemaError unless the database is exactly at kSchemaVersion (read-only openers,
/// which cannot upgrade). The message names the file and the versions.
void RequireCurrentSchema(Connection& c);

}  // namespace clearrig::db
