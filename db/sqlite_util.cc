#include "db/sqlite_util.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <mutex>
#include <tuple>

#include <sqlite3.h>

namespace clearrig::db {

namespace {
std::string ErrorText(sqlite3* db, const std::string& path, const char* what) {
  return "results database '" + path + "': " + what + ": " +
         (db ? sqlite3_errmsg(db) : "out of memory");
}

bool Damaged(int rc) { return (rc & 0xff) == SQLITE_CORRUPT || (rc & 0xff) == SQLITE_NOTADB; }

// Throws the error of a failed call: CorruptError when SQLite says the file is damaged.
[[noreturn]] void Fail(int rc, const std::string& msg) {
  if (Damaged(rc)) throw CorruptError(msg + " (the file is damaged)");
  throw DbError(msg);
}

// Files that passed the quick check, with the size and modification time they had then: a
// process opening the same unchanged file again (the web reader pool, a campaign's stores)
// does not pay the check twice.
std::mutex g_checked_mu;
std::map<std::string, std::tuple<dev_t, ino_t, off_t, long, long, long, long, off_t>> g_checked;

// PRAGMA quick_check (SQLite's b-tree structure check without index cross-checks, O(pages)) on
// an existing non-empty file, before any statement that could write: a damaged file is
// refused untouched.
void QuickCheck(sqlite3* db, const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0 || st.st_size == 0) return;  // a new or empty database
  // The file's identity and change time as well as size and mtime (a copy with the same size
  // and mtime is another inode), and the WAL's size (changes that live only there).
  struct stat wal {};
  const off_t wal_size = ::stat((path + "-wal").c_str(), &wal) == 0 ? wal.st_size : -1;
  const auto key = std::make_tuple(st.st_dev, st.st_ino, st.st_size, static_cast<long>(st.st_mtim.tv_sec), st.st_mtim.tv_nsec,
                                   static_cast<long>(st.st_ctim.tv_sec), st.st_ctim.tv_nsec, wal_size);
  {
    std::lock_guard<std::mutex> lock(g_checked_mu);
    const auto it = g_checked.find(path);
    if (it != g_checked.end() && it->second == key) return;
  }
  sqlite3_stmt* s = nullptr;
  int rc = sqlite3_prepare_v2(db, "PRAGMA quick_check(5)", -1, &s, nullptr);
  std::string found;
  if (rc == SQLITE_OK) {
    while ((rc = sqlite3_step(s)) == SQLITE_ROW) {
      const char* t = reinterpret_cast<const char*>(sqlite3_column_text(s, 0));
      std::string line = t != nullptr ? t : "";
      for (char& ch : line) ch = ch == '\n' ? ' ' : ch;  // one line per finding
      if (line != "ok") found += (found.empty() ? "" : "; ") + line;
    }
  }
  const std::string err = rc != SQLITE_DONE && rc != SQLITE_OK ? sqlite3_errmsg(db) : "";
  sqlite3_finalize(s);
  if ((rc & 0xff) == SQLITE_NOTADB) {
    throw CorruptError("results database '" + path + "' is not an SQLite database, or its header is damaged: " + err +
                       " (nothing was written to it)");
  }
  if (Damaged(rc) || !found.empty()) {
    throw CorruptError("results database '" + path + "' is damaged: " + (found.empty() ? err : found) +
                       " (nothing was written to it; restore it from a copy or run the campaign again)");
  }
  if (rc != SQLITE_DONE) throw DbError("results database '" + path + "': quick check: " + err);
  std::lock_guard<std::mutex> lock(g_checked_mu);
  g_checked[path] = key;
}
}  // namespace

// ---- Statement ----

Statement::Statement(sqlite3* db, const std::string& sql, const std::string& path)
    : db_(db), path_(path) {
  int rc = sqlite3_prepare_v3(db_, sql.c_str(), static_cast<int>(sql.size()),
                              SQLITE_PREPARE_PERSISTENT, &stmt_, nullptr);
  if (rc != SQLITE_OK) Fail(rc, ErrorText(db_, path_, ("prepare `" + sql + "`").c_str()));
}

Statement::~Statement() { sqlite3_finalize(stmt_); }

void Statement::Check(int rc, const char* what) {
  if (rc != SQLITE_OK) Fail(rc, ErrorText(db_, path_, what));
}

