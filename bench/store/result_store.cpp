// Opening a store: the schema, the checks that refuse a foreign or damaged file before anything
// writes to it, and the identity check that resumes a run or says what changed.
//
// The schema (version 1). Every results table is keyed by (run, point, learn_seed[, agent]),
// where run is runs.id, point a sweep point's index and agent an agent's name. 64-bit seeds and
// counts are stored as the signed integer with the same bits (numpy: `.astype('uint64')`); the
// config hash as 16 hex digits, as reports print it. NaN reals are NULL (SQLite's rule).
//   meta(key, value)            format = 'mmrl-results', schema_version = '6'
//   runs                        one row per run: its identity, started/ended (UTC ISO 8601), and
//                               (version 3) the ranks and threads per rank that last ran it
//   points                      a sweep point: id, overrides (JSON list of "key=value"), and the
//                               report's set-up (threads, field, behaviours, modules, figure, timings)
//   contrasts                   the contrasts declared for a point's report, in order
//   learn_seeds                 transitions explored / held out, cross_logloss (JSON matrix), timings
//   plans                       one row per module planned on a learn seed
//   agents                      an agent's place in the report, description, group, paper rate, seconds, gated
//   models                      serialised models by key (bytes the caller made)
//   trials                      one row per trial, UNIQUE(run, point, learn_seed, agent, trial_index)
//   diagnostics, latencies      an agent's gate diagnostics (confusion as a JSON matrix) and its
//                               times from a switch to the right module, one row each
//   traces                      per-step traces of chosen trials (gates as a JSON list)
//   stops                       (version 2) where a unit with an adaptive budget ended: baseline,
//                               alpha, block, trials run, e-value, discordant pairs, decided
//   run_info                    (version 3) a run's provenance by key: ranks, threads per rank,
//                               its job-array shard ("i/N") or the shards merged into it
//   units                       (version 3) every unit of work as it ran: kind, learning seed,
//                               key, first point, agent, seconds, trials, the rank that ran it
//   trial_sums                  (version 4) per (run, point, learn_seed, agent): its trial rows'
//                               count and checksum, written in the transactions of the rows;
//                               ReadTrials refuses a unit whose rows no longer match (trial_sums.h)
//   self_assignments            (version 5) what self module assignment found on a learn seed: modules
//                               created, behaviours, transitions, overall purity, ARI, proposals,
//                               hard-EM passes, the true labels' score and evidence gains, seconds, and per module
//                               (JSON lists) transitions, majority behaviour, purity; the growth path's scores (its
//                               modules' plans are not kept)
//   row_sums                    (version 6) per (run, table, point, learn_seed): the count and checksum
//                               of the rows of every other table (runs, points, ..., models),
//                               rewritten in each write's transaction and verified on reading
//                               (table_sums.h)
// A version-1 to -3 store (no stops table: it holds no adaptive runs; no run_info or units: nothing
// recorded them; no trial_sums: its rows are not verified) is read as it is; it is upgraded to
// version 6, by adding the tables (trial_sums and row_sums computed from the rows stored), in the transaction
// in which Open accepts a run to write (after the identity check, so a refused file is left
// untouched).
#include "bench/store/result_store.h"

#include <sys/stat.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include "bench/store/store_json.h"
#include "bench/store/store_tables.h"
#include "bench/store/table_sums.h"
#include "bench/store/trial_sums.h"

