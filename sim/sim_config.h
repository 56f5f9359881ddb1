// Plain-data settings of the simulated soccer field (SI units). Defaults are the paper-inspired
// set-up documented in configs/paper.yaml; Validate() refuses out-of-range values.
#pragma once

#include <string>
#include <vector>

#include "common/params.h"
#include "core/action_set.h"
#include "core/cells.h"
#include "sim/world.h"

namespace mmrl::sim {

/// True when `name` is a registered opponent behaviour (the table in opponent.cpp).
bool IsKnownBehaviour(const std::string& name);
/// Comma-separated registered behaviour names, for messages and docs.
std::string KnownBehaviourNames();
/// The registered behaviour names, in table order.
std::vector<std::string> BehaviourNames();

/// Ranges Box2D can simulate (Box2D 2.4's b2_settings.h and its manual): lengths in metres, with
/// b2_linearSlop = 0.005 m the collision tolerance (a polygon narrower than a few slops has no hull
/// and asserts), moving bodies meant to be 0.1 to 10 m and static ones up to about 50 m (float
/// coordinates), and mass = density * area positive and finite in float. Outside them Box2D
/// asserts and aborts the process, so the config refuses them, naming the key.
inline constexpr double kMinBodyLength = 0.01, kMaxBodyLength = 10.0;    // m: half sizes, radii
inline constexpr double kMinFieldLength = 0.2, kMaxFieldLength = 100.0;  // m: the field's sides
inline constexpr double kMinDensity = 1e-3, kMaxDensity = 1e5;           // kg/m^2
inline constexpr double kMaxForce = 1e4;                                 // N per wheel
inline constexpr double kMaxDamping = 1e3;                               // 1/s
inline constexpr double kMaxSpeed = 100.0;                               // m/s

/// The walled field, seen from above; the robot starts near y = 0 and the ball lies near y = length.
struct FieldConfig {
  double width = 3.0;           ///< m, along x, > 0
  double length = 4.0;          ///< m, along y, > 0
  double wall_thickness = 0.1;  ///< m, > 0

  template <class S, class V>
  static void Fields(S& s, V& v) {
    v("width", s.width, Spec("m", "field size across (x)").AtLeast(kMinFieldLength).AtMost(kMaxFieldLength));
    v("length", s.length,
      Spec("m", "field size from the robot's end wall to the far end (y)")
          .AtLeast(kMinFieldLength)
          .AtMost(kMaxFieldLength));
    v("wall_thickness", s.wall_thickness,
      Spec("m", "thickness of the walls").AtLeast(kMinBodyLength).AtMost(kMaxBodyLength));
  }
};

/// The learning robot: a power-wheeled-steering box with two wheels on its lateral axis.
struct RobotConfig {
  double half_length = 0.1;       ///< m, along its heading, > 0
  double half_width = 0.1;        ///< m, > 0
  double density = 25.0;          ///< kg/m^2, > 0 (mass = 4 * half_length * half_width * density)
  double wheel_base = 0.2;        ///< m between the two wheels, > 0
  double max_wheel_force = 1.0;   ///< N per wheel at command 1, > 0 (top speed ~1 m/s)
  double linear_damping = 2.0;    ///< 1/s, floor rolling resistance, >= 0
  double angular_damping = 4.0;   ///< 1/s, >= 0
  double catch_depth = 0.04;      ///< m in front of the front face where the ball counts as caught, > 0
  double catch_half_width = 0.1;  ///< m, half width of the catch zone (0.1: the whole front face), > 0
  std::vector<double> wheel_levels = {-1.0, 0.0, 1.0};  ///< command levels per wheel, in [-1, 1]

