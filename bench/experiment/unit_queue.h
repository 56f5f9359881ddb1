// The units of a sweep as one list, and the queue MPI rank 0 hands them out from. Every rank
// plans the same list (a pure function of the points), so a unit is named by its index; rank 0
// alone holds the queue and answers "what next?" in time independent of the ranks: explorations
// first (the longest units, so that they run side by side), then a rank's own learned systems
// (it keeps what it learned), then a system nobody has started, then the system with the most
// units left (so that a few large systems are spread over many ranks). The scaling model replays
// the same queue (scaling_model.cpp).
#pragma once

#include <algorithm>
#include <cstdint>
#include <deque>
#include <optional>
#include <vector>

#include "bench/experiment/sweep_runner.h"

namespace mmrl::bench {

/// One unit of the sweep and the points it serves (positions in the points vector): an
/// exploration serves every point with its explore key, a learned system every point with its
/// learn key (its learning record is stored for each), an evaluation every point with its
/// evaluation key, agent and budget rule (stored for each).
struct PlannedUnit {
  UnitKey key;
  std::vector<int> points;
  int system = -1;  ///< index of its learned system (seed, learn key) in plan order; -1 for an exploration
};

/// Every unit of the sweep, in the order the single-process walk meets them: per learning seed,
/// per point, its exploration, its learned system, then its agents in evaluation order (each new
/// unit once).
std::vector<PlannedUnit> PlanUnits(const std::vector<SweepPointConfig>& points);

/// What the queue needs of a unit.
struct QueuedUnit {
  bool explore = false;
  int system = -1;  ///< its learned system (>= 0 unless an exploration)
};

class UnitQueue {
 public:
  /// `units` in plan order; `pending[i]` false for a unit the store already holds (not handed out).
  UnitQueue(const std::vector<QueuedUnit>& units, const std::vector<bool>& pending, int ranks);
  /// The next unit for `rank` (its index), or nullopt when every unit has been handed out.
  std::optional<int> Next(int rank);
  /// Units not yet handed out.
  long Left() const { return left_; }

 private:
  int Take(int system, int rank);
  std::deque<int> explores_;
  std::vector<std::deque<int>> free_;   ///< per system, its units not yet handed out, in plan order
  std::vector<bool> started_;           ///< a unit of the system has been handed out
  std::vector<std::vector<int>> held_;  ///< per rank, the systems it was handed units of, in that order
  int next_fresh_ = 0;                  ///< systems before this one have all been started
  long left_ = 0;
};

}  // namespace mmrl::bench