namespace mmrl::bench {
namespace {

constexpr const char* kFormat = "mmrl-results";
constexpr int kSchemaVersion = 6;

constexpr const char* kSchema = R"sql(
CREATE TABLE meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE runs (id INTEGER PRIMARY KEY, name TEXT NOT NULL UNIQUE, config_path TEXT NOT NULL,
  config_dump TEXT NOT NULL, config_hash TEXT NOT NULL, sweep_text TEXT NOT NULL, revision TEXT NOT NULL,
  base_seed INTEGER NOT NULL, started TEXT NOT NULL, ended TEXT);
CREATE TABLE points (run INTEGER NOT NULL, point_index INTEGER NOT NULL, point_id TEXT NOT NULL,
  overrides TEXT NOT NULL, threads INTEGER, field_width REAL, field_length REAL, control_period REAL,
  behaviours TEXT, modules TEXT, module_of_behaviour TEXT, figure_agent TEXT, figure_trial INTEGER,
  explore_seconds REAL, plan_seconds REAL, eval_seconds REAL, total_seconds REAL,
  PRIMARY KEY (run, point_index), UNIQUE (run, point_id));
CREATE TABLE models (run INTEGER NOT NULL, point INTEGER NOT NULL, learn_seed INTEGER NOT NULL,
  key TEXT NOT NULL, blob BLOB NOT NULL, PRIMARY KEY (run, point, learn_seed, key));
)sql";

// Added by schema version 3 (upgrading an older store adds them, empty).
constexpr const char* kVersion3Tables = R"sql(
CREATE TABLE IF NOT EXISTS run_info (run INTEGER NOT NULL, key TEXT NOT NULL, value TEXT NOT NULL, PRIMARY KEY (run, key));
)sql";

// Added by schema version 4: each agent's trial rows, counted and summed (see VerifyTrials).
constexpr const char* kVersion4Tables = R"sql(
CREATE TABLE IF NOT EXISTS trial_sums (run INTEGER NOT NULL, point INTEGER NOT NULL, learn_seed INTEGER NOT NULL,
  agent TEXT NOT NULL, trials INTEGER NOT NULL, checksum TEXT NOT NULL, PRIMARY KEY (run, point, learn_seed, agent));
)sql";

std::string HashHex(std::uint64_t h) {
  char buf[20];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::string UtcNow() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

// Refuses, before SQLite opens it, a file that is not an SQLite database at all (an empty file
// after waiting for it, when `wait`).
void CheckHeader(const std::string& path, bool wait = true) {
  struct stat st {};
  if (stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) {
    throw StoreError(path + ": a folder, not a results store file (give a file, e.g. " + path + "/results.db)");
  }
  // An empty file may be a store another process is creating this moment (two sweeps started
  // together): SQLite writes its header with the first commit, within milliseconds. Wait for it
  // a little; a file that stays empty is not a store (Open makes it one: EmptySqliteFile).
  for (int i = 0; wait && i < 50 && stat(path.c_str(), &st) == 0 && st.st_size == 0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(40));
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw StoreError(path + ": cannot read");
  char header[16] = {};
  in.read(header, sizeof header);
  if (in.gcount() != 16 || std::string(header, 16) != std::string("SQLite format 3\0", 16)) {
    throw StoreError(path + ": not an mmrl results store (not an SQLite database); left untouched");
  }
}

// Refuses, on a read-only connection, an SQLite file that is damaged or not ours. Without a -wal
// file next to it (no writer was interrupted), the file is opened immutable so that not even an
// empty -wal or -shm appears beside a file we refuse; with one, a plain read-only connection reads
// the committed transactions in it too.
void CheckStore(const std::string& path) {
  struct stat st {};
  const bool wal = stat((path + "-wal").c_str(), &st) == 0;
  try {
    sql::Database db(path, wal ? sql::Database::Mode::kReadOnly : sql::Database::Mode::kImmutable);
    auto check = db.Prepare("PRAGMA quick_check");
    std::string problems;
    while (check.Step()) {
      const std::string line = check.TextAt(0);
      if (line != "ok") problems += (problems.empty() ? "" : "; ") + line;
    }
    if (!problems.empty()) throw StoreError("quick_check: " + problems);
    auto tables = db.Prepare("SELECT count(*) FROM sqlite_schema WHERE type = 'table' AND name = 'meta'");
    tables.Step();
    if (tables.IntAt(0) == 0) throw StoreError("not an mmrl results store (no meta table)");
    auto meta = db.Prepare("SELECT key, value FROM meta WHERE key IN ('format', 'schema_version')");
    std::map<std::string, std::string> values;
    while (meta.Step()) values[meta.TextAt(0)] = meta.TextAt(1);
    if (values["format"] != kFormat)
      throw StoreError("not an mmrl results store (meta has no format = 'mmrl-results')");
    const std::string& v = values["schema_version"];
    if (v != std::to_string(kSchemaVersion) && v != "1" && v != "2" && v != "3" && v != "4" && v != "5") {
      throw StoreError("schema version '" + values["schema_version"] + "', this binary reads versions 1 to " +
                       std::to_string(kSchemaVersion));
    }
  } catch (const StoreError& e) {
    throw StoreError(path + ": refused: " + e.what() + "; left untouched");
  }
}

// An SQLite file without a single table, or a file of 0 bytes that stays so for 2 s: a store whose
// creation was interrupted (a crash, or a file system turning read-only, before SQLite's first
// write or between the header and the schema's commit). There is nothing in it to damage, so
// opening it to write creates the schema, as for a new file. (A 0-byte file that gets its header
// while waited for is another process creating the store: the schema's transaction then waits for
// it and finds its tables.)
bool EmptySqliteFile(const std::string& path) {
  try {
    CheckHeader(path);
  } catch (const StoreError&) {
    struct stat st {};
    return stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode) && st.st_size == 0;
  }
  try {
    struct stat st {};  // immutable unless a -wal is there, so nothing appears beside a file refused later
    const bool wal = stat((path + "-wal").c_str(), &st) == 0;
    sql::Database db(path, wal ? sql::Database::Mode::kReadOnly : sql::Database::Mode::kImmutable);
    auto n = db.Prepare("SELECT count(*) FROM sqlite_schema");
    n.Step();
    return n.IntAt(0) == 0;
  } catch (const StoreError&) {
    return false;
  }
}

