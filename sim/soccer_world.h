// The Box2D 2.4 world of one trial: a walled top-down field (zero gravity) with the robot, the
// ball and the opponent. Floor friction is modelled by linear/angular damping plus cancelling
// each wheel's sideways velocity with an impulse every physics step (wheels do not skid).
// Single-threaded; one world per trial. Box2D 2.4 sets up its contact tables lazily and without
// synchronisation on the first contact of the process; the first SoccerWorld constructed makes
// one contact under std::call_once, so worlds on many threads are safe without any caller's help.
#pragma once

#include <memory>

#include "core/action_set.h"
#include "sim/opponent.h"
#include "sim/sim_config.h"
#include "sim/spawn.h"

class b2World;
class b2Body;

namespace mmrl::sim {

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
  /// Re-entries at the other side wall so far (opponent.at_wall: wrap).
  int OpponentWraps() const { return wraps_; }
  /// Their x displacements summed (m): the opponent's motion over a span is its change of x minus
  /// the change of this.
  double OpponentJumpX() const { return jump_x_; }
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
  int wraps_ = 0;
  double jump_x_ = 0.0;
  /// opponent.at_wall: wrap: moves an opponent driven into a side wall to the other side, if free.
  void WrapOpponent(Vec2 opp_velocity);
};

}  // namespace mmrl::sim
