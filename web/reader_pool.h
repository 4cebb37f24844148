#pragma once
// DataSource over JsonReader (web/json_reader.h): a small pool of read-only SQLite connections (one per
// concurrent request, at most `max_readers`), so server threads never share a connection.

#include <cstddef>
#include <memory>
#include <string>

#include "web/data_source.h"

namespace clearrig::web {

/// Opens one Reader on `db_path` immediately (so a missing or foreign file fails here, with the
/// db layer's exception naming the file) and up to `max_readers` lazily. Thread-safe.
std::shared_ptr<DataSource> MakeReaderPool(const std::string& db_path, std::size_t max_readers);
/// A source whose every call throws HttpError 500 "damaged_database" with `why`: what the
/// server serves when the database failed its check on open (db::CorruptError).
std::shared_ptr<DataSource> MakeDamagedSource(const std::string& why);

}  // namespace clearrig::web