Statement& Statement::Bind(int i, std::int64_t v) {
  Check(sqlite3_bind_int64(stmt_, i, v), "bind");
  return *this;
}
Statement& Statement::Bind(int i, double v) {
  if (std::isnan(v)) return BindNull(i);
  Check(sqlite3_bind_double(stmt_, i, v), "bind");
  return *this;
}
Statement& Statement::Bind(int i, const std::string& v) {
  Check(sqlite3_bind_text(stmt_, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT),
        "bind");
  return *this;
}
Statement& Statement::BindBlobStatic(int i, const void* data, std::size_t bytes) {
  Check(sqlite3_bind_blob(stmt_, i, bytes ? data : "", static_cast<int>(bytes), SQLITE_STATIC),
        "bind");
  return *this;
}
Statement& Statement::BindNull(int i) {
  Check(sqlite3_bind_null(stmt_, i), "bind");
  return *this;
}

bool Statement::Step() {
  int rc = sqlite3_step(stmt_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  std::string msg = ErrorText(db_, path_, "step");
  sqlite3_reset(stmt_);
  Fail(rc, msg);
}

void Statement::Reset() {
  sqlite3_reset(stmt_);
  sqlite3_clear_bindings(stmt_);
}

std::int64_t Statement::Int(int i) const { return sqlite3_column_int64(stmt_, i); }
double Statement::Real(int i) const {
  if (sqlite3_column_type(stmt_, i) == SQLITE_NULL)
    return std::numeric_limits<double>::quiet_NaN();
  return sqlite3_column_double(stmt_, i);
}
std::string Statement::Text(int i) const {
  const unsigned char* t = sqlite3_column_text(stmt_, i);
  if (!t) return std::string();
  return std::string(reinterpret_cast<const char*>(t),
                     static_cast<std::size_t>(sqlite3_column_bytes(stmt_, i)));
}
std::vector<double> Statement::Doubles(int i) const {
  const void* p = sqlite3_column_blob(stmt_, i);
  auto n = static_cast<std::size_t>(sqlite3_column_bytes(stmt_, i));
  if (!p) return {};
  return DecodeDoubles(static_cast<const unsigned char*>(p), n);
}
std::vector<unsigned char> Statement::Bytes(int i) const {
  const auto* p = static_cast<const unsigned char*>(sqlite3_column_blob(stmt_, i));
  auto n = static_cast<std::size_t>(sqlite3_column_bytes(stmt_, i));
  if (!p) return {};
  return std::vector<unsigned char>(p, p + n);
}
std::string_view Statement::TextView(int i) const {
  const unsigned char* t = sqlite3_column_text(stmt_, i);
  if (!t) return {};
  return {reinterpret_cast<const char*>(t), static_cast<std::size_t>(sqlite3_column_bytes(stmt_, i))};
}
const unsigned char* Statement::Blob(int i, std::size_t* bytes) const {
  const auto* p = static_cast<const unsigned char*>(sqlite3_column_blob(stmt_, i));
  *bytes = p ? static_cast<std::size_t>(sqlite3_column_bytes(stmt_, i)) : 0;
  return p;
}
bool Statement::IsNull(int i) const { return sqlite3_column_type(stmt_, i) == SQLITE_NULL; }

// ---- Connection ----

Connection::Connection(const std::string& path, bool read_only) : path_(path) {
  // Side files the open may create; removed again (when empty) if the file fails its check.
  struct stat side {};
  const bool had_wal = ::stat((path + "-wal").c_str(), &side) == 0;
  const bool had_shm = ::stat((path + "-shm").c_str(), &side) == 0;
  int flags = SQLITE_OPEN_URI | SQLITE_OPEN_NOMUTEX |
              (read_only ? SQLITE_OPEN_READONLY : (SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE));
  int rc = sqlite3_open_v2(path.c_str(), &db_, flags, nullptr);
  if (rc != SQLITE_OK) {
    std::string msg = ErrorText(db_, path_, "open");
    sqlite3_close_v2(db_);
    db_ = nullptr;
    Fail(rc, msg);
  }
  sqlite3_extended_result_codes(db_, 1);
  // A running campaign may hold the file busy (a checkpoint, WAL recovery): wait as the
  // callers' own busy_timeout does, instead of failing the check at once.
  sqlite3_busy_timeout(db_, 5000);
  // The last close of a WAL database checkpoints into the main file: never into a damaged one.
  sqlite3_db_config(db_, SQLITE_DBCONFIG_NO_CKPT_ON_CLOSE, 1, nullptr);
  try {
    if (path.rfind("file:", 0) != 0 && path != ":memory:") QuickCheck(db_, path);
  } catch (...) {
    sqlite3_close_v2(db_);
    db_ = nullptr;
    struct stat wal {};
    if (!had_wal && ::stat((path + "-wal").c_str(), &wal) == 0 && wal.st_size == 0) {
      ::unlink((path + "-wal").c_str());
      if (!had_shm) ::unlink((path + "-shm").c_str());
    }
    throw;
  }
  sqlite3_db_config(db_, SQLITE_DBCONFIG_NO_CKPT_ON_CLOSE, 0, nullptr);
}

Connection::~Connection() {
  cache_.clear();  // finalize statements before closing
  sqlite3_close_v2(db_);
}

void Connection::Exec(const std::string& sql) {
  char* err = nullptr;
  int rc = sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err);
  if (rc != SQLITE_OK) {
    std::string msg = "results database '" + path_ + "': `" + sql.substr(0, 80) + "`: " +
                      (err ? err : sqlite3_errmsg(db_));
    sqlite3_free(err);
    Fail(rc, msg);
  }
}

