// The processes a sweep runs on, as the sweep command sees them: one process (no Cluster at all)
// or MPI ranks (app/mpi/, the only code that knows MPI). Rank 0 alone opens and writes the
// store, in group commits; it serves it to the other ranks, and hands them the units from its
// queue, while it runs units itself.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "app/record_store.h"
#include "bench/experiment/sweep_runner.h"
#include "bench/store/result_store.h"

namespace mmrl::app {

class Cluster {
 public:
  virtual ~Cluster() = default;
  virtual int Rank() const = 0;
  virtual int Size() const = 0;
  /// Rank 0: the requests it has served the other ranks (each one message and its reply).
  virtual long Served() const { return 0; }
  /// Those requests by kind ("next=430,save_agent=2160,..."), for run_info.
  virtual std::string ServedByOp() const { return ""; }
  /// Every rank learns rank 0's verdict on starting: "" to go on, else the error rank 0 reports
  /// (the other ranks then stop quietly).
  virtual std::string Agree(const std::string& verdict) = 0;
  /// Rank 0 receives every rank's `mine`, in rank order (its own first); the others get {}.
  virtual std::vector<std::string> Gather(const std::string& mine) = 0;
  /// The cores this rank may run on (mpirun binds each rank, by default to one core when there
  /// are at most two ranks): more threads than this share them.
  virtual int BoundCores() const = 0;
  /// Ends every rank of the job with `code` (after this rank has said why).
  [[noreturn]] virtual void Abort(int code) = 0;
  /// Runs `work` on every rank. On rank 0, `served` (the open store) is served to the other ranks
  /// while `work` runs here on it too; Run returns once every rank is done, with the counts of all
  /// ranks summed. On the other ranks `work` runs on records that live on rank 0 (`served` is
  /// unused) and Run returns its own counts. A rank that fails ends the job with its message.
  virtual bench::SweepCounts Run(RecordStore* served, const std::function<bench::SweepCounts(RecordStore&)>& work) = 0;
};

}  // namespace mmrl::app

namespace mmrl::app {

/// Warns (on rank 0) when `threads` per rank is more than the cores mpirun bound a rank to.
void WarnIfOverbound(const Cluster& cluster, int threads);

/// How rank 0 groups its writes under MPI: up to 64 writes, or what came in 1 s, in one
/// transaction. A crash of rank 0 loses at most that open batch (a rerun runs its units again).
inline constexpr GroupCommit kGroupCommit{64, 1.0};

/// Rank 0's load over one cluster Run (requests it served, writes, transactions committed), kept in
/// the store's run_info as mpi_requests, mpi_writes and mpi_commits when the Run is over.
class ServedCounts {
 public:
  ServedCounts(const Cluster& cluster, bench::ResultStore& store, LocalRecords& records);
  void Record();

 private:
  const Cluster& cluster_;
  bench::ResultStore& store_;
  LocalRecords& records_;
  long served_, writes_, commits_;
};

/// What the ranks found when they compared what they were asked to run.
struct RankAgreement {
  std::string verdict;       ///< rank 0: "" when every rank runs its job, else why not (naming rank and keys)
  std::vector<int> threads;  ///< rank 0: each rank's worker threads, in rank order
};

/// Before any unit, every rank proves to rank 0 that it runs the same job: its `identity`
/// ("key: value" lines: run name, store, revision, sweep and config dump) or the `error` it met
/// reading its job. Rank 0's verdict names the first rank that failed or differs, and the keys
/// that differ (nodes given different copies of a config, or mpirun's `A : B` form). Collective.
RankAgreement CompareRanks(Cluster& cluster, const std::string& error, const std::string& identity, int threads);

/// The identity CompareRanks compares: the run's name, store path, revision, sweep and config.
std::string RankIdentity(const bench::RunIdentity& id, const std::string& db);

}  // namespace mmrl::app
