#pragma once
// A read-only connection to a results database for the read side: db/rows.h reads typed rows
// through Snapshot; web/json_reader.h encodes them as the HTTP API's documents and
// clearance/compare/ loads whole stored runs. Each Snapshot runs in one read transaction, so it
// sees a consistent state while a campaign writes (WAL).

#include <mutex>
#include <string>
#include <utility>

#include "db/sqlite_util.h"

namespace clearrig::db {

/// One read-only connection. Thread-safe (calls serialized); open one Reader per thread for
/// parallel reads. Not copyable.
class Reader {
 public:
  /// Opens `path` read-only (file path or file: URI). Throws SchemaError when the file is not at
  /// the current schema version (an older one must be upgraded by the store first), DbError when
  /// it cannot be opened; both name the file.
  explicit Reader(const std::string& path, int busy_timeout_ms = 5000);
  ~Reader();
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  /// Runs `f(connection)` in one read transaction, serialized with this Reader's other calls.
  template <typename F>
  auto Snapshot(F&& f) -> decltype(f(std::declval<Connection&>())) {
    std::lock_guard<std::mutex> lock(mu_);
    ReadTransaction tx(conn_);
    return f(conn_);
  }

 private:
  std::mutex mu_;
  Connection conn_;
};

}  // namespace clearrig::db
