#include "sim/soccer_world.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/rng.h"
#include "sim/opponent.h"
#include "tests/support/scenarios.h"

namespace mmrl::sim {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(SoccerWorld, BothWheelsForwardDriveAlongTheHeading) {
  const TrialSpec spec = test::DefaultSpec();
  const double theta = 0.25 * kPi;
  SoccerWorld world(spec, test::RobotAlone(1.0, 1.0, theta));
  test::Drive(world, spec, {1.0, 1.0}, 1.0);
  const Pose p = world.Robot();
  const double along = (p.x - 1.0) * std::cos(theta) + (p.y - 1.0) * std::sin(theta);
  const double across = -(p.x - 1.0) * std::sin(theta) + (p.y - 1.0) * std::cos(theta);
  EXPECT_GT(along, 0.5);              // about 1 m/s top speed: well over half a metre in 1 s
  EXPECT_LT(std::abs(across), 0.01);  // no sideways drift
  EXPECT_NEAR(p.theta, theta, 1e-3);  // no turning
  EXPECT_GT(world.ForwardSpeed(), 0.5);
}

TEST(SoccerWorld, BackwardsIsTheMirrorOfForwards) {
  const TrialSpec spec = test::DefaultSpec();
  SoccerWorld world(spec, test::RobotAlone(1.5, 2.0, 0.0));
  test::Drive(world, spec, {-1.0, -1.0}, 0.5);
  EXPECT_LT(world.Robot().x, 1.4);  // accelerating from rest: ~0.18 m in 0.5 s
  EXPECT_LT(world.ForwardSpeed(), -0.3);
}

TEST(SoccerWorld, OppositeWheelsTurnInPlace) {
  const TrialSpec spec = test::DefaultSpec();
  SoccerWorld world(spec, test::RobotAlone(1.5, 1.5, 0.0));
  test::Drive(world, spec, {-1.0, 1.0}, 0.5);  // right wheel forward: counter-clockwise
  const Pose p = world.Robot();
  EXPECT_GT(p.theta, 0.5);
  EXPECT_GT(world.YawRate(), 0.5);
  EXPECT_LT(std::hypot(p.x - 1.5, p.y - 1.5), 0.01);

  SoccerWorld mirror(spec, test::RobotAlone(1.5, 1.5, 0.0));
  test::Drive(mirror, spec, {1.0, -1.0}, 0.5);
  EXPECT_NEAR(mirror.Robot().theta, -p.theta, 1e-4);
}

TEST(SoccerWorld, OpponentBehavioursMoveAsSpecified) {
  const TrialSpec spec = test::DefaultSpec();
  const double v = spec.opponent.speed;
  for (const char* name : {"stop", "left", "right"}) {
    Spawn s = test::RobotAlone(0.5, 0.5, 0.0);
    s.opponent = {1.5, 2.0};
    SoccerWorld world(spec, s);
    const OpponentView view{world.Opponent(), {0.5, 0.5}, world.Ball()};
    test::Drive(world, spec, {}, 1.0, FindBehaviour(name)(view, v));
    const Vec2 o = world.Opponent();
    const double expected_dx = std::string(name) == "stop" ? 0.0 : (std::string(name) == "left" ? -v : v);
    EXPECT_NEAR(o.x - 1.5, expected_dx, 0.02) << name;
    EXPECT_NEAR(o.y, 2.0, 1e-3) << name;
  }
}

TEST(SoccerWorld, WallsKeepTheOpponentOnTheField) {
  const TrialSpec spec = test::DefaultSpec();
  Spawn s = test::RobotAlone(0.5, 0.5, 0.0);
  s.opponent = {2.5, 2.0};
  SoccerWorld world(spec, s);
  test::Drive(world, spec, {}, 4.0, {spec.opponent.speed, 0.0});
  EXPECT_LE(world.Opponent().x, spec.field.width - spec.opponent.half_size + 0.01);
}

// opponent.at_wall: wrap: a moving opponent re-enters at the other side wall at the same y and goes
// on moving its way, so across 4 s at 1 m/s (more than the lane) it is never pressed against a
// wall; a re-entry waits while the robot stands on the spot.
TEST(SoccerWorld, AWrappingOpponentReentersAtTheOtherWallAndGoesOn) {
  TrialSpec spec = test::DefaultSpec();
  spec.opponent.at_wall = "wrap";
  const double h = spec.opponent.half_size, w = spec.field.width, v = 1.0;
  for (const double dir : {-1.0, 1.0}) {
    Spawn s = test::RobotAlone(0.5, 0.5, 0.0);
    s.opponent = {1.5, 2.0};
    SoccerWorld world(spec, s);
    const double dt = spec.episode.control_period / spec.episode.substeps;
    double travelled = 0.0, x = world.Opponent().x;
    int stuck = 0;
    for (int k = 0; k < static_cast<int>(4.0 / dt); ++k) {
      const double jumped = world.OpponentJumpX();
      world.Step({}, {dir * v, 0.0}, dt);
      const double dx = world.Opponent().x - x - (world.OpponentJumpX() - jumped);
      travelled += dx;
      stuck += std::abs(dx) < 1e-4;
      x = world.Opponent().x;
      ASSERT_GE(x, h - 0.01);
      ASSERT_LE(x, w - h + 0.01);
      ASSERT_NEAR(world.Opponent().y, 2.0, 1e-3);
    }
    EXPECT_GE(world.OpponentWraps(), 1) << dir;
    EXPECT_NEAR(travelled, dir * v * 4.0, 0.15) << "it went on its way: " << dir;
    EXPECT_LE(stuck, 2) << dir;
  }
  Spawn blocked = test::RobotAlone(w - 0.45, 2.0, 0.0);  // the robot stands on the re-entry spot
  blocked.opponent = {h + 0.2, 2.0};
  SoccerWorld world(spec, blocked);
  test::Drive(world, spec, {}, 1.0, {-v, 0.0});
  EXPECT_EQ(world.OpponentWraps(), 0);
  EXPECT_LE(world.Opponent().x, h + 0.02);  // waiting at the wall
  spec.opponent.at_wall = "stop";           // the paper's field: pressed against the wall
  Spawn open = test::RobotAlone(0.5, 0.5, 0.0);
  open.opponent = {1.5, 2.0};
  SoccerWorld pressed(spec, open);
  test::Drive(pressed, spec, {}, 4.0, {-v, 0.0});
  EXPECT_EQ(pressed.OpponentWraps(), 0);
  EXPECT_LE(pressed.Opponent().x, h + 0.02);  // pinned against the left wall
}

TEST(SoccerWorld, TouchingTheOpponentIsACollision) {
  const TrialSpec spec = test::DefaultSpec();
  Spawn s = test::RobotAlone(1.0, 2.0, 0.0);
  s.opponent = {1.6, 2.0};
  SoccerWorld world(spec, s);
  EXPECT_FALSE(world.Collided());
  test::Drive(world, spec, {1.0, 1.0}, 1.5);
  EXPECT_TRUE(world.Collided());
}

TEST(SoccerWorld, BallAheadEntersTheCatchZone) {
  const TrialSpec spec = test::DefaultSpec();
  Spawn s = test::RobotAlone(1.0, 1.0, 0.0);
  s.ball = {1.6, 1.0};
  SoccerWorld world(spec, s);
  EXPECT_FALSE(world.BallInCatchZone());
  bool caught = false;
  const double dt = spec.episode.control_period / spec.episode.substeps;
  for (int i = 0; i < 200 && !caught; ++i) {
    world.Step({1.0, 1.0}, {}, dt);
    caught = world.BallInCatchZone();
  }
  EXPECT_TRUE(caught);
}

TEST(BehaviourSchedule, SwitchesOnlyAtThePeriod) {
  const int period = 7;
  core::Rng rng(3);
  BehaviourSchedule schedule(3, period);
  int previous = schedule.At(0, rng);
  int changes_at_period = 0;
  for (int step = 1; step < 700; ++step) {
    const int b = schedule.At(step, rng);
    if (step % period != 0) {
      ASSERT_EQ(b, previous) << "changed at step " << step;
    } else if (b != previous) {
      ++changes_at_period;
    }
    previous = b;
  }
  // 99 draws among 3 behaviours: about two thirds change; none would mean no switching at all.
  EXPECT_GT(changes_at_period, 40);
  EXPECT_LT(changes_at_period, 90);
}

TEST(SpawnSampling, PositionsAreFeasible) {
  const TrialSpec spec = test::DefaultSpec();
  core::Rng rng(11);
  for (int i = 0; i < 2000; ++i) {
    const Spawn s = *TrySampleSpawn(spec, rng);
    ASSERT_GE(s.robot.y, spec.spawn.robot_y_min);
    ASSERT_LE(s.robot.y, spec.spawn.robot_y_max);
    ASSERT_GT(s.opponent.x, spec.opponent.half_size);
    ASSERT_LT(s.opponent.x, spec.field.width - spec.opponent.half_size);
    ASSERT_GT(std::hypot(s.ball.x - s.opponent.x, s.ball.y - s.opponent.y), spec.opponent.half_size + spec.ball.radius);
  }
}

}  // namespace
}  // namespace mmrl::sim
