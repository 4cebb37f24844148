# db: the SQLite result store (writes, clearance::ResultSink) and the read-side queries the HTTP
# server serves. See docs/db.md.
add_library(clearrig_db
  sqlite_util.cc
  schema.cc
  sample_chunks.cc
  sqlite_store.cc
  rows.cc
  queries.cc
)
clearrig_set_warnings(clearrig_db)
target_include_directories(clearrig_db PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(clearrig_db PUBLIC clearance_results SQLite::SQLite3 nlohmann_json::nlohmann_json)