std::unique_ptr<sql::Database> OpenForWriting(const std::string& path, bool create, bool set_journal = true) {
  auto db =
      std::make_unique<sql::Database>(path, create ? sql::Database::Mode::kCreate : sql::Database::Mode::kReadWrite);
  // Setting WAL rewrites the header of a store kept in rollback mode: only when writing to it.
  if (set_journal) db->Exec("PRAGMA journal_mode = WAL;");
  db->Exec("PRAGMA synchronous = FULL;");
  if (create) {
    sql::Transaction t(*db);  // waits for another process creating the same store at the same moment
    auto made = db->Prepare("SELECT count(*) FROM sqlite_schema WHERE type = 'table' AND name = 'meta'");
    made.Step();
    if (made.IntAt(0) != 0) return db;  // it did: the caller checks the store it made
    db->Exec(kSchema);
    db->Exec(kVersion3Tables);
    db->Exec(kVersion4Tables);
    db->Exec(sums::kCreateSql);
    tables::CreateOrUpgrade(*db, kSchemaVersion);  // the tables of result records (store_tables.h)
    auto meta = db->Prepare("INSERT INTO meta (key, value) VALUES (?1, ?2)");
    meta.BindText(1, "format").BindText(2, kFormat).Run();
    meta.BindText(1, "schema_version").BindText(2, std::to_string(kSchemaVersion)).Run();
    t.Commit();
  }
  return db;
}

// Whether `path` sits on a file system mounted read-only (or one cannot tell: false).
bool OnReadOnlyFileSystem(const std::string& path) {
  struct statvfs fs {};
  return statvfs(path.c_str(), &fs) == 0 && (fs.f_flag & ST_RDONLY) != 0;
}

// The folder a store file is in ("." for a bare name).
std::string FolderOf(const std::string& path) {
  const std::size_t slash = path.rfind('/');
  return slash == std::string::npos ? "." : slash == 0 ? "/" : path.substr(0, slash);
}

bool HasTable(sql::Database& db, const char* name) {
  auto s = db.Prepare("SELECT count(*) FROM sqlite_schema WHERE type = 'table' AND name = ?1");
  s.BindText(1, name);
  s.Step();
  return s.IntAt(0) != 0;
}

