// What an acting agent sees and how it chooses: the interface a trial drives every control step.
#pragma once

#include <memory>
#include <span>

#include "core/rng.h"

namespace mmrl::core {

/// What the robot perceives at one control step (camera cells), plus the ground truth an oracle
/// is allowed to read.
struct Observation {
  int ball_cell = 0;           ///< ball cell (CellLayout indexing)
  int opp_cell = 0;            ///< opponent cell (CellLayout indexing)
  int true_behaviour = 0;      ///< opponent's current behaviour; only the oracle may use it
  double ball_bearing = 0.0;   ///< ball bearing in rad (egocentric); scripted baselines only
  /// Bearing in rad (egocentric) of a fixed landmark, the far goal's centre: what the robot's
  /// world heading looks like in its image. Not in the learned state; `mmrl identifiability
  /// --heading-sectors` measures what it would add.
  double landmark_bearing = 0.0;
};

/// A policy with per-episode memory. One instance serves one trial at a time (not thread-safe);
/// `Fresh()` gives an independent instance sharing the immutable learned parts.
class Agent {
 public:
  virtual ~Agent() = default;
  /// Starts a new episode with its first observation.
  virtual void Reset(const Observation& first) = 0;
  /// Chooses the action for `obs` (the observation after the previous action, if any).
  virtual int Act(const Observation& obs, Rng& rng) = 0;
  /// The module in control after the last Act (-1 for agents without modules).
  virtual int ActiveModule() const { return -1; }
  /// Gating signals g_i after the last Act, normalised to sum 1 (empty without a gate).
  virtual std::span<const double> Gates() const { return {}; }
  /// A new independent instance for another trial.
  virtual std::unique_ptr<Agent> Fresh() const = 0;
};

}  // namespace mmrl::core
