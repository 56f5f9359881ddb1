// The results store: one SQLite file per study that a sweep writes as it goes and a report can be
// drawn from alone (readable with `sqlite3` or pandas; the schema is in result_store.cpp and the
// README of this folder's commit). A run is found by its name; opening it again resumes it, and is
// refused when the config, sweep, base seed or (unless allowed) revision differ.
//
// Durability: WAL journal with synchronous=FULL. Every write call is one transaction, committed
// before it returns. A kill -9 of the process loses nothing committed under WAL at any
// synchronous level; FULL also syncs the WAL at every commit, so a power loss loses nothing
// committed either (NORMAL could lose the last commits, never corrupt). The cost, one fsync per
// block of trials, is small next to the seconds a block takes to run.
//
// Threads: the store is used from one writer thread (the runner's collecting thread); it is not
// safe to call from several threads at once. Other processes may read the file meanwhile (WAL).
//
// Rewrites: results (trials, diagnostics, models) written twice with identical content are a
// no-op, with different content a StoreError, so a resumed, deterministic run can write again
// what it already wrote. Descriptions and timings (points' set-up, learn seeds, agents, plans) are
// replaced by the latest write.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "bench/store/sqlite_db.h"
#include "common/params.h"
#include "common/records.h"

namespace mmrl::bench {

/// What identifies a run. `name` finds it in a store; the rest must match to resume it.
struct RunIdentity {
  std::string name;
  std::string config_path;        ///< where the config was read from; recorded, not compared (files move)
  std::string config_dump;        ///< canonical `key: value` lines (CanonicalDump)
  std::uint64_t config_hash = 0;  ///< HashText(config_dump)
  std::string sweep_text;         ///< the sweep as declared (its points' overrides), "" for one point
  std::string revision;           ///< BuildRevision() of the binary that wrote it
  std::uint64_t base_seed = 0;
};

/// How to open a store.
struct StoreOptions {
  /// Resume a run written by another revision of the binary. Results of two revisions then share
  /// one run, which is only sound when the change cannot alter them; the stored revision is kept.
  bool allow_revision_change = false;
  /// The canonical dump of the default config: a key the stored run lacks (added to mmrl since)
  /// whose requested value is its default does not count as a change, since a new setting's
  /// default keeps the old behaviour. Empty: every absent key counts.
  std::string default_dump;
  /// Dump lines of settings mmrl once had and the lines of today that mean the same: a stored
  /// run's retired line reads as its replacement when deciding whether a run may resume.
  std::span<const RetiredSetting> retired;
};

/// One sweep point: its index in the sweep, a stable id text and its `key=value` overrides.
struct PointInfo {
  int index = 0;
  std::string id;
  std::vector<std::string> overrides;
};

/// How many trials of one agent on one learned system are stored, counting from trial 0 up to
/// the first missing index.
struct TrialCount {
  int point = 0, learn_seed = 0;
  std::string agent;
  int done = 0;
};

/// One unit of work as it ran (table units): what the scaling model replays.
struct UnitRow {
  std::string unit;  ///< its stable name (bench::UnitKey::Text)
  std::string kind;  ///< "explore", "learn" or "evaluate"
  int learn_seed = 0, point = 0;
  std::string agent;      ///< evaluations only
  std::string learn_key;  ///< the learned system it needs (16 hex digits; "" for an exploration)
  bool adaptive = false;  ///< an evaluation with an adaptive budget
  double seconds = 0;
  long trials = 0;
  int rank = 0;  ///< the MPI rank (or 0) that ran it