Statement& Connection::Use(const std::string& sql) {
  auto it = cache_.find(sql);
  if (it == cache_.end())
    it = cache_.emplace(sql, std::make_unique<Statement>(db_, sql, path_)).first;
  it->second->Reset();
  return *it->second;
}

int Connection::UserVersion() {
  Statement& s = Use("PRAGMA user_version");
  s.Step();
  auto v = static_cast<int>(s.Int(0));
  s.Reset();
  return v;
}

std::int64_t Connection::LastInsertId() const { return sqlite3_last_insert_rowid(db_); }

// ---- BlobReader ----

BlobReader::BlobReader(Connection& c, std::string table, std::string column)
    : c_(c), table_(std::move(table)), column_(std::move(column)) {}

BlobReader::~BlobReader() {
  if (blob_) sqlite3_blob_close(blob_);
}

std::size_t BlobReader::Open(std::int64_t rowid) {
  int rc = blob_ ? sqlite3_blob_reopen(blob_, rowid)
                 : sqlite3_blob_open(c_.raw(), "main", table_.c_str(), column_.c_str(), rowid,
                                     /*flags=*/0, &blob_);
  if (rc != SQLITE_OK) {
    std::string msg = ErrorText(c_.raw(), c_.path(), ("open blob " + table_ + "." + column_ +
                                                      " row " + std::to_string(rowid)).c_str());
    if (blob_) sqlite3_blob_close(blob_);
    blob_ = nullptr;
    Fail(rc, msg);
  }
  return static_cast<std::size_t>(sqlite3_blob_bytes(blob_));
}

void BlobReader::Read(void* out, std::size_t bytes, std::size_t offset) {
  if (!blob_) throw DbError("results database '" + c_.path() + "': blob read before open");
  if (bytes == 0) return;
  int rc = sqlite3_blob_read(blob_, out, static_cast<int>(bytes), static_cast<int>(offset));
  if (rc != SQLITE_OK) Fail(rc, ErrorText(c_.raw(), c_.path(), "read blob"));
}

// ---- transactions ----

WriteTransaction::WriteTransaction(Connection& c) : c_(c) { c_.Use("BEGIN IMMEDIATE").Run(); }
WriteTransaction::~WriteTransaction() {
  if (!done_) {
    try {
      c_.Use("ROLLBACK").Run();
    } catch (...) {  // a failed rollback leaves SQLite to roll back on close
    }
  }
}
void WriteTransaction::Commit() {
  c_.Use("COMMIT").Run();
  done_ = true;
}

ReadTransaction::ReadTransaction(Connection& c) : c_(c) { c_.Use("BEGIN").Run(); }
ReadTransaction::~ReadTransaction() {
  try {
    c_.Use("COMMIT").Run();
  } catch (...) {
  }
}

// ---- blobs ----

void AppendDoubles(const std::vector<double>& v, std::vector<unsigned char>& out) {
  static_assert(std::numeric_limits<double>::is_iec559, "IEEE-754 doubles required");
  const std::size_t at = out.size();
  out.resize(at + 8 * v.size());
  for (std::size_t k = 0; k < v.size(); ++k) {
    std::uint64_t bits;
    std::memcpy(&bits, &v[k], 8);
    for (int b = 0; b < 8; ++b)
      out[at + 8 * k + static_cast<std::size_t>(b)] = static_cast<unsigned char>(bits >> (8 * b));
  }
}

std::vector<double> DecodeDoubles(const unsigned char* data, std::size_t bytes) {
  if (bytes % 8 != 0) throw CorruptError("corrupt float64 blob of " + std::to_string(bytes) + " bytes");
  std::vector<double> v(bytes / 8);
  for (std::size_t k = 0; k < v.size(); ++k) {
    std::uint64_t bits = 0;
    for (int b = 7; b >= 0; --b) bits = (bits << 8) | data[8 * k + static_cast<std::size_t>(b)];
    std::memcpy(&v[k], &bits, 8);
  }
  return v;
}

}  // namespace clearrig::db
