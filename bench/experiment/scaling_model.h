// A discrete-event model of a sweep on R MPI ranks, replaying the unit costs a real run recorded
// (the store's units table) through the same scheduling the ranks use (sweep_runner.cpp): each
// rank explores the learning seeds it claims first, then walks every (learning seed, point)
// starting at seed rank * seeds / R, reads what is stored, claims each unit it meets and runs the
// ones it wins, learning a system itself the first time it runs a unit of it. Every read, claim and
// write is a request to rank 0's single server, queued first come first served, with a network
// latency each way and the bytes over a bandwidth. What it leaves out: contention between rank 0's
// server and its own worker for cores, and a learned system's several explorations (a learn waits
// for all its seed's explorations).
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
};

/// What requests to rank 0 cost, and the network.
struct ServerCosts {
  double write_unit = 0, write_trial = 0;  ///< s per unit written, plus per trial in it
  double read_miss = 0;                    ///< s to find a unit is not (yet) stored
  double read_unit = 0, read_trial = 0;    ///< s to read a stored unit back
  double claim = 0;                        ///< s per claim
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
  std::vector<std::string> agents;  ///< in evaluation order
  std::string baseline;             ///< the adaptive baseline ("" when none)
};

struct ScalingPoint {
  int ranks = 0;
  double wall = 0;           ///< predicted seconds, start to last write
  double efficiency = 0;     ///< wall(1 rank) / (ranks * wall)
  double server_busy = 0;    ///< fraction of the wall rank 0's server was busy
  double work_bound = 0;     ///< total unit seconds / ranks
  double critical_path = 0;  ///< the longest chain: one seed's exploration, learning and longest evaluation
  long learned = 0;          ///< systems learned (a system learned on several ranks counts each time)
  long requests = 0;         ///< requests to rank 0
  std::string limit;         ///< what bounds the wall: "work", "critical path" or "server"
};

/// Predicts the wall time at each of `ranks` (every rank with the recorded threads).
std::vector<ScalingPoint> PredictScaling(const std::vector<ModelUnit>& units, const SweepShape& shape,
                                         const ServerCosts& costs, const std::vector<int>& ranks);

}  // namespace mmrl::bench
