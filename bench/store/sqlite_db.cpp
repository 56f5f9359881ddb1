#include "bench/store/sqlite_db.h"

#include <sqlite3.h>

#include <sys/statvfs.h>

#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>

namespace mmrl::bench::sql {
namespace {

// "<file>: <what>: <SQLite's message>", with what to do for the failures a user can fix.
[[noreturn]] void Fail(sqlite3* db, std::string_view what) {
  if (!db) throw StoreError(std::string(what) + ": out of memory");
  const char* file = sqlite3_db_filename(db, "main");
  std::string message =
      std::string(file && *file ? file : "(in memory)") + ": " + std::string(what) + ": " + sqlite3_errmsg(db);
  // Extended result codes are on (Open): the switch is on the primary code. SQLite does not keep
  // the system's error of a failed write (sqlite3_system_errno reads errno later), so a failure to
  // write asks the file system whether it is read-only (remounted so after a disk error, say).
  const int code = sqlite3_errcode(db) & 0xff;
  struct statvfs fs {};
  const bool read_only_fs = (code == SQLITE_IOERR || code == SQLITE_READONLY || code == SQLITE_CANTOPEN) && file &&
                            *file && statvfs(file, &fs) == 0 && (fs.f_flag & ST_RDONLY) != 0;
  if (read_only_fs) {
    message +=
        " (the file system holding the store is read-only: make it writable, then run the same command again to "
        "resume)";
  } else {
    switch (code) {
      case SQLITE_FULL:
        message += " (the disk holding the store is full: free space, then run the same command again to resume)";
        break;
      case SQLITE_READONLY:
        message += " (the store or its folder is read-only for this user)";
        break;
      case SQLITE_BUSY:
        message += " (another process held the store's lock for more than 5 s)";
        break;
      case SQLITE_IOERR:
        message += " (the disk or file system failed a read or write)";
        break;
      default:
        break;
    }
  }
  throw StoreError(message);
}

// Fault injection for the crash tests: MMRL_FAULT_AT=K ends the process hard (_exit, no
// destructors, no flush, as a kill would) at the K-th write boundary of this process: just
// before and just after every commit (a transaction's, or a lone statement's autocommit).
// MMRL_FAULT_AT=count prints how many boundaries the process passed, at exit. Unset: one branch.
struct FaultPlan {
  long at = 0;  // 0: off
  bool count = false;
  long seen = 0;
  FaultPlan() {
    const char* v = std::getenv("MMRL_FAULT_AT");
    if (v == nullptr || *v == '\0') return;
    if (std::string(v) == "count") {
      count = true;
      std::atexit([] { std::fprintf(stderr, "mmrl: %ld write boundaries (MMRL_FAULT_AT)\n", Plan().seen); });
      return;
    }
    at = std::strtol(v, nullptr, 10);
  }
  static FaultPlan& Plan() {
    static FaultPlan plan;
    return plan;
  }
};

void WriteBoundary() {
  FaultPlan& plan = FaultPlan::Plan();
  if (plan.at == 0 && !plan.count) return;
  if (++plan.seen == plan.at) {
    std::fprintf(stderr, "mmrl: fault injected at write boundary %ld (MMRL_FAULT_AT)\n", plan.seen);
    std::_Exit(86);
  }
}

}  // namespace

// `path` as a file: URI, every byte but unreserved ones and '/' percent-encoded.
std::string FileUri(const std::string& path) {
  std::string out = "file:";
  for (const char c : path) {
    const auto u = static_cast<unsigned char>(c);
    if (std::isalnum(u) || c == '/' || c == '-' || c == '_' || c == '.' || c == '~') {
      out += c;
    } else {
      char buf[4];
      std::snprintf(buf, sizeof buf, "%%%02X", u);
      out += buf;
    }
  }
  return out;
}

Statement::Statement(sqlite3* db, std::string_view text) : db_(db) {
  if (sqlite3_prepare_v2(db_, text.data(), static_cast<int>(text.size()), &stmt_, nullptr) != SQLITE_OK) {
    Fail(db_, "cannot prepare '" + std::string(text.substr(0, 60)) + "'");
  }
}

Statement::~Statement() {
  if (in_use_ == nullptr) {
    sqlite3_finalize(stmt_);
    return;
  }
  sqlite3_reset(stmt_);
  sqlite3_clear_bindings(stmt_);
  *in_use_ = false;
}

Statement::Statement(Statement&& other) noexcept : db_(other.db_), stmt_(other.stmt_), in_use_(other.in_use_) {
  other.stmt_ = nullptr;
  other.in_use_ = nullptr;
}

Statement& Statement::BindInt(int i, std::int64_t v) {
  if (sqlite3_bind_int64(stmt_, i, v) != SQLITE_OK) Fail(db_, "bind");
  return *this;
}

Statement& Statement::BindNull(int i) {
  if (sqlite3_bind_null(stmt_, i) != SQLITE_OK) Fail(db_, "bind");
  return *this;
}

Statement& Statement::BindReal(int i, double v) {
  if (sqlite3_bind_double(stmt_, i, v) != SQLITE_OK) Fail(db_, "bind");
  return *this;
}

Statement& Statement::BindText(int i, std::string_view v) {
  if (sqlite3_bind_text(stmt_, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT) != SQLITE_OK)
    Fail(db_, "bind");
  return *this;
}

Statement& Statement::BindBlob(int i, std::string_view bytes) {
  // A zero-length blob, not NULL: an empty model is still a stored model.
  const int rc = bytes.empty()
                     ? sqlite3_bind_zeroblob(stmt_, i, 0)
                     : sqlite3_bind_blob(stmt_, i, bytes.data(), static_cast<int>(bytes.size()), SQLITE_TRANSIENT);
  if (rc != SQLITE_OK) Fail(db_, "bind");
  return *this;
}

bool Statement::Step() {
  const int rc = sqlite3_step(stmt_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  Fail(db_, "step");
}

void Statement::Run() {
  // A write outside a transaction commits on its own: a boundary before and after it.
  const bool lone_write = sqlite3_get_autocommit(db_) != 0 && sqlite3_stmt_readonly(stmt_) == 0;
  if (lone_write) WriteBoundary();
  while (Step()) {
  }
  Reset();
  if (lone_write) WriteBoundary();
}

void Statement::Reset() {
  sqlite3_reset(stmt_);
  sqlite3_clear_bindings(stmt_);
}

std::int64_t Statement::IntAt(int col) const { return sqlite3_column_int64(stmt_, col); }

double Statement::RealAt(int col) const {
  if (NullAt(col)) return std::numeric_limits<double>::quiet_NaN();
  return sqlite3_column_double(stmt_, col);
}

std::string Statement::TextAt(int col) const {
  const auto* p = reinterpret_cast<const char*>(sqlite3_column_text(stmt_, col));
  return p ? std::string(p, static_cast<std::size_t>(sqlite3_column_bytes(stmt_, col))) : std::string();
}

std::string Statement::BlobAt(int col) const {
  const auto* p = static_cast<const char*>(sqlite3_column_blob(stmt_, col));
  return p ? std::string(p, static_cast<std::size_t>(sqlite3_column_bytes(stmt_, col))) : std::string();
}

bool Statement::NullAt(int col) const { return sqlite3_column_type(stmt_, col) == SQLITE_NULL; }

bool Statement::TextTypeAt(int col) const { return sqlite3_column_type(stmt_, col) == SQLITE_TEXT; }

int Statement::ColumnCount() const { return sqlite3_column_count(stmt_); }

std::string Statement::ColumnName(int col) const {
  const char* name = sqlite3_column_name(stmt_, col);
  return name ? name : "";
}

int Statement::TypeAt(int col) const { return sqlite3_column_type(stmt_, col); }

std::string_view Statement::BytesAt(int col) const {
  const auto* p = static_cast<const char*>(sqlite3_column_blob(stmt_, col));
  return p ? std::string_view(p, static_cast<std::size_t>(sqlite3_column_bytes(stmt_, col))) : std::string_view();
}

Database::Database(const std::string& path, Mode mode) : path_(path) {
  // Every path goes in as a file: URI (ours, percent-encoded), so that ATTACH may name a file
  // read-only (`?mode=ro`) and no user path is ever parsed as a URI.
  const int flags = SQLITE_OPEN_URI | (mode == Mode::kReadOnly    ? SQLITE_OPEN_READONLY
                                       : mode == Mode::kImmutable ? SQLITE_OPEN_READONLY
                                       : mode == Mode::kReadWrite ? SQLITE_OPEN_READWRITE
                                                                  : SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
  const std::string name = FileUri(path) + (mode == Mode::kImmutable ? "?immutable=1" : "");
  if (sqlite3_open_v2(name.c_str(), &db_, flags, nullptr) != SQLITE_OK) {
    const std::string message = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    throw StoreError(path + ": cannot open: " + message);
  }
  sqlite3_extended_result_codes(db_, 1);
  sqlite3_busy_timeout(db_, 5000);
}

Database::~Database() {
  for (auto& [text, c] : cache_) sqlite3_finalize(c.stmt);
  sqlite3_close(db_);
}

Statement Database::Prepare(std::string_view text) {
  auto it = cache_.find(std::string(text));
  if (it == cache_.end()) {
    if (cache_.size() >= kCached) return Statement(db_, text);
    sqlite3_stmt* stmt = nullptr;
    if (sqlite3_prepare_v3(db_, text.data(), static_cast<int>(text.size()), SQLITE_PREPARE_PERSISTENT, &stmt,
                           nullptr) != SQLITE_OK) {
      sqlite3_finalize(stmt);
      return Statement(db_, text);  // fails again, with SQLite's message
    }
    it = cache_.emplace(std::string(text), Cached{stmt, false}).first;
  }
  if (it->second.in_use) return Statement(db_, text);  // the same text twice at once
  it->second.in_use = true;
  return Statement(db_, it->second.stmt, &it->second.in_use);
}

void Database::Exec(std::string_view text) {
  const std::string copy(text);
  if (sqlite3_exec(db_, copy.c_str(), nullptr, nullptr, nullptr) != SQLITE_OK) Fail(db_, "exec");
}

int Database::Changes() const { return sqlite3_changes(db_); }

void Database::BeginBatch() {
  if (InBatch()) return;
  Exec("BEGIN IMMEDIATE");
  batch_ = true;
}

void Database::CommitBatch() {
  if (!InBatch()) return;
  WriteBoundary();
  Exec("COMMIT");
  batch_ = false;
  ++commits_;
  WriteBoundary();
}

bool Database::InBatch() {
  if (batch_ && sqlite3_get_autocommit(db_) != 0) batch_ = false;  // rolled back by SQLite
  return batch_;
}

Transaction::Transaction(Database& db) : db_(db), savepoint_(db.InBatch()) {
  db_.Exec(savepoint_ ? "SAVEPOINT unit" : "BEGIN IMMEDIATE");
}

Transaction::~Transaction() {
  if (done_) return;
  try {
    db_.Exec(savepoint_ ? "ROLLBACK TO unit; RELEASE unit" : "ROLLBACK");
  } catch (const StoreError&) {
    // A failed statement may already have rolled the transaction back.
  }
}

void Transaction::Commit() {
  if (savepoint_) {  // durable when the batch commits
    db_.Exec("RELEASE unit");
    done_ = true;
    return;
  }
  WriteBoundary();
  db_.Exec("COMMIT");
  done_ = true;
  db_.Committed();
  WriteBoundary();
}

}  // namespace mmrl::bench::sql
