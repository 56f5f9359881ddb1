// Opponent behaviours: each maps what the opponent knows to the velocity it drives at. The
// paper's three are "stop", "left" (-x) and "right" (+x); add one by adding a row to the table
// in opponent.cpp.
#pragma once

#include <string>
#include <vector>

#include "core/rng.h"
#include "sim/sim_config.h"

namespace mmrl::sim {

/// A 2-D vector in field coordinates (m or m/s).
struct Vec2 {
  double x = 0.0;
  double y = 0.0;
};

/// What a behaviour may look at when choosing its velocity.
struct OpponentView {
  Vec2 self;   ///< opponent centre, m
  Vec2 robot;  ///< robot centre, m
  Vec2 ball;   ///< ball centre, m
};

/// A behaviour: the velocity (m/s) it drives at, given what it sees and its speed.
using BehaviourFn = Vec2 (*)(const OpponentView& view, double speed);
/// The behaviour registered as `name`; std::invalid_argument for unknown names.
BehaviourFn FindBehaviour(const std::string& name);

/// The behaviour schedule of one trial: drawn uniformly at step 0 and again every
/// `switch_steps` control steps (the paper's fixed period; the new draw may repeat the old one).
/// Asking for the same step again returns the same behaviour without drawing.
class BehaviourSchedule {
 public:
  BehaviourSchedule(int num_behaviours, int switch_steps);
  /// Behaviour index in force during control step `step` (call with step = 0, 1, 2, ...).
  int At(int step, core::Rng& rng);

 private:
  int num_behaviours_;
  int switch_steps_;
  int current_ = -1;
  int last_step_ = -1;
};

}  // namespace mmrl::sim