// Inside the caller's transaction, once it has decided to write: versions 2 to 4 add tables (and
// version 3 two columns). Version 4's checksums of the trials already stored are computed from
// them here: they vouch for the rows from the upgrade on, not before.
void UpgradeSchema(sql::Database& db) {
  if (!HasTable(db, "trial_sums")) {
    db.Exec(kVersion4Tables);
    WriteAllTrialSums(db);
  }
  db.Exec(kVersion3Tables);
  // Stops (2), units (3), self_assignments (5), and the columns a record gained since.
  bool added = tables::CreateOrUpgrade(db, kSchemaVersion);
  // Version 3 also gives every run its scale: the MPI ranks and threads per rank that ran it last.
  auto has = db.Prepare("SELECT count(*) FROM pragma_table_info('runs') WHERE name = 'ranks'");
  has.Step();
  if (has.IntAt(0) == 0) {
    db.Exec("ALTER TABLE runs ADD COLUMN ranks INTEGER; ALTER TABLE runs ADD COLUMN threads_per_rank INTEGER;");
    added = true;
  }
  // Version 6: the sums of every other table, from the rows stored (they vouch for them from now
  // on). A column added since enters every row's sum: the sums are made again from the rows.
  if (!HasTable(db, "row_sums")) {
    db.Exec(sums::kCreateSql);
    sums::ResumAll(db, -1);
  } else if (added) {
    sums::ResumAll(db, -1);
  }
  db.Exec("UPDATE meta SET value = '" + std::to_string(kSchemaVersion) + "' WHERE key = 'schema_version'");
}

RunIdentity IdentityAt(sql::Statement& s) {
  RunIdentity id;
  id.name = s.TextAt(1);
  id.config_path = s.TextAt(2);
  id.config_dump = s.TextAt(3);
  id.config_hash = ParseHex(s.TextAt(4), "run '" + id.name + "': config_hash");
  id.sweep_text = s.TextAt(5);
  id.revision = s.TextAt(6);
  id.base_seed = static_cast<std::uint64_t>(s.IntAt(7));
  return id;
}

constexpr const char* kSelectRun =
    "SELECT id, name, config_path, config_dump, config_hash, sweep_text, revision, base_seed FROM runs";

// Everything that keeps `requested` from resuming `stored`, one line each; "" when it may.
std::map<std::string, std::string> DumpLines(const std::string& dump);

// `requested` without its lines for keys `stored` lacks whose value is the default's: the dump the
// stored run would have had, if the run asks for nothing new.
std::string WithoutNewDefaults(const std::string& stored, const std::string& requested, const std::string& defaults) {
  const auto old_keys = DumpLines(stored), def = DumpLines(defaults);
  std::istringstream in(requested);
  std::string out;
  for (std::string line; std::getline(in, line);) {
    const std::size_t colon = line.find(": ");
    const std::string key = colon == std::string::npos ? line : line.substr(0, colon);
    const auto d = def.find(key);
    if (!old_keys.count(key) && d != def.end() && colon != std::string::npos && d->second == line.substr(colon + 2))
      continue;
    out += line + "\n";
  }
  return out;
}

// `dump` with each retired setting's line replaced by the line of today that means the same, in
// key order as a dump of today would have it.
std::string WithRetiredReplaced(const std::string& dump, std::span<const RetiredSetting> retired) {
  std::vector<std::string> lines;
  bool replaced = false;
  std::istringstream in(dump);
  for (std::string line; std::getline(in, line);) {
    for (const RetiredSetting& r : retired) {
      if (line == r.line) {
        line = r.replacement;
        replaced = true;
      }
    }
    lines.push_back(line);
  }
  if (!replaced) return dump;
  const auto key = [](const std::string& line) { return line.substr(0, line.find(": ")); };
  std::stable_sort(lines.begin(), lines.end(), [&](const auto& a, const auto& b) { return key(a) < key(b); });
  std::string out;
  for (const auto& line : lines) out += line + "\n";
  return out;
}

