#pragma once
// Thin RAII layer over the SQLite C API: a connection with a prepared-statement cache, a
// statement wrapper with typed bind/column helpers, a transaction guard, and the little-endian
// float64 blob encoding the schema uses for parameter vectors. Internal to db/.

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

struct sqlite3;
struct sqlite3_stmt;
struct sqlite3_blob;

namespace clearrig::db {

/// Any SQLite failure; the message names the database file and the SQLite error text.
class DbError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The file is damaged (SQLite reports it corrupt or not a database: a truncated copy, flipped
/// bits in its structure). Found on open by a quick check before anything is written, or by
/// any later statement. The message names the file and what SQLite found. Nothing is written
/// to a damaged file by this layer.
class CorruptError : public DbError {
 public:
  using DbError::DbError;
};

/// The file's schema is newer than this build understands, or the file is not a ClearRig
/// database. The message names the file and both versions.
class SchemaError : public DbError {
 public:
  using DbError::DbError;
};

/// A prepared statement. Owned by the Connection's cache; Reset() happens on each Use().
class Statement {
 public:
  Statement(sqlite3* db, const std::string& sql, const std::string& path);
  ~Statement();
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  /// Binds a 64-bit integer to 1-based parameter i.
  Statement& Bind(int i, std::int64_t v);
  /// Binds an int (promoted to 64 bit).
  Statement& Bind(int i, int v) { return Bind(i, static_cast<std::int64_t>(v)); }
  /// Binds a double; NaN is bound as NULL.
  Statement& Bind(int i, double v);
  /// Binds text (copied by SQLite).
  Statement& Bind(int i, const std::string& v);
  /// Binds a blob that must stay alive until the next Step() returns.
  Statement& BindBlobStatic(int i, const void* data, std::size_t bytes);
  /// Binds NULL.
  Statement& BindNull(int i);

  /// Steps once; returns true when a row is available, false when done. Throws DbError.
  bool Step();
  /// Steps a statement that returns no rows; throws DbError.
  void Run() { while (Step()) {} }
  /// Resets the statement and clears its bindings.
  void Reset();

  /// Column i as integer (0 for NULL).
  std::int64_t Int(int i) const;
  /// Column i as double (NaN for NULL).
  double Real(int i) const;
  /// Column i as text ("" for NULL).
  std::string Text(int i) const;
  /// Column i as a vector of float64 (empty for NULL).
  std::vector<double> Doubles(int i) const;
  /// Column i raw blob bytes.
  std::vector<unsigned char> Bytes(int i) const;
  /// Column i as text without a copy ("" for NULL); valid until the next Step() or Reset().
  std::string_view TextView(int i) const;
  /// Column i blob without a copy: its bytes (nullptr for NULL or empty), size in *bytes; valid
  /// until the next Step() or Reset().
  const unsigned char* Blob(int i, std::size_t* bytes) const;
  /// True when column i is NULL.
  bool IsNull(int i) const;

 private:
  void Check(int rc, const char* what);
  sqlite3* db_;
  sqlite3_stmt* stmt_ = nullptr;
  std::string path_;
};

/// One SQLite connection with a statement cache. Not thread-safe: callers serialize.
class Connection {
 public:
  /// Opens `path` (a file path, ":memory:" or a file: URI). read_only opens without write
  /// access and never creates the file. Throws DbError naming the path.
  Connection(const std::string& path, bool read_only);
  ~Connection();
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;

  /// Runs one or more SQL statements with no parameters (DDL, PRAGMA, BEGIN/COMMIT).
  void Exec(const std::string& sql);
  /// The cached prepared statement for `sql`, reset and ready to bind.
  Statement& Use(const std::string& sql);
  /// PRAGMA user_version.
  int UserVersion();
  /// Rowid of the last insert on this connection.
  std::int64_t LastInsertId() const;
  /// The path given at open.
  const std::string& path() const { return path_; }
  /// The raw handle (for sqlite3_* calls the wrapper does not cover).
  sqlite3* raw() const { return db_; }

 private:
  sqlite3* db_ = nullptr;
  std::string path_;
  std::unordered_map<std::string, std::unique_ptr<Statement>> cache_;
};

/// Incremental reads of one blob column (sqlite3_blob_*): reads a byte range of the value in
/// row `rowid` without loading the rest of it. Valid inside the caller's transaction.
class BlobReader {
 public:
  /// Prepares reads of table.column; no row is opened yet.
  BlobReader(Connection& c, std::string table, std::string column);
  ~BlobReader();
  BlobReader(const BlobReader&) = delete;
  BlobReader& operator=(const BlobReader&) = delete;
  /// Points the reader at `rowid`; returns the blob size in bytes. Throws DbError.
  std::size_t Open(std::int64_t rowid);
  /// Reads `bytes` bytes at `offset` of the open blob into out. Throws DbError.
  void Read(void* out, std::size_t bytes, std::size_t offset);

 private:
  Connection& c_;
  std::string table_, column_;
  sqlite3_blob* blob_ = nullptr;
};

/// BEGIN IMMEDIATE on construction, ROLLBACK on destruction unless Commit() was called.
class WriteTransaction {
 public:
  explicit WriteTransaction(Connection& c);
  ~WriteTransaction();
  WriteTransaction(const WriteTransaction&) = delete;
  WriteTransaction& operator=(const WriteTransaction&) = delete;
  /// COMMIT; throws DbError.
  void Commit();

 private:
  Connection& c_;
  bool done_ = false;
};

/// BEGIN (deferred: a read snapshot from the first SELECT) ... COMMIT on destruction.
class ReadTransaction {
 public:
  explicit ReadTransaction(Connection& c);
  ~ReadTransaction();
  ReadTransaction(const ReadTransaction&) = delete;
  ReadTransaction& operator=(const ReadTransaction&) = delete;

 private:
  Connection& c_;
};

/// Appends v as little-endian IEEE-754 float64 to out.
void AppendDoubles(const std::vector<double>& v, std::vector<unsigned char>& out);
/// Decodes little-endian float64 values; throws DbError if bytes is not a multiple of 8.
std::vector<double> DecodeDoubles(const unsigned char* data, std::size_t bytes);

}  // namespace clearrig::db
