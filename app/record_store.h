// What a sweep reads from and writes to its store, as plain records, behind one interface so that
// the store may be in this process (LocalRecords, over the SQLite store) or on MPI rank 0 (the
// remote records of app/mpi/). Each call is one unit's worth of reading or writing. Claims hand
// units of work to processes: the first process to claim a unit runs it.
#pragma once

#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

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
  /// Claims the unit named `unit` (bench::UnitKey::Text) for `rank`: true when it was free or is
  /// already that rank's, so the rank may run it.
  virtual bool ClaimFor(const std::string& unit, int rank) = 0;
  /// Whether this process may run `unit`.
  bool Claim(const std::string& unit) { return ClaimFor(unit, Rank()); }
  /// Other processes share the sweep: a unit claimed elsewhere is waited for.
  virtual bool Shared() const { return false; }
  /// This process's rank (0 without MPI) and the number of ranks.
  virtual int Rank() const { return 0; }
  virtual int Ranks() const { return 1; }
  /// A unit claimed elsewhere, once stored (Shared stores wait; others just load).
  virtual std::optional<records::AgentRecord> AwaitAgent(int point, int learn_seed, const std::string& agent,
                                                         bool adaptive, int trials) {
    return LoadAgent(point, learn_seed, agent, adaptive, trials);
  }
  virtual std::optional<std::string> AwaitBlob(int learn_seed, const std::string& key) {
    return LoadBlob(learn_seed, key);
  }
};

/// The records in a ResultStore of this process. Thread-safe (one lock around every call), so
/// that MPI rank 0 can serve other ranks while it runs units itself. Claims are first come, first
/// served, by rank.
class LocalRecords : public RecordStore {
 public:
  explicit LocalRecords(bench::ResultStore& store) : store_(store) {}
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
  bool ClaimFor(const std::string& unit, int rank) override;
  /// How many units have been claimed (by every rank).
  long Claimed();

 private:
  bench::ResultStore& store_;
  std::mutex mutex_;
  std::map<std::string, int> claims_;
  std::map<int, records::RunRecord> stored_;  // what each point held when first asked (before this session wrote)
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
  bool ClaimFor(const std::string& unit, int rank) override { return inner_.ClaimFor(unit, rank); }

 protected:
  RecordStore& inner_;
};

/// `inner` shared by `ranks` processes, as this process (`rank`) sees it: units claimed elsewhere
/// are waited for by polling the store (a claimed unit is being run by a live rank; if a rank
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