std::string IdentityDifferences(const RunIdentity& stored, const RunIdentity& requested, const StoreOptions& options) {
  std::string out;
  const std::string stored_dump = WithRetiredReplaced(stored.config_dump, options.retired);
  const std::string keys = DiffConfigDumps(stored_dump, requested.config_dump, options.default_dump);
  // Settings added since, at their defaults, and retired ones read as their replacements, and
  // nothing else: byte for byte the stored dump once they are left out (otherwise the hash check
  // below still applies).
  const bool only_new_defaults =
      keys.empty() && (!options.default_dump.empty() || stored_dump != stored.config_dump) &&
      WithoutNewDefaults(stored_dump, requested.config_dump, options.default_dump) == stored_dump;
  if (!keys.empty()) out += "config keys differ (stored -> requested):\n" + keys;
  if (keys.empty() && !only_new_defaults && stored.config_hash != requested.config_hash) {
    out += "config hash " + HashHex(stored.config_hash) + " -> " + HashHex(requested.config_hash) + "\n";
  }
  if (stored.sweep_text != requested.sweep_text) {
    out += "sweep '" + stored.sweep_text + "' -> '" + requested.sweep_text + "'\n";
  }
  if (stored.base_seed != requested.base_seed) {
    out += "base seed " + std::to_string(stored.base_seed) + " -> " + std::to_string(requested.base_seed) + "\n";
  }
  if (stored.revision != requested.revision && !options.allow_revision_change) {
    out += "revision " + stored.revision + " -> " + requested.revision + " (allow_revision_change to resume anyway)\n";
  }
  return out;
}

std::map<std::string, std::string> DumpLines(const std::string& dump) {
  std::map<std::string, std::string> out;
  std::istringstream in(dump);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    const std::size_t colon = line.find(": ");
    if (colon == std::string::npos) {
      out[line] = "";
    } else {
      out[line.substr(0, colon)] = line.substr(colon + 2);
    }
  }
  return out;
}

}  // namespace

std::string DiffConfigDumps(const std::string& stored, const std::string& requested, const std::string& defaults) {
  const auto a = DumpLines(stored), b = DumpLines(requested), d = DumpLines(defaults);
  std::string out;
  for (const auto& [key, value] : a) {
    const auto it = b.find(key);
    if (it == b.end()) {
      out += key + ": " + value + " -> (absent)\n";
    } else if (it->second != value) {
      out += key + ": " + value + " -> " + it->second + "\n";
    }
  }
  for (const auto& [key, value] : b) {
    if (a.count(key)) continue;
    const auto def = d.find(key);
    if (def != d.end() && def->second == value) continue;  // added since, at the default that keeps the old behaviour
    out += key + ": (absent) -> " + value + "\n";
  }
  return out;
}

ResultStore::ResultStore(std::unique_ptr<sql::Database> db, std::int64_t run, RunIdentity identity, bool resumed)
    : db_(std::move(db)),
      run_(run),
      identity_(std::move(identity)),
      resumed_(resumed),
      has_stops_(HasTable(*db_, "stops")),
      has_sums_(HasTable(*db_, "trial_sums")),
      has_self_(HasTable(*db_, "self_assignments")) {}

ResultStore::ResultStore(ResultStore&&) noexcept = default;
ResultStore::~ResultStore() = default;