  template <class V>
  static void Fields(V& v) {
    using records::Col;
    v("unit", &UnitRow::unit, Col("its stable name"));
    v("kind", &UnitRow::kind, Col("explore, learn or evaluate"));
    v("learn_seed", &UnitRow::learn_seed, Col("learning seed"));
    v("point", &UnitRow::point, Col("sweep point"));
    v("agent", &UnitRow::agent, Col("evaluations only"));
    v("learn_key", &UnitRow::learn_key, Col("the learned system it needs"));
    v("adaptive", &UnitRow::adaptive, Col("an evaluation with an adaptive budget"));
    v("seconds", &UnitRow::seconds, Col("", "s"));
    v("trials", &UnitRow::trials, Col("trials run"));
    v("rank", &UnitRow::rank, Col("the MPI rank (or 0) that ran it"));
  }
};

/// A results store open on one run.
class ResultStore {
 public:
  /// Creates the store at `path` (a new file) with this run, adds the run to an existing store,
  /// or resumes the run of the same name. Refuses (StoreError, the file left untouched) a file
  /// that is not an mmrl store or fails `PRAGMA quick_check`, and a run whose identity differs,
  /// naming the differing config keys (`gate.lambda: 20 -> 30`).
  static ResultStore Open(const std::string& path, const RunIdentity& identity, const StoreOptions& options = {});
  /// Opens an existing store on the run `name` ("" when the store holds only one run), to read it.
  static ResultStore OpenExisting(const std::string& path, const std::string& name = "");
  /// Checks, reading only, that `path` is an mmrl store passing `PRAGMA quick_check`; StoreError why not.
  static void Verify(const std::string& path);
  /// The names of the runs a store holds, in the order they were created.
  static std::vector<std::string> RunNames(const std::string& path);
  /// Whether the run `name` of the store at `path` recorded its end (none: no such run). Read on
  /// a read-only connection: the file and its log are left as they are.
  static std::optional<bool> RunEnded(const std::string& path, const std::string& name);

  ResultStore(ResultStore&&) noexcept;
  ResultStore& operator=(ResultStore&&) = delete;
  ~ResultStore();

  const RunIdentity& Identity() const { return identity_; }
  /// True when Open found the run already in the store.
  bool Resumed() const { return resumed_; }

  /// Records a sweep point; again with the same id and overrides is a no-op, otherwise an error.
  void WritePoint(const PointInfo& point);
  std::vector<PointInfo> Points() const;
  /// Records the report's set-up for a point: the non-result fields of `setup` (threads, field,
  /// behaviours, modules, contrasts, figure choice, stage timings). Replaces an earlier one.
  void WritePointSetup(int point, const records::RunRecord& setup);

  /// Records a learn seed's exploration, cross log-loss and timings (not its plans or agents).
  void WriteLearnSeed(int point, const records::LearnSeedRecord& seed);
  /// Replaces the plans of a learn seed (one row per module, in order).
  void WritePlans(int point, int learn_seed, const std::vector<records::PlanRecord>& plans);
  /// Records an agent (name, description, group, paper rate, seconds; not its trials) at its
  /// position in the report. A different name at a stored position is an error.
  void WriteAgent(int point, int learn_seed, int agent_index, const records::AgentRecord& agent);

  /// Writes trials first_trial.. of an agent (recorded with WriteAgent) in one transaction.
  void WriteTrials(int point, int learn_seed, const std::string& agent, int first_trial,
                   std::span<const records::TrialRecord> trials);
  /// Trials 0..n-1 of the agent are all stored; returns n.
  int TrialsDone(int point, int learn_seed, const std::string& agent) const;
  /// How many trial rows of the agent are stored (past any gap).
  int StoredTrials(int point, int learn_seed, const std::string& agent) const;
  /// TrialsDone for every agent recorded in the run.
  std::vector<TrialCount> TrialCounts() const;
  /// For every agent with traced trials (table traces), how many of its trials are traced.
  std::vector<TrialCount> TracedTrials() const;
  /// The stored trials of an agent in index order (only the contiguous prefix TrialsDone counts),
  /// after VerifyTrials.
  std::vector<records::TrialRecord> ReadTrials(int point, int learn_seed, const std::string& agent) const;
  /// Checks the agent's trial rows against the checksum WriteTrials stored with them in the same
  /// transactions (table trial_sums: row count and a sum of row hashes); StoreError naming the
  /// unit when a row was edited, added or deleted since. A no-op on a store of schema 3 or older.
  void VerifyTrials(int point, int learn_seed, const std::string& agent) const;

  /// Writes an agent's diagnostics over all its trials.
  void WriteDiagnostics(int point, int learn_seed, const std::string& agent, const records::DiagnosticsRecord& d);
  std::optional<records::DiagnosticsRecord> ReadDiagnostics(int point, int learn_seed, const std::string& agent) const;

