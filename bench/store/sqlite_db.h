// A small RAII wrapper over SQLite's C API: a connection, prepared statements with typed binds
// and column reads, and a transaction that rolls back unless committed. Errors throw StoreError
// with SQLite's message. Not thread-safe: one connection is used from one thread.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <unordered_map>

struct sqlite3;
struct sqlite3_stmt;

namespace mmrl::bench {

/// A results store that cannot be opened, is refused, or failed to read or write.
class StoreError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

namespace sql {

/// A prepared statement; binds are 1-based, columns 0-based (as in SQLite).
/// `path` as an SQLite file: URI (every byte but unreserved ones and '/' percent-encoded).
std::string FileUri(const std::string& path);

class Statement {
 public:
  Statement(sqlite3* db, std::string_view text);
  /// A statement from its connection's cache: reset and handed back (`*in_use` = false) when done.
  Statement(sqlite3* db, sqlite3_stmt* cached, bool* in_use) : db_(db), stmt_(cached), in_use_(in_use) {}
  ~Statement();
  Statement(Statement&& other) noexcept;
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  Statement& operator=(Statement&&) = delete;

  Statement& BindInt(int i, std::int64_t v);
  Statement& BindReal(int i, double v);  ///< NaN is stored as NULL (SQLite's rule); RealAt reads NULL as NaN
  Statement& BindText(int i, std::string_view v);
  Statement& BindBlob(int i, std::string_view bytes);
  Statement& BindNull(int i);
  /// Runs to the next row: true when there is one, false when done.
  bool Step();
  /// Runs a statement that returns no rows.
  void Run();
  /// Ready to bind and run again.
  void Reset();

  std::int64_t IntAt(int col) const;
  double RealAt(int col) const;
  std::string TextAt(int col) const;
  std::string BlobAt(int col) const;
  bool NullAt(int col) const;
  bool TextTypeAt(int col) const;  ///< the value is text (JSON strings such as "Infinity")
  /// The result's columns, their names, a value's SQLite type code (SQLITE_INTEGER .. SQLITE_NULL)
  /// and its bytes as stored (text or blob; valid until the next Step).
  int ColumnCount() const;
  std::string ColumnName(int col) const;
  int TypeAt(int col) const;
  std::string_view BytesAt(int col) const;

 private:
  sqlite3* db_;
  sqlite3_stmt* stmt_ = nullptr;
  bool* in_use_ = nullptr;  ///< cached: its slot in the connection's cache
};

/// An open connection.
class Database {
 public:
  /// Opens `path`: read-only, read-only on a file nothing else may change (SQLite's `immutable`:
  /// no locks, no -wal or -shm files created next to it), read-write, or read-write creating the
  /// file; StoreError on failure.
  enum class Mode { kReadOnly, kImmutable, kReadWrite, kCreate };
  Database(const std::string& path, Mode mode);
  ~Database();
  Database(const Database&) = delete;
  Database& operator=(const Database&) = delete;

  /// Runs one or more statements without results.
  void Exec(std::string_view text);
  /// A prepared statement, from the connection's cache when the same text was prepared before
  /// and is not in use (preparing is a quarter of a unit's write): at most kCached texts are kept.
  Statement Prepare(std::string_view text);
  /// Rows changed by the last INSERT, UPDATE or DELETE.
  int Changes() const;
  const std::string& Path() const { return path_; }

  /// Group commit: from BeginBatch to CommitBatch one transaction is open, and every Transaction
  /// in between is a savepoint inside it (atomic on its own, durable with the batch). A batch
  /// that SQLite rolled back (a failed statement can) is gone: InBatch is then false.
  void BeginBatch();
  void CommitBatch();
  bool InBatch();
  /// Transactions committed on this connection (each one an fsync of the write-ahead log).
  long Commits() const { return commits_; }
  void Committed() { ++commits_; }

 private:
  sqlite3* db_ = nullptr;
  std::string path_;
  bool batch_ = false;
  long commits_ = 0;
  struct Cached {
    sqlite3_stmt* stmt = nullptr;
    bool in_use = false;
  };
  static constexpr std::size_t kCached = 256;
  std::unordered_map<std::string, Cached> cache_;  // node-based: a slot's address is stable
};

/// BEGIN IMMEDIATE on construction (a SAVEPOINT inside an open batch); ROLLBACK (to the
/// savepoint) on destruction unless Commit() ran.
class Transaction {
 public:
  explicit Transaction(Database& db);
  ~Transaction();
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;
  void Commit();

 private:
  Database& db_;
  bool done_ = false, savepoint_ = false;
};

}  // namespace sql
}  // namespace mmrl::bench