ResultStore ResultStore::Open(const std::string& path, const RunIdentity& identity, const StoreOptions& options) {
  if (identity.name.empty()) throw std::invalid_argument("ResultStore::Open: identity.name must not be empty");
  struct stat st {};
  const bool exists = stat(path.c_str(), &st) == 0 && !EmptySqliteFile(path);
  if (exists) {  // Verify, but an empty file was already waited for
    CheckHeader(path, /*wait=*/false);
    CheckStore(path);
  }
  if (!exists && OnReadOnlyFileSystem(FolderOf(path))) {
    throw StoreError(path + ": cannot create the store: the file system holding " + FolderOf(path) +
                     " is mounted read-only; give a store on a writable one (--db)");
  }
  auto db = OpenForWriting(path, !exists);
  sql::Transaction t(*db);
  auto find = db->Prepare(std::string(kSelectRun) + " WHERE name = ?1");
  find.BindText(1, identity.name);
  if (find.Step()) {
    const RunIdentity stored = IdentityAt(find);
    const std::string why = IdentityDifferences(stored, identity, options);
    if (!why.empty()) throw StoreError(path + ": cannot resume run '" + identity.name + "':\n" + why);
    const std::int64_t run = find.IntAt(0);
    sums::Verify(*db, run, /*blobs=*/false);  // before anything is written on top of what is stored
    UpgradeSchema(*db);
    t.Commit();
    return ResultStore(std::move(db), run, stored, true);
  }
  UpgradeSchema(*db);
  auto insert = db->Prepare(
      "INSERT INTO runs (name, config_path, config_dump, config_hash, sweep_text, revision, base_seed, started) "
      "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8)");
  insert.BindText(1, identity.name).BindText(2, identity.config_path).BindText(3, identity.config_dump);
  insert.BindText(4, HashHex(identity.config_hash)).BindText(5, identity.sweep_text).BindText(6, identity.revision);
  insert.BindInt(7, static_cast<std::int64_t>(identity.base_seed)).BindText(8, UtcNow()).Run();
  auto id = db->Prepare("SELECT last_insert_rowid()");
  id.Step();
  const std::int64_t run = id.IntAt(0);
  sums::Resum(*db, run, "runs");
  t.Commit();
  return ResultStore(std::move(db), run, identity, false);
}

ResultStore ResultStore::OpenExisting(const std::string& path, const std::string& name) {
  Verify(path);
  // To read, nothing in the file changes. A store this user cannot write (a read-only mount, a
  // file or folder without write permission) is read as it lies: immutable without a -wal.
  const bool writable =
      access(path.c_str(), W_OK) == 0 && access(FolderOf(path).c_str(), W_OK) == 0 && !OnReadOnlyFileSystem(path);
  struct stat wal {};
  auto db = writable ? OpenForWriting(path, false, /*set_journal=*/false)
                     : std::make_unique<sql::Database>(path, stat((path + "-wal").c_str(), &wal) == 0
                                                                 ? sql::Database::Mode::kReadOnly
                                                                 : sql::Database::Mode::kImmutable);
  auto find = db->Prepare(std::string(kSelectRun) + (name.empty() ? " ORDER BY id" : " WHERE name = ?1"));
  if (!name.empty()) find.BindText(1, name);
  if (!find.Step()) throw StoreError(path + ": no run" + (name.empty() ? "" : " named '" + name + "'"));
  const std::int64_t run = find.IntAt(0);
  RunIdentity identity = IdentityAt(find);
  if (name.empty() && find.Step()) {
    throw StoreError(path + ": holds several runs; name one (mmrl export lists them)");
  }
  sums::Verify(*db, run, /*blobs=*/false);  // models are verified where they are read
  return ResultStore(std::move(db), run, std::move(identity), true);
}

void ResultStore::Verify(const std::string& path) {
  CheckHeader(path);
  CheckStore(path);
}

std::vector<std::string> ResultStore::RunNames(const std::string& path) {
  Verify(path);
  sql::Database db(path, sql::Database::Mode::kReadOnly);
  auto s = db.Prepare("SELECT name FROM runs ORDER BY id");
  std::vector<std::string> out;
  while (s.Step()) out.push_back(s.TextAt(0));
  return out;
}

std::optional<bool> ResultStore::RunEnded(const std::string& path, const std::string& name) {
  Verify(path);
  sql::Database db(path, sql::Database::Mode::kReadOnly);
  auto s = db.Prepare("SELECT ended IS NOT NULL FROM runs WHERE name = ?1");
  s.BindText(1, name);
  if (!s.Step()) return std::nullopt;
  return s.IntAt(0) != 0;
}

bool ResultStore::Ended() const {
  auto s = db_->Prepare("SELECT ended IS NOT NULL FROM runs WHERE id = ?1");
  s.BindInt(1, run_);
  return s.Step() && s.IntAt(0) != 0;
}

const std::string& ResultStore::Path() const { return db_->Path(); }