  /// Records where an adaptive unit of work ended (before its trials: complete trials mean a
  /// complete unit). Again with identical content is a no-op, different an error.
  void WriteStop(int point, int learn_seed, const std::string& agent, const records::StopRecord& stop);
  std::optional<records::StopRecord> ReadStop(int point, int learn_seed, const std::string& agent) const;

  /// Stores a serialised model (bytes the caller made) so a resumed sweep need not learn again.
  void WriteModel(int point, int learn_seed, const std::string& key, const std::string& bytes);
  std::optional<std::string> ReadModel(int point, int learn_seed, const std::string& key) const;

  /// Replaces the per-step trace of one trial.
  void WriteTrace(int point, int learn_seed, const std::string& agent, int trial,
                  const std::vector<records::TraceRow>& rows);
  std::vector<records::TraceRow> ReadTrace(int point, int learn_seed, const std::string& agent, int trial) const;

  /// Everything stored for a point, as the report reads it: provenance, set-up, learn seeds in
  /// index order with their plans, agents (trials, diagnostics) and the figure's trace.
  records::RunRecord ReadPoint(int point) const;
  /// Whether (point, learning seed)'s learning record is stored with its plans (what a resumed
  /// run need not learn again), without reading the point.
  bool LearnSeedStored(int point, int learn_seed) const;

  /// Group commit (MPI rank 0): every write from BeginBatch to CommitBatch goes into one
  /// transaction, each write still atomic on its own (a savepoint); a crash loses the open batch
  /// and nothing else. CommitBatch without a batch is a no-op.
  void BeginBatch();
  void CommitBatch();
  bool InBatch() const;
  /// Transactions this store has committed since it was opened.
  long Commits() const;

  /// Records the time the run ended (UTC, ISO 8601).
  void MarkEnded();
  /// Whether the run has ended (MarkEnded was called).
  bool Ended() const;

  /// Records the MPI ranks (1: one process) and threads per rank running the run (columns of its
  /// runs row, and run_info keys), replacing what an earlier session recorded.
  void WriteScale(int ranks, int threads_per_rank);
  /// The run's provenance by key (ranks, threads_per_rank, shard, ...): replaces a key's value.
  void WriteRunInfo(const std::string& key, const std::string& value);
  std::map<std::string, std::string> ReadRunInfo() const;
  /// Records a unit of work (a unit run again replaces its row: the latest cost).
  void WriteUnit(const UnitRow& unit);
  std::vector<UnitRow> ReadUnits() const;
  /// Copies every row of run `run` of the store at `path` (opened read-only) into this run, in one
  /// transaction: rows already here are kept (a row stored twice is stored once); a model stored
  /// here with other bytes is a StoreError. For merging shards (store_merge.h).
  void CopyRunFrom(const std::string& path, std::int64_t run);
  /// The file and the run's id in it (for merging stores).
  const std::string& Path() const;
  std::int64_t RunId() const { return run_; }

 private:
  ResultStore(std::unique_ptr<sql::Database> db, std::int64_t run, RunIdentity identity, bool resumed);
  void RequireAgent(int point, int learn_seed, const std::string& agent) const;
  std::optional<std::pair<std::int64_t, std::uint64_t>> StoredSum(int point, int learn_seed,
                                                                  const std::string& agent) const;
  void SumTrials(int point, int learn_seed, const std::string& agent, std::int64_t& rows, std::uint64_t& sum) const;

  std::unique_ptr<sql::Database> db_;
  std::int64_t run_ = 0;
  RunIdentity identity_;
  bool resumed_ = false;
  bool has_stops_ = false;  ///< the stops table exists (a version-1 store read as it is has none)
  bool has_sums_ = false;   ///< the trial_sums table exists (version 4)
  bool has_self_ = false;   ///< the self_assignments table exists (version 5)
};

/// The differences between two canonical dumps, one `key: old -> new` line per changed key
/// (`(absent)` for a key only one side has); "" when equal. A key only `requested` has, with the
/// value `defaults` (a canonical dump) gives it, is not a difference.
std::string DiffConfigDumps(const std::string& stored, const std::string& requested, const std::string& defaults = "");

}  // namespace mmrl::bench
