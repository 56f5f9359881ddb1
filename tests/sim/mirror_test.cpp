// The task is mirror-symmetric about the field's centre line x = width / 2: these tests check
// that the camera, the action set and the physics respect that, so a left/right difference in
// results cannot come from the simulator. The mirror maps a field point x -> width - x, a
// heading theta -> pi - theta (theta = 0 is +x, counter-clockwise), an egocentric bearing
// b -> -b (camera sector k -> sectors - k, same ring), an action (left, right) -> (right, left)
// and the opponent's "left" <-> "right".
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "core/action_set.h"
#include "core/cells.h"
#include "core/rng.h"
#include "sim/omni_camera.h"
#include "sim/opponent.h"
#include "sim/soccer_world.h"
#include "sim/spawn.h"
#include "tests/support/scenarios.h"

namespace mmrl::sim {
namespace {

constexpr double kPi = std::numbers::pi;

Pose Mirror(const Pose& p, double width) { return {width - p.x, p.y, kPi - p.theta}; }
Vec2 Mirror(Vec2 v, double width) { return {width - v.x, v.y}; }
Spawn Mirror(const Spawn& s, double width) {
  return {Mirror(s.robot, width), Mirror(s.ball, width), Mirror(s.opponent, width)};
}

std::string MirrorBehaviour(const std::string& name) {
  if (name == "left") return "right";
  if (name == "right") return "left";
  return name;
}

// Distance of a bearing (rad) to the nearest sector edge of a camera with `sectors` sectors.
double DistanceToSectorEdge(double bearing, int sectors) {
  const double width = 2.0 * kPi / sectors;
  const double u = (bearing + 0.5 * width) / width;  // edges at integer u
  return std::abs(u - std::round(u)) * width;
}

// |a - b| for angles, modulo 2 pi.
double AngleGap(double a, double b) { return std::abs(std::remainder(a - b, 2.0 * kPi)); }

TEST(MirrorMap, SectorMapKeepsSectorZeroAheadForOddAndEvenCounts) {
  const core::CellLayout eight{8, 4};
  const int expected8[] = {0, 7, 6, 5, 4, 3, 2, 1};
  for (int k = 0; k < 8; ++k) EXPECT_EQ(eight.MirrorSector(k), expected8[k]) << "sector " << k;
  const core::CellLayout five{5, 2};
  const int expected5[] = {0, 4, 3, 2, 1};
  for (int k = 0; k < 5; ++k) EXPECT_EQ(five.MirrorSector(k), expected5[k]) << "sector " << k;
  EXPECT_EQ((core::CellLayout{1, 3}.MirrorSector(0)), 0);
  EXPECT_EQ((core::CellLayout{2, 3}.MirrorSector(1)), 1);  // behind stays behind
}

TEST(MirrorMap, CellMapKeepsRingsAndSpecialCellsAndIsAnInvolution) {
  for (int sectors = 1; sectors <= 12; ++sectors) {
    const core::CellLayout cells{sectors, 3};
    for (int c = 0; c < cells.Count(); ++c) {
      const int m = cells.MirrorCell(c);
      ASSERT_GE(m, 0);
      ASSERT_LT(m, cells.Count());
      EXPECT_EQ(cells.MirrorCell(m), c) << sectors << " sectors, cell " << c;
      if (c < cells.Seen()) {
        EXPECT_EQ(m / sectors, c / sectors) << "ring changed";
        EXPECT_EQ(m % sectors, cells.MirrorSector(c % sectors));
      } else {
        EXPECT_EQ(m, c) << "not-seen and terminal cells map to themselves";
      }
    }
  }
  const core::CellLayout cells{8, 4};
  const int n = cells.Count();
  const int s = core::JointState(cells.Cell(1, 2), cells.Cell(6, 0), n);
  EXPECT_EQ(core::MirrorJointState(cells, s), core::JointState(cells.Cell(7, 2), cells.Cell(2, 0), n));
  EXPECT_EQ(core::MirrorJointState(cells, core::JointState(cells.NotSeen(), cells.Terminal(), n)),
            core::JointState(cells.NotSeen(), cells.Terminal(), n));
}

TEST(MirrorCamera, MirroredPoseAndObjectSeeTheMirroredCell) {
  const double width = 3.0;
  for (int sectors : {8, 5, 6, 3, 1}) {
    CameraConfig config;
    config.sectors = sectors;
    const OmniCamera camera(config);
    const std::uint64_t seed = 20261214 + sectors;
    SCOPED_TRACE("sectors " + std::to_string(sectors) + ", seed " + std::to_string(seed));
    core::Rng rng(seed);
    int compared = 0;
    for (int i = 0; i < 20000; ++i) {
      const Pose r{rng.Uniform(0.0, width), rng.Uniform(0.0, 4.0), rng.Uniform(-4.0, 4.0)};
      const Vec2 o{rng.Uniform(0.0, width), rng.Uniform(0.0, 4.0)};
      const ImagePoint p = camera.See(r.x, r.y, r.theta, o.x, o.y);
      const Pose mr = Mirror(r, width);
      const Vec2 mo = Mirror(o, width);
      const ImagePoint q = camera.See(mr.x, mr.y, mr.theta, mo.x, mo.y);
      ASSERT_LT(AngleGap(q.Bearing(), -p.Bearing()), 1e-9) << "draw " << i;
      ASSERT_NEAR(camera.ImageRadius(q), camera.ImageRadius(p), 1e-12) << "draw " << i;
      if (DistanceToSectorEdge(p.Bearing(), sectors) < 1e-9) continue;  // an edge belongs to one side
      ++compared;
      ASSERT_EQ(q.cell, camera.Layout().MirrorCell(p.cell)) << "draw " << i << ": bearing " << p.Bearing();
    }
    EXPECT_GT(compared, 19900);
  }
}

// The heading factor's landmark, the far goal's centre, lies on the centre line: the mirrored
// pose sees it at the negated bearing, so in the mirrored heading sector (CellLayout::MirrorContext, the heading its one factor).
TEST(MirrorCamera, MirroredPoseSeesTheLandmarkInTheMirroredHeadingSector) {
  const double width = 3.0, length = 4.0;
  for (int headings : {8, 5, 2}) {
    CameraConfig config;
    config.heading_sectors = headings;
    const OmniCamera camera(config);
    const std::uint64_t seed = 20261217 + headings;
    SCOPED_TRACE("heading sectors " + std::to_string(headings) + ", seed " + std::to_string(seed));
    core::Rng rng(seed);
    int compared = 0;
    for (int i = 0; i < 20000; ++i) {
      const Pose r{rng.Uniform(0.0, width), rng.Uniform(0.0, length), rng.Uniform(-4.0, 4.0)};
      const Pose mr = Mirror(r, width);
      const double p = camera.See(r.x, r.y, r.theta, 0.5 * width, length).Bearing();
      const double q = camera.See(mr.x, mr.y, mr.theta, 0.5 * width, length).Bearing();
      ASSERT_LT(AngleGap(q, -p), 1e-9) << "draw " << i;
      if (DistanceToSectorEdge(p, headings) < 1e-9) continue;
      ++compared;
      ASSERT_EQ(BearingSector(q, headings), camera.Layout().MirrorContext(BearingSector(p, headings))) << "draw " << i;
    }
    EXPECT_GT(compared, 19900);
  }
}

TEST(MirrorActions, MirrorSwapsTheWheels) {
  const core::ActionSet nine;  // {-1, 0, 1}^2, action = 3 * left index + right index
  const int expected[] = {0, 3, 6, 1, 4, 7, 2, 5, 8};
  for (int a = 0; a < nine.Size(); ++a) EXPECT_EQ(nine.Mirror(a), expected[a]) << "action " << a;
  for (const std::vector<double>& levels : {std::vector<double>{-1.0, 0.0, 1.0}, {-1.0, -0.5, 0.25, 1.0}, {1.0}}) {
    const core::ActionSet actions(levels);
    for (int a = 0; a < actions.Size(); ++a) {
      const int m = actions.Mirror(a);
      ASSERT_GE(m, 0);
      ASSERT_LT(m, actions.Size());
      EXPECT_EQ(actions.Command(m).left, actions.Command(a).right) << "action " << a;
      EXPECT_EQ(actions.Command(m).right, actions.Command(a).left) << "action " << a;
      EXPECT_EQ(actions.Mirror(m), a);
    }
  }
}

// Largest deviation between a world and its mirror image over one drive.
struct MirrorDeviation {
  double position = 0.0;    ///< m, over robot, ball and opponent
  double heading = 0.0;     ///< rad
  int flag_mismatches = 0;  ///< steps where collided / ball-in-zone differ
  int cell_mismatches = 0;  ///< steps where a seen cell is not the mirrored cell, off sector edges
  bool collided = false;    ///< the drive touched the opponent (coverage of contacts)
  bool caught = false;      ///< the ball entered the catch zone at some step
};

// Drives a spawn and its mirror for `steps` control steps: in blocks of 8 steps the robot either
// steers at the ball (as the first world sees it, so it reaches the opponent's lane and the ball)
// or holds a random action; the opponent's behaviour is redrawn every 60 steps. The mirrored
// world gets the mirrored action and behaviour.
MirrorDeviation DriveMirrored(const TrialSpec& spec, const Spawn& spawn, core::Rng& rng, int steps) {
  const double width = spec.field.width;
  SoccerWorld world(spec, spawn);
  SoccerWorld mirror(spec, Mirror(spawn, width));
  const core::ActionSet actions = spec.Actions();
  const OmniCamera camera(spec.camera);
  const double dt = spec.episode.control_period / spec.episode.substeps;
  MirrorDeviation dev;
  int action = 0;
  bool chase = false;
  std::string behaviour = "stop";
  for (int step = 0; step < steps; ++step) {
    if (step % 8 == 0) chase = rng.Uniform() < 0.6;
    if (chase) {  // steer at the ball as seen in the first world; the mirror gets the mirrored command
      const Pose r = world.Robot();
      const double bearing = camera.See(r.x, r.y, r.theta, world.Ball().x, world.Ball().y).Bearing();
      action = bearing > 0.15    ? actions.Nearest(0.0, 1.0)
               : bearing < -0.15 ? actions.Nearest(1.0, 0.0)
                                 : actions.Nearest(1.0, 1.0);
    } else if (step % 8 == 0) {
      action = rng.Index(actions.Size());
    }
    if (step % 60 == 0)
      behaviour = spec.opponent.behaviours[rng.Index(static_cast<int>(spec.opponent.behaviours.size()))];
    const BehaviourFn fn = FindBehaviour(behaviour);
    const BehaviourFn mfn = FindBehaviour(MirrorBehaviour(behaviour));
    for (int k = 0; k < spec.episode.substeps; ++k) {
      const Pose r = world.Robot(), mr = mirror.Robot();
      world.Step(actions.Command(action), fn({world.Opponent(), {r.x, r.y}, world.Ball()}, spec.opponent.speed), dt);
      mirror.Step(actions.Command(actions.Mirror(action)),
                  mfn({mirror.Opponent(), {mr.x, mr.y}, mirror.Ball()}, spec.opponent.speed), dt);
    }
    dev.collided = dev.collided || world.Collided();
    dev.caught = dev.caught || world.BallInCatchZone();
    const Pose r = world.Robot(), mr = Mirror(mirror.Robot(), width);
    const Vec2 b = world.Ball(), mb = Mirror(mirror.Ball(), width);
    const Vec2 o = world.Opponent(), mo = Mirror(mirror.Opponent(), width);
    dev.position = std::max({dev.position, std::hypot(r.x - mr.x, r.y - mr.y), std::hypot(b.x - mb.x, b.y - mb.y),
                             std::hypot(o.x - mo.x, o.y - mo.y)});
    dev.heading = std::max(dev.heading, AngleGap(r.theta, mr.theta));
    if (world.Collided() != mirror.Collided() || world.BallInCatchZone() != mirror.BallInCatchZone())
      ++dev.flag_mismatches;
    const Pose m = mirror.Robot();
    for (const auto& [obj, mobj] : {std::pair{b, mirror.Ball()}, std::pair{o, mirror.Opponent()}}) {
      const ImagePoint p = camera.See(r.x, r.y, r.theta, obj.x, obj.y);
      const ImagePoint q = camera.See(m.x, m.y, m.theta, mobj.x, mobj.y);
      if (DistanceToSectorEdge(p.Bearing(), spec.camera.sectors) > 1e-3 &&
          q.cell != camera.Layout().MirrorCell(p.cell)) {
        ++dev.cell_mismatches;
      }
    }
  }
  return dev;
}

TEST(MirrorWorld, MirroredStartActionsAndOpponentGiveMirroredTrajectories) {
  const TrialSpec spec = test::DefaultSpec();
  const std::uint64_t seed = 7;
  SCOPED_TRACE("seed " + std::to_string(seed));
  core::Rng rng(seed);
  MirrorDeviation worst;
  int collided = 0, caught = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const auto spawn = TrySampleSpawn(spec, rng);
    ASSERT_TRUE(spawn.has_value());
    const MirrorDeviation dev = DriveMirrored(spec, *spawn, rng, 150);
    worst.position = std::max(worst.position, dev.position);
    worst.heading = std::max(worst.heading, dev.heading);
    worst.flag_mismatches += dev.flag_mismatches;
    worst.cell_mismatches += dev.cell_mismatches;
    collided += dev.collided;
    caught += dev.caught;
  }
  std::printf(
      "mirror: max deviation %.3g m, %.3g rad over 40 drives x 150 steps (%d touched the opponent, %d caught)\n",
      worst.position, worst.heading, collided, caught);
  EXPECT_LT(worst.position, 1e-3);
  EXPECT_LT(worst.heading, 1e-3);
  EXPECT_EQ(worst.flag_mismatches, 0);
  EXPECT_EQ(worst.cell_mismatches, 0);
}

}  // namespace
}  // namespace mmrl::sim