void ResultStore::WriteScale(int ranks, int threads_per_rank) {
  sql::Transaction t(*db_);
  auto s = db_->Prepare("UPDATE runs SET ranks = ?1, threads_per_rank = ?2 WHERE id = ?3");
  s.BindInt(1, ranks).BindInt(2, threads_per_rank).BindInt(3, run_).Run();
  auto info = db_->Prepare("INSERT OR REPLACE INTO run_info (run, key, value) VALUES (?1, ?2, ?3)");
  info.BindInt(1, run_).BindText(2, "ranks").BindText(3, std::to_string(ranks)).Run();
  info.BindInt(1, run_).BindText(2, "threads_per_rank").BindText(3, std::to_string(threads_per_rank)).Run();
  sums::Resum(*db_, run_, "runs");
  sums::Resum(*db_, run_, "run_info");
  t.Commit();
}

void ResultStore::WriteRunInfo(const std::string& key, const std::string& value) {
  sql::Transaction t(*db_);
  auto s = db_->Prepare("INSERT OR REPLACE INTO run_info (run, key, value) VALUES (?1, ?2, ?3)");
  s.BindInt(1, run_).BindText(2, key).BindText(3, value).Run();
  sums::Resum(*db_, run_, "run_info");
  t.Commit();
}

std::map<std::string, std::string> ResultStore::ReadRunInfo() const {
  std::map<std::string, std::string> out;
  if (!HasTable(*db_, "run_info")) return out;  // an older store, read as it is
  auto s = db_->Prepare("SELECT key, value FROM run_info WHERE run = ?1");
  s.BindInt(1, run_);
  while (s.Step()) out[s.TextAt(0)] = s.TextAt(1);
  return out;
}

void ResultStore::WriteUnit(const UnitRow& u) {
  const auto& units = tables::Units();
  sql::Transaction t(*db_);
  // A unit run again (a resumed sweep) replaces its row, which may have named another point.
  auto before = db_->Prepare("SELECT point, learn_seed FROM units WHERE run = ?1 AND unit = ?2");
  before.BindInt(1, run_).BindText(2, u.unit);
  const bool replaced = before.Step();
  const int old_point = replaced ? static_cast<int>(before.IntAt(0)) : 0;
  const int old_seed = replaced ? static_cast<int>(before.IntAt(1)) : 0;
  auto s = db_->Prepare(units.InsertSql({"run"}, true));
  s.BindInt(1, run_);
  units.Bind(s, 2, u);
  s.Run();
  sums::Resum(*db_, run_, "units", u.point, u.learn_seed);
  if (replaced && (old_point != u.point || old_seed != u.learn_seed))
    sums::Resum(*db_, run_, "units", old_point, old_seed);
  t.Commit();
}

std::vector<UnitRow> ResultStore::ReadUnits() const {
  std::vector<UnitRow> out;
  if (!HasTable(*db_, "units")) return out;
  const auto& units = tables::Units();
  auto s = db_->Prepare("SELECT " + units.SelectList(*db_) + " FROM units WHERE run = ?1 ORDER BY rowid");
  s.BindInt(1, run_);
  while (s.Step()) units.Read(s, 0, out.emplace_back());
  return out;
}

