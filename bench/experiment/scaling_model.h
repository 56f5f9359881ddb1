// A discrete-event model of a sweep on R MPI ranks, replaying the unit costs a real run recorded
// (the store's units table) through the scheduler the ranks use: rank 0's queue (unit_queue.h,
// the same class), every rank asking it for a unit, running it and asking again. A rank learns a
// system itself the first time it runs a unit of it (fetching its explorations from rank 0,
// waiting for them if they are still running); an adaptive unit waits for its baseline's trials.
// Every hand-out, read and write is a request to rank 0's single server, queued first come first
// served, with a network latency each way and the bytes over a bandwidth; writes are grouped into
// one commit per batch (GroupCommit); one rank is a plain process (mpirun -np 1 runs as one),
// each write committed on its own. Rank 0's server shares its worker's cores: the time it has
// spent serving, as a fraction of the run so far, slows rank 0's own units by as much. A write
// gets no reply (the rank goes on once it is sent). A control replaying the gate's runs reruns
// them where their source ran on another rank. What it leaves out: a rank's bounded cache of
// learning seeds, the servers' polling delays (up to 1 ms a request), and the CPU of traces.
#pragma once

#include <string>
#include <vector>

#include "bench/experiment/sweep_runner.h"

namespace mmrl::bench {

/// One unit of work as it ran.
struct ModelUnit {
  Stage stage = Stage::kEvaluate;
  int learn_seed = 0, point = 0;  ///< the first point it served
  std::string agent, learn_key;
  bool adaptive = false;
  double seconds = 0;
  long trials = 0;
  int traces = 0;  ///< traced trials it stores at each point it serves (one write each)
};

/// What requests to rank 0 cost, and the network.
struct ServerCosts {
  double write_unit = 0, write_trial = 0;  ///< s per write inside a batch (no sync), plus per trial in it
  double commit = 0;                       ///< s per committed batch (the write-ahead log's fsync)
  double alone = 0;                        ///< s per write committed on its own (one rank runs as a plain process)
  int batch_units = 64;                    ///< writes per batch at most (1: a commit per write)
  double batch_seconds = 1.0;              ///< a batch open this long is committed with the next write
  double read_unit = 0, read_trial = 0;    ///< s to read a stored unit back (an adaptive unit's baseline)
  double next = 0;                         ///< s per hand-out from the queue
  double blob_byte = 0;                    ///< s per byte of an exploration written or read
  double latency = 0;                      ///< s one way
  double bandwidth = 1e9;                  ///< bytes/s
  double bytes_per_trial = 71;             ///< a trial's bytes in a message (app/record_wire.h)
  double blob_bytes = 0;                   ///< an exploration's bytes (fitted + held-out)
};

/// The sweep's shape: its points' agents in evaluation order (the adaptive baseline first, agents
/// replaying the gate's runs last), and the learning seeds.
struct SweepShape {
  int points = 0, seeds = 0;
  std::vector<std::string> agents;     ///< in evaluation order
  std::string baseline;                ///< the adaptive baseline ("" when none)
  std::vector<std::string> replaying;  ///< agents that replay the gate's runs (rerun where their source ran elsewhere)
  std::string source;                  ///< the agent those runs come from
};

struct ScalingPoint {
  int ranks = 0;
  double wall = 0;           ///< predicted seconds, start to last write
  double efficiency = 0;     ///< wall(1 rank) / (ranks * wall)
  double server_busy = 0;    ///< fraction of the wall rank 0's server was busy
  double work_bound = 0;     ///< total unit seconds / ranks
  double critical_path = 0;  ///< the longest chain: one seed's exploration, learning and longest evaluation
  long learned = 0;          ///< systems learned (a system learned on several ranks counts each time)
  long requests = 0;         ///< requests other ranks sent rank 0 (rank 0's own calls are not messages)
  long writes = 0;           ///< writes into the store, from every rank
  long commits = 0;          ///< transactions committed
  std::string limit;         ///< what bounds the wall: "work", "critical path" or "server"
};

/// Predicts the wall time at each of `ranks` (every rank with the recorded threads).
std::vector<ScalingPoint> PredictScaling(const std::vector<ModelUnit>& units, const SweepShape& shape,
                                         const ServerCosts& costs, const std::vector<int>& ranks);

/// The most ranks (up to `cap`) at which the predicted efficiency is still at least `efficiency`
/// (1 when even two ranks fall below it).
int MostRanksAt(const std::vector<ModelUnit>& units, const SweepShape& shape, const ServerCosts& costs,
                double efficiency, int cap);

}  // namespace mmrl::bench