  template <class S, class V>
  static void Fields(S& s, V& v) {
    v("half_length", s.half_length,
      Spec("m", "half the body length along the heading").AtLeast(kMinBodyLength).AtMost(kMaxBodyLength));
    v("half_width", s.half_width, Spec("m", "half the body width").AtLeast(kMinBodyLength).AtMost(kMaxBodyLength));
    v("density", s.density,
      Spec("kg/m^2", "mass per area (mass = 4 half_length half_width density)")
          .AtLeast(kMinDensity)
          .AtMost(kMaxDensity));
    v("wheel_base", s.wheel_base,
      Spec("m", "distance between the two wheels").AtLeast(kMinBodyLength).AtMost(2 * kMaxBodyLength));
    v("max_wheel_force", s.max_wheel_force, Spec("N", "force per wheel at command 1").Above(0).AtMost(kMaxForce));
    v("linear_damping", s.linear_damping, Spec("1/s", "floor rolling resistance").AtLeast(0).AtMost(kMaxDamping));
    v("angular_damping", s.angular_damping, Spec("1/s", "resistance to turning").AtLeast(0).AtMost(kMaxDamping));
    v("catch_depth", s.catch_depth,
      Spec("m", "depth of the catch zone beyond the ball radius").Above(0).AtMost(kMaxBodyLength));
    v("catch_half_width", s.catch_half_width,
      Spec("m", "half width of the catch zone").Above(0).AtMost(kMaxBodyLength));
    v("wheel_levels", s.wheel_levels,
      Spec("", "command levels per wheel; actions = every (left, right) pair")
          .AtLeast(-1)
          .AtMost(1)
          .NonEmpty()
          .Unique());
  }
};

/// The ball: a light disc pushed by robot and opponent.
struct BallConfig {
  double radius = 0.05;         ///< m, > 0
  double density = 10.0;        ///< kg/m^2, > 0
  double linear_damping = 1.0;  ///< 1/s, rolling friction, >= 0
  double restitution = 0.3;     ///< [0, 1]

  template <class S, class V>
  static void Fields(S& s, V& v) {
    v("radius", s.radius, Spec("m", "ball radius").AtLeast(kMinBodyLength).AtMost(kMaxBodyLength));
    v("density", s.density, Spec("kg/m^2", "mass per area").AtLeast(kMinDensity).AtMost(kMaxDensity));
    v("linear_damping", s.linear_damping, Spec("1/s", "rolling friction").AtLeast(0).AtMost(kMaxDamping));
    v("restitution", s.restitution, Spec("", "bounciness").AtLeast(0).AtMost(1));
  }
};

/// The opponent: a heavy box that follows one behaviour, switching after a fixed period.
/// True for the opponent's side-wall rules: "stop", "wrap" (OpponentConfig::at_wall).
inline bool IsAtWallRule(const std::string& name) { return name == "stop" || name == "wrap"; }
inline std::string AtWallRuleNames() { return "stop, wrap"; }

struct OpponentConfig {
  double half_size = 0.15;     ///< m, > 0
  double density = 200.0;      ///< kg/m^2, > 0 (heavy: pushing it does not move it much)
  double speed = 0.4;          ///< m/s for the moving behaviours, > 0
  double switch_period = 2.0;  ///< s between behaviour draws, > 0
  std::vector<std::string> behaviours = {"stop", "left", "right"};  ///< names, see opponent.h
  /// What a moving opponent does at a side wall. "stop": it stays pressed against it, a moving
  /// behaviour that is physically a stop (the paper's field; pinned, Observation::opponent_pinned).
  /// "wrap": the lane is periodic, it re-enters at the other side wall at the same y, so a moving
  /// opponent is never pinned by a wall and its label stays true (docs/identifiability.md says why).
  std::string at_wall = "stop";

  template <class S, class V>
  static void Fields(S& s, V& v) {
    v("half_size", s.half_size,
      Spec("m", "half the side of the square body").AtLeast(kMinBodyLength).AtMost(kMaxBodyLength));
    v("density", s.density,
      Spec("kg/m^2", "mass per area (heavy: the robot cannot shove it)").AtLeast(kMinDensity).AtMost(kMaxDensity));
    v("speed", s.speed, Spec("m/s", "speed of the moving behaviours").Above(0).AtMost(kMaxSpeed));
    v("switch_period", s.switch_period, Spec("s", "time between behaviour draws").Above(0));
    v("behaviours", s.behaviours,
      Spec("", "behaviours drawn uniformly every switch_period")
          .NonEmpty()
          .Unique()
          .OneOf(IsKnownBehaviour, KnownBehaviourNames, "behaviour"));
    v("at_wall", s.at_wall,
      Spec("",
           "a moving opponent at a side wall: stop (stays pressed against it, the paper's field) or wrap "
           "(re-enters at the other side wall at the same y: never pinned by a wall, its label stays true)")
          .OneOf(IsAtWallRule, AtWallRuleNames, "rule"));
  }
};

/// The omni-directional camera: bearing sectors x image-radius rings (see omni_camera.h).
struct CameraConfig {
  int sectors = 8;                                         ///< bearing sectors, >= 1
  double mirror_scale = 0.5;                               ///< m; image radius r = d / (d + mirror_scale), > 0
  std::vector<double> ring_edges = {0.4, 0.6, 0.75, 0.9};  ///< increasing image radii in (0, 1); last = visible limit
  int heading_sectors = 1;  ///< bearing sectors of the far goal's centre, a third state factor; 1: none (the paper)

