// Start positions of a trial: robot, opponent and ball drawn uniformly in their start bands,
// inside the walls and at least spawn.min_gap apart (bounding circles), by rejection sampling
// with a bounded number of attempts. TrialSpec::Validate() refuses bands that cannot hold the
// bodies, so the bound is only ever reached by settings that are nearly infeasible.
#pragma once

#include <optional>

#include "core/rng.h"
#include "sim/opponent.h"
#include "sim/sim_config.h"

namespace mmrl::sim {

/// A pose on the field.
struct Pose {
  double x = 0.0, y = 0.0;  ///< m
  double theta = 0.0;       ///< rad, heading (0 = +x)
};

/// Start positions of one trial.
struct Spawn {
  Pose robot;
  Vec2 ball;
  Vec2 opponent;
};

/// Where each body's centre may be drawn, with the radius of its bounding circle.
struct SpawnRegions {
  struct Box {
    double x_lo = 0, x_hi = 0, y_lo = 0, y_hi = 0;  ///< m
    double radius = 0;                              ///< m, bounding circle of the body
    bool Empty() const { return !(x_lo <= x_hi && y_lo <= y_hi); }
  };
  Box robot, opponent, ball;
};

/// Attempts per trial before the sampler gives up.
inline constexpr int kSpawnAttempts = 10000;

/// The regions the sampler draws from (the bands, shrunk by radius + min_gap from each wall).
SpawnRegions SpawnRegionsOf(const TrialSpec& spec);
/// Largest centre distance two points of boxes a and b can have.
double MaxDistance(const SpawnRegions::Box& a, const SpawnRegions::Box& b);
/// Draws feasible start positions from `rng`; nullopt after `max_attempts` rejected draws.
std::optional<Spawn> TrySampleSpawn(const TrialSpec& spec, core::Rng& rng, int max_attempts = kSpawnAttempts);

}  // namespace mmrl::sim
