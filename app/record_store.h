// What a sweep reads from and writes to its store, as plain records, behind one interface so that
// the store may be in this process (LocalRecords, over the SQLite store) or on MPI rank 0 (the
// remote records of app/mpi/). Each call is one unit's worth of reading or writing. Under MPI,
// rank 0's queue (bench/experiment/unit_queue.h) hands the units out: NextUnit.
#pragma once

#include <chrono>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "bench/experiment/unit_queue.h"
#include "bench/store/result_store.h"
#include "common/records.h"

namespace mmrl::app {

class RecordStore {
 public:
  virtual ~RecordStore() = default;
  /// A complete unit (all `trials`, or for an `adaptive` one the trials its stop row names), or nothing.
  virtual std::optional<records::AgentRecord> LoadAgent(int point, int learn_seed, const std::string& agent,
                                                        bool adaptive, int trials) = 0;
  /// Whether LoadAgent would find the unit complete (without reading its trials).
  virtual bool HasAgent(int point, int learn_seed, const std::string& agent, bool adaptive, int trials) = 0;
  /// Writes a finished unit (agent row, diagnostics, stop, then its trials, last).
  virtual void SaveAgent(int point, int learn_seed, int agent_index, const records::AgentRecord& agent) = 0;
  /// A learning seed's stored record with its plans (what the store held when the point was first asked about).
  virtual std::optional<records::LearnSeedRecord> LoadLearnSeed(int point, int learn_seed) = 0;
  virtual void SaveLearnSeed(int point, const records::LearnSeedRecord& seed) = 0;
  virtual std::optional<std::string> LoadBlob(int learn_seed, const std::string& key) = 0;
  virtual bool HasBlob(int learn_seed, const std::string& key) { return LoadBlob(learn_seed, key).has_value(); }
  virtual void SaveBlob(int learn_seed, const std::string& key, const std::string& bytes) = 0;
  virtual void SaveTrace(int point, int learn_seed, int agent_index, const records::AgentRecord& bare, int trial,
                         const std::vector<records::TraceRow>& rows) = 0;
  virtual void SaveUnit(const bench::UnitRow& unit) = 0;
  /// The next unit of the sweep for `rank` from the queue (StartQueue), nullopt once none is left.
  virtual std::optional<bench::HandedUnit> NextUnit(int rank) = 0;
  /// Commits rank 0's open batch of writes when it is old enough (or `force`): GroupCommit.
  virtual void Tick(bool /*force*/ = false) {}
  /// Writes so far (grows on every write: a waiting rank looks again when it changes).
  virtual long Writes() { return 0; }
  /// Other processes share the sweep: a unit handed elsewhere is waited for.
  virtual bool Shared() const { return false; }
  /// This process's rank (0 without MPI) and the number of ranks.
  virtual int Rank() const { return 0; }
  virtual int Ranks() const { return 1; }
  /// A unit handed elsewhere, once stored (Shared stores wait; others just load).
  virtual std::optional<records::AgentRecord> AwaitAgent(int point, int learn_seed, const std::string& agent,
                                                         bool adaptive, int trials) {
    return LoadAgent(point, learn_seed, agent, adaptive, trials);
  }
  virtual std::optional<std::string> AwaitBlob(int learn_seed, const std::string& key) {
    return LoadBlob(learn_seed, key);
  }
};

/// How rank 0 groups its writes: one transaction for up to `units` writes or `seconds`, whichever
/// comes first (Tick commits a batch that old). units = 1: a transaction per write, as one process.
struct GroupCommit {
  int units = 1;
  double seconds = 1.0;
};

/// The records in a ResultStore of this process. Thread-safe (one lock around every call), so
/// that MPI rank 0 can serve other ranks while it runs units itself.
class LocalRecords : public RecordStore {
 public:
  explicit LocalRecords(bench::ResultStore& store, GroupCommit group = {}) : store_(store), group_(group) {}
  ~LocalRecords() override;
  std::optional<records::AgentRecord> LoadAgent(int point, int learn_seed, const std::string& agent, bool adaptive,
                                                int trials) override;
  bool HasAgent(int point, int learn_seed, const std::string& agent, bool adaptive, int trials) override;
  void SaveAgent(int point, int learn_seed, int agent_index, const records::AgentRecord& agent) override;
  std::optional<records::LearnSeedRecord> LoadLearnSeed(int point, int learn_seed) override;
  void SaveLearnSeed(int point, const records::LearnSeedRecord& seed) override;
  std::optional<std::string> LoadBlob(int learn_seed, const std::string& key) override;
  void SaveBlob(int learn_seed, const std::string& key, const std::string& bytes) override;
  void SaveTrace(int point, int learn_seed, int agent_index, const records::AgentRecord& bare, int trial,
                 const std::vector<records::TraceRow>& rows) override;
  void SaveUnit(const bench::UnitRow& unit) override;
  std::optional<bench::HandedUnit> NextUnit(int rank) override;