  /// The cell layout this camera produces.
  core::CellLayout Layout() const {
    return {sectors, static_cast<int>(ring_edges.size()), core::HeadingContext(heading_sectors)};
  }

  template <class S, class V>
  static void Fields(S& s, V& v) {
    v("sectors", s.sectors,
      Spec("", "bearing sectors around the robot, sector 0 centred ahead").AtLeast(1).AtMost(360));
    v("mirror_scale", s.mirror_scale, Spec("m", "mirror mapping r = d / (d + mirror_scale)").Above(0));
    v("ring_edges", s.ring_edges,
      Spec("", "image-radius ring edges; beyond the last: not seen").Above(0).Below(1).NonEmpty().Increasing());
    v("heading_sectors", s.heading_sectors,
      Spec("",
           "heading factor: the far goal centre's bearing sector (sector 0 centred ahead) joins the state as a "
           "third factor; the opponent model becomes P(o'|o,h,a) and a shared heading model P(h'|h,a) is fitted. "
           "1: no heading factor (the paper's state)")
          .AtLeast(1)
          .AtMost(64));
  }
};

/// Time stepping and episode length.
struct EpisodeConfig {
  double control_period = 0.033;  ///< s per action (the paper's 33 ms), > 0
  int substeps = 2;               ///< physics steps per control period, >= 1
  int max_steps = 300;            ///< control steps before a timeout, >= 1
  int velocity_iterations = 8;    ///< Box2D solver iterations, >= 1
  int position_iterations = 3;    ///< Box2D solver iterations, >= 1

  template <class S, class V>
  static void Fields(S& s, V& v) {
    v("control_period", s.control_period,
      Spec("s", "time per action (the paper's 33 ms image rate)").Above(0).AtMost(10));
    v("substeps", s.substeps, Spec("", "physics steps per control period").AtLeast(1).AtMost(1000));
    v("max_steps", s.max_steps, Spec("", "control steps before a timeout").AtLeast(1));
    v("velocity_iterations", s.velocity_iterations,
      Spec("", "Box2D velocity solver iterations").AtLeast(1).AtMost(1000));
    v("position_iterations", s.position_iterations,
      Spec("", "Box2D position solver iterations").AtLeast(1).AtMost(1000));
  }
};

/// Where things start: y bands (m from the robot's end wall) and the robot's heading spread.
struct SpawnConfig {
  double robot_y_min = 0.3, robot_y_max = 0.8;        ///< m
  double opponent_y_min = 1.6, opponent_y_max = 2.2;  ///< m
  double ball_y_min = 2.8, ball_y_max = 3.6;          ///< m
  double heading_spread = 0.5;                        ///< rad; heading drawn in +y +- spread, >= 0
  double min_gap = 0.1;                               ///< m of free space between any two bodies at the start, >= 0
  double opponent_side_margin = 0.0;  ///< m; the opponent starts at least this much further from the side walls, >= 0

