// The Box2D 2.4 world of one trial: a walled top-down field (zero gravity) with the robot, the
// ball and the opponent. Floor friction is modelled by linear/angular damping plus cancelling
// each wheel's sideways velocity with an impulse every physics step (wheels do not skid).
// Single-threaded; one world per trial.
#pragma once

#include <memory>

#include "core/action_set.h"
#include "sim/opponent.h"
#include "sim/sim_config.h"

class b2World;
class b2Body;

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

/// Draws feasible start positions (no overlaps, min_gap apart, inside the walls) from `rng`.
Spawn SampleSpawn(const TrialSpec& spec, core::Rng& rng);

/// The physics of one trial.
class SoccerWorld {
 public:
  SoccerWorld(const TrialSpec& spec, const Spawn& spawn);
  ~SoccerWorld();
  SoccerWorld(const SoccerWorld&) = delete;
  SoccerWorld& operator=(const SoccerWorld&) = delete;

  /// One physics sub-step of `dt` s: wheel forces from `command`, the opponent driven at `opp_velocity`.
  void Step(const core::WheelCommand& command, Vec2 opp_velocity, double dt);

  Pose Robot() const;     ///< robot pose
  Vec2 Ball() const;      ///< ball centre
  Vec2 Opponent() const;  ///< opponent centre
  /// Robot forward speed along its heading (m/s) and yaw rate (rad/s).
  double ForwardSpeed() const;
  double YawRate() const;
  /// True once the robot has touched the opponent (sticky).
  bool Collided() const;
  /// True when the ball's centre is in the robot's front catch zone.
  bool BallInCatchZone() const;

 private:
  struct Contacts;
  TrialSpec spec_;
  std::unique_ptr<b2World> world_;
  std::unique_ptr<Contacts> contacts_;
  b2Body* robot_ = nullptr;
  b2Body* ball_ = nullptr;
  b2Body* opponent_ = nullptr;
};

/// Makes the first Box2D contact of the process on the calling thread, so Box2D's lazily
/// initialised contact tables are set up before trials run in parallel.
void WarmUpBox2D();

}  // namespace mmrl::sim