  /// The queue NextUnit hands out: every unit of `points` the store lacks for any point it serves
  /// (found here, before any rank starts), for `ranks` ranks. Returns how many units it holds.
  long StartQueue(const std::vector<bench::SweepPointConfig>& points, int ranks);
  /// Commits the open batch when it is older than GroupCommit::seconds (or `force`).
  void Tick(bool force = false) override;
  /// Writes so far: each SaveAgent, SaveLearnSeed, SaveBlob, SaveTrace and SaveUnit counts one.
  long Writes() override;

 private:
  bool LearnSeedStored(int point, int learn_seed);  // without reading the point (StartQueue)
  void Writing();  // under the lock, before a write: opens a batch when grouping and none is open
  void Wrote();    // under the lock, after it: one more write, committing a full batch
  bench::ResultStore& store_;
  GroupCommit group_;
  std::mutex mutex_;
  std::map<int, records::RunRecord> stored_;  // what each point held when first asked (before this session wrote)
  std::optional<bench::UnitQueue> queue_;
  std::vector<std::vector<int>> todo_;  // per unit, the points (positions) whose rows it stores
  long writes_ = 0, batched_ = 0;
  std::chrono::steady_clock::time_point batch_start_;
};

}  // namespace mmrl::app

namespace mmrl::app {

/// Passes every call to `inner`: the base of a store that changes a few of them.
class ForwardingRecords : public RecordStore {
 public:
  explicit ForwardingRecords(RecordStore& inner) : inner_(inner) {}
  std::optional<records::AgentRecord> LoadAgent(int point, int learn_seed, const std::string& agent, bool adaptive,
                                                int trials) override {
    return inner_.LoadAgent(point, learn_seed, agent, adaptive, trials);
  }
  bool HasAgent(int point, int learn_seed, const std::string& agent, bool adaptive, int trials) override {
    return inner_.HasAgent(point, learn_seed, agent, adaptive, trials);
  }
  void SaveAgent(int point, int learn_seed, int agent_index, const records::AgentRecord& agent) override {
    inner_.SaveAgent(point, learn_seed, agent_index, agent);
  }
  std::optional<records::LearnSeedRecord> LoadLearnSeed(int point, int learn_seed) override {
    return inner_.LoadLearnSeed(point, learn_seed);
  }
  void SaveLearnSeed(int point, const records::LearnSeedRecord& seed) override { inner_.SaveLearnSeed(point, seed); }
  std::optional<std::string> LoadBlob(int learn_seed, const std::string& key) override {
    return inner_.LoadBlob(learn_seed, key);
  }
  bool HasBlob(int learn_seed, const std::string& key) override { return inner_.HasBlob(learn_seed, key); }
  void SaveBlob(int learn_seed, const std::string& key, const std::string& bytes) override {
    inner_.SaveBlob(learn_seed, key, bytes);
  }
  void SaveTrace(int point, int learn_seed, int agent_index, const records::AgentRecord& bare, int trial,
                 const std::vector<records::TraceRow>& rows) override {
    inner_.SaveTrace(point, learn_seed, agent_index, bare, trial, rows);
  }
  void SaveUnit(const bench::UnitRow& unit) override { inner_.SaveUnit(unit); }
  std::optional<bench::HandedUnit> NextUnit(int rank) override { return inner_.NextUnit(rank); }
  void Tick(bool force = false) override { inner_.Tick(force); }
  long Writes() override { return inner_.Writes(); }

 protected:
  RecordStore& inner_;
};

/// `inner` shared by `ranks` processes, as this process (`rank`) sees it: units handed elsewhere
/// are waited for by polling the store (a handed unit is being run by a live rank; if a rank
/// dies, mpirun ends the job, so a wait never outlives it).
class SharedRecords final : public ForwardingRecords {
 public:
  SharedRecords(RecordStore& inner, int rank, int ranks) : ForwardingRecords(inner), rank_(rank), ranks_(ranks) {}
  bool Shared() const override { return true; }
  int Rank() const override { return rank_; }
  int Ranks() const override { return ranks_; }
  std::optional<records::AgentRecord> AwaitAgent(int point, int learn_seed, const std::string& agent, bool adaptive,
                                                 int trials) override;
  std::optional<std::string> AwaitBlob(int learn_seed, const std::string& key) override;

 private:
  int rank_, ranks_;
};

}  // namespace mmrl::app