  template <class S, class V>
  static void Fields(S& s, V& v) {
    v("robot_y_min", s.robot_y_min, Spec("m", "robot start band, from the robot's end wall").AtLeast(0));
    v("robot_y_max", s.robot_y_max,
      Spec("m", "end of the robot start band (>= robot_y_min, <= field.length)").AtLeast(0));
    v("opponent_y_min", s.opponent_y_min, Spec("m", "opponent start band").AtLeast(0));
    v("opponent_y_max", s.opponent_y_max, Spec("m", "end of the opponent start band").AtLeast(0));
    v("ball_y_min", s.ball_y_min, Spec("m", "ball start band").AtLeast(0));
    v("ball_y_max", s.ball_y_max, Spec("m", "end of the ball start band").AtLeast(0));
    v("heading_spread", s.heading_spread, Spec("rad", "robot heading drawn in +y +- spread").AtLeast(0));
    v("min_gap", s.min_gap, Spec("m", "free space between any two bodies at the start").AtLeast(0));
    v("opponent_side_margin", s.opponent_side_margin,
      Spec("m",
           "the opponent starts at least this much further from the side walls (x = 0 and x = field.width), so a "
           "moving opponent is not pinned at a wall at once")
          .AtLeast(0));
  }
};

/// The synthetic world's settings (world: synthetic). A discrete stand-in for the field, without Box2D: the positive
/// control of the learning machinery (sim/synthetic_world.h). The opponent sits in one of camera.sectors sectors of the
/// nearest ring; "left" moves it one sector counter-clockwise with probability move_prob each
/// step, "right" clockwise, "stop" not at all, and any behaviour jitters one sector either way
/// with probability noise. The ball lies ahead, camera.ring_edges rings out (one ring per edge).
/// Actions 0 .. sectors-1 try to catch through that sector: the ball is caught from the nearest
/// ring, and the robot collides when the opponent's new sector is the one chosen; action
/// `sectors` approaches the ball one ring with probability approach_prob; the rest wait. With
/// three sectors every sector is safe under exactly two behaviours and none under all three:
/// knowing the behaviour is what wins, and the per-step KL between behaviours is set by move_prob and noise.
/// The world has no positions: a trace draws a schematic (robot on the centre line facing +y, the
/// ball 0.5 m ahead per ring, the opponent 0.5 m away in its sector's direction).
struct SyntheticConfig {
  double move_prob = 0.9;      ///< per step, a moving behaviour moves one sector its way, [0, 1]
  double noise = 0.05;         ///< per step, any behaviour otherwise moves one sector either way, [0, 1]
  double approach_prob = 0.1;  ///< per approach action, the ball comes one ring nearer, (0, 1]
  bool random_start =
      false;  ///< the ball starts at a uniformly drawn ring (exploration sets it with explore.spawn_anywhere)

  template <class S, class V>
  static void Fields(S& s, V& v) {
    v("move_prob", s.move_prob,
      Spec("", "synthetic world: chance per step that left/right move one sector their way").AtLeast(0).AtMost(1));
    v("noise", s.noise,
      Spec("", "synthetic world: chance per step that the opponent otherwise moves one sector either way")
          .AtLeast(0)
          .AtMost(1));
    v("approach_prob", s.approach_prob,
      Spec("", "synthetic world: chance that an approach action brings the ball one ring nearer").Above(0).AtMost(1));
    v("random_start", s.random_start,
      Spec("",
           "synthetic world: the ball starts at a uniformly drawn ring (set for exploration by "
           "explore.spawn_anywhere)"));
  }
};

/// Everything a trial needs to know about the world.
struct TrialSpec {
  std::string world = "field";  ///< the registered world a trial runs in (sim/world.h)
  FieldConfig field;
  RobotConfig robot;
  BallConfig ball;
  OpponentConfig opponent;
  CameraConfig camera;
  EpisodeConfig episode;
  SpawnConfig spawn;
  SyntheticConfig synthetic;

  /// The robot's action set (the grid of wheel levels).
  core::ActionSet Actions() const { return core::ActionSet(robot.wheel_levels); }
  /// Control steps between opponent behaviour switches (rounded, >= 1; INT_MAX, i.e. never, for longer periods).
  int SwitchSteps() const;
  /// Throws ParameterError naming the first out-of-range field ("opponent.speed"), including
  /// start bands that cannot hold the bodies (checked before any trial could hang on them).
  void Validate() const;

  template <class S, class V>
  static void Fields(S& s, V& v) {
    v("world", s.world, Spec("", WorldDoc()).OneOf(IsKnownWorld, KnownWorldNames, "world"));
    v.Section("field", s.field);
    v.Section("robot", s.robot);
    v.Section("ball", s.ball);
    v.Section("opponent", s.opponent);
    v.Section("camera", s.camera);
    v.Section("episode", s.episode);
    v.Section("spawn", s.spawn);
    v.Section("synthetic", s.synthetic);
  }
};

}  // namespace mmrl::sim
