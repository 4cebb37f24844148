#include "db/queries.h"

#include "db/schema.h"

namespace clearrig::db {

Reader::Reader(const std::string& path, int busy_timeout_ms) : conn_(path, /*read_only=*/true) {
  conn_.Exec("PRAGMA busy_timeout = " + std::to_string(busy_timeout_ms));
  conn_.Exec("PRAGMA query_only = ON");
  RequireCurrentSchema(conn_);
}

Reader::~Reader() = default;

}  // namespace clearrig::db