void ResultStore::CopyRunFrom(const std::string& path, std::int64_t run) {
  // Read-only; immutable (no -wal or -shm made beside it) when no writer left a -wal behind.
  struct stat st {};
  const bool wal = stat((path + "-wal").c_str(), &st) == 0;
  auto attach = db_->Prepare("ATTACH DATABASE ?1 AS shard");
  attach.BindText(1, sql::FileUri(path) + (wal ? "?mode=ro" : "?immutable=1")).Run();
  try {
    sql::Transaction t(*db_);
    auto clash = db_->Prepare(
        "SELECT s.point, s.learn_seed, s.key FROM shard.models s JOIN main.models m ON m.run = ?1 AND m.point = "
        "s.point "
        "AND m.learn_seed = s.learn_seed AND m.key = s.key WHERE s.run = ?2 AND m.blob != s.blob LIMIT 1");
    clash.BindInt(1, run_).BindInt(2, run);
    if (clash.Step()) {
      throw StoreError(path + ": model '" + clash.TextAt(2) + "' of learning seed " + std::to_string(clash.IntAt(1)) +
                       " differs from the one stored in " + db_->Path() + "; nothing merged");
    }
    for (const char* table :
         {"points", "contrasts", "learn_seeds", "plans", "agents", "models", "trials", "diagnostics", "latencies",
          "traces", "stops", "units", "trial_sums", "self_assignments"}) {
      auto exists = db_->Prepare("SELECT count(*) FROM shard.sqlite_schema WHERE type = 'table' AND name = ?1");
      exists.BindText(1, table);
      exists.Step();
      if (exists.IntAt(0) == 0) continue;  // an older shard store without it
      auto columns = db_->Prepare(std::string("SELECT name FROM pragma_table_info('") + table + "', 'shard')");
      std::string names, values;
      while (columns.Step()) {
        const std::string c = columns.TextAt(0);
        names += (names.empty() ? "" : ", ") + c;
        values += (values.empty() ? "" : ", ") + (c == "run" ? std::string("?1") : c);
      }
      auto copy = db_->Prepare(std::string("INSERT OR IGNORE INTO main.") + table + " (" + names + ") SELECT " +
                               values + " FROM shard." + table + " WHERE run = ?2");
      copy.BindInt(1, run_).BindInt(2, run).Run();
    }
    WriteMissingTrialSums(*db_, run_);  // a shard written before version 4 has rows but no sums
    sums::ResumAll(*db_, run_);         // the shards were verified before they were copied
    t.Commit();
  } catch (...) {
    db_->Exec("DETACH DATABASE shard");
    throw;
  }
  db_->Exec("DETACH DATABASE shard");
}

void ResultStore::BeginBatch() { db_->BeginBatch(); }
void ResultStore::CommitBatch() { db_->CommitBatch(); }
bool ResultStore::InBatch() const { return db_->InBatch(); }
long ResultStore::Commits() const { return db_->Commits(); }

void ResultStore::MarkEnded() {
  db_->CommitBatch();  // the run's last units first
  sql::Transaction t(*db_);
  auto s = db_->Prepare("UPDATE runs SET ended = ?1 WHERE id = ?2");
  s.BindText(1, UtcNow()).BindInt(2, run_).Run();
  sums::Resum(*db_, run_, "runs");
  t.Commit();
}

void ResultStore::WritePoint(const PointInfo& point) {
  if (point.index < 0) throw std::invalid_argument("WritePoint: point.index must be >= 0");
  const std::string overrides = json::Strings(point.overrides);
  sql::Transaction t(*db_);
  auto find = db_->Prepare("SELECT point_id, overrides FROM points WHERE run = ?1 AND point_index = ?2");
  find.BindInt(1, run_).BindInt(2, point.index);
  if (find.Step()) {
    if (find.TextAt(0) != point.id || find.TextAt(1) != overrides) {
      throw StoreError(db_->Path() + ": point " + std::to_string(point.index) + " is stored as '" + find.TextAt(0) +
                       "' " + find.TextAt(1) + ", not '" + point.id + "' " + overrides);
    }
    return;
  }
  auto insert = db_->Prepare("INSERT INTO points (run, point_index, point_id, overrides) VALUES (?1, ?2, ?3, ?4)");
  insert.BindInt(1, run_).BindInt(2, point.index).BindText(3, point.id).BindText(4, overrides).Run();
  sums::Resum(*db_, run_, "points");
  t.Commit();
}

std::vector<PointInfo> ResultStore::Points() const {
  auto s = db_->Prepare("SELECT point_index, point_id, overrides FROM points WHERE run = ?1 ORDER BY point_index");
  s.BindInt(1, run_);
  std::vector<PointInfo> out;
  while (s.Step()) out.push_back({static_cast<int>(s.IntAt(0)), s.TextAt(1), json::ParseStrings(s.TextAt(2))});
  return out;
}

}  // namespace mmrl::bench
