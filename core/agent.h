// What an acting agent sees and how it chooses: the interface a trial drives every control step.
#pragma once

#include <cmath>
#include <memory>
#include <span>

#include "core/cells.h"
#include "core/rng.h"

namespace mmrl::core {

/// An egocentric direction, held as a point in the robot's frame (x ahead, y to the left); its
/// bearing is computed when read, so the agents that read only cells pay no arc tangent per step.
struct Direction {
  double x = 1.0, y = 0.0;
  /// Bearing in rad in [-pi, pi], counter-clockwise from the heading: std::atan2(y, x).
  double Radians() const { return std::atan2(y, x); }
  /// The unit direction at `rad` (for tests and schematic worlds).
  static Direction FromRadians(double rad) { return {std::cos(rad), std::sin(rad)}; }
};

/// What the robot perceives at one control step (camera cells), plus the ground truth an oracle
/// is allowed to read.
struct Observation {
  int ball_cell = 0;       ///< ball cell (CellLayout indexing)
  int opp_cell = 0;        ///< opponent cell (CellLayout indexing)
  int true_behaviour = 0;  ///< opponent's current behaviour; only the oracle may use it
  Direction ball_bearing;  ///< the ball's direction (egocentric); scripted baselines only
  /// Direction (egocentric) of a fixed landmark, the far goal's centre: what the robot's world
  /// heading looks like in its image.
  Direction landmark_bearing;
  /// Bearing sector of the landmark over camera.heading_sectors sectors: what the heading context
  /// factor reads (core/context/heading.cpp; always 0 with one heading sector, the paper's state).
  int heading = 0;
  /// Truth about the step that starts here, for diagnostics only: the opponent's behaviour drove
  /// it (a non-zero commanded velocity) and it moved less than 2 mm across the field's width,
  /// pressed against a side wall (or the robot): a "moving" opponent that is physically a stop.
  bool opponent_pinned = false;
  /// Truth about the same step, for diagnostics and the ceiling's reference only: the sign of the
  /// opponent's world-x displacement across it (-1, 0, +1; 0 when it moved less than 2 mm, and in
  /// worlds without positions).
  int opponent_motion = 0;
};

/// The planner's state index of an observation (CellLayout::State).
inline int StateOf(const CellLayout& cells, const Observation& o) {
  return cells.State(o.ball_cell, cells.ContextValue(o), o.opp_cell);
}
/// The opponent model's context of an observation (CellLayout::Context).
inline int ContextOf(const CellLayout& cells, const Observation& o) {
  return cells.Context(cells.ContextValue(o), o.opp_cell);
}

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
