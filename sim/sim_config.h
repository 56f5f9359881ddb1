// Plain-data settings of the simulated soccer field (SI units). Defaults are the paper-inspired
// set-up documented in configs/paper.yaml; Validate() refuses out-of-range values.
#pragma once

#include <string>
#include <vector>

#include "core/action_set.h"
#include "core/cells.h"

namespace mmrl::sim {

/// The walled field, seen from above; the robot starts near y = 0 and the ball lies near y = length.
struct FieldConfig {
  double width = 3.0;            ///< m, along x, > 0
  double length = 4.0;           ///< m, along y, > 0
  double wall_thickness = 0.1;   ///< m, > 0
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
};

/// The ball: a light disc pushed by robot and opponent.
struct BallConfig {
  double radius = 0.05;          ///< m, > 0
  double density = 10.0;         ///< kg/m^2, > 0
  double linear_damping = 1.0;   ///< 1/s, rolling friction, >= 0
  double restitution = 0.3;      ///< [0, 1]
};

/// The opponent: a heavy box that follows one behaviour, switching after a fixed period.
struct OpponentConfig {
  double half_size = 0.15;        ///< m, > 0
  double density = 200.0;         ///< kg/m^2, > 0 (heavy: pushing it does not move it much)
  double speed = 0.4;             ///< m/s for the moving behaviours, > 0
  double switch_period = 2.0;     ///< s between behaviour draws, > 0
  std::vector<std::string> behaviours = {"stop", "left", "right"};  ///< names, see opponent.h
};

/// The omni-directional camera: bearing sectors x image-radius rings (see omni_camera.h).
struct CameraConfig {
  int sectors = 8;                                 ///< bearing sectors, >= 1
  double mirror_scale = 0.5;                       ///< m; image radius r = d / (d + mirror_scale), > 0
  std::vector<double> ring_edges = {0.4, 0.6, 0.75, 0.9};  ///< increasing image radii in (0, 1); last = visible limit

  /// The cell layout this camera produces.
  core::CellLayout Layout() const { return {sectors, static_cast<int>(ring_edges.size())}; }
};

/// Time stepping and episode length.
struct EpisodeConfig {
  double control_period = 0.033;  ///< s per action (the paper's 33 ms), > 0
  int substeps = 2;               ///< physics steps per control period, >= 1
  int max_steps = 300;            ///< control steps before a timeout, >= 1
  int velocity_iterations = 8;    ///< Box2D solver iterations, >= 1
  int position_iterations = 3;    ///< Box2D solver iterations, >= 1
};

/// Where things start: y bands (m from the robot's end wall) and the robot's heading spread.
struct SpawnConfig {
  double robot_y_min = 0.3, robot_y_max = 0.8;        ///< m
  double opponent_y_min = 1.6, opponent_y_max = 2.2;  ///< m
  double ball_y_min = 2.8, ball_y_max = 3.6;          ///< m
  double heading_spread = 0.5;   ///< rad; heading drawn in +y +- spread, >= 0
  double min_gap = 0.1;          ///< m of free space between any two bodies at the start, >= 0
};

/// Everything a trial needs to know about the world.
struct TrialSpec {
  FieldConfig field;
  RobotConfig robot;
  BallConfig ball;
  OpponentConfig opponent;
  CameraConfig camera;
  EpisodeConfig episode;
  SpawnConfig spawn;

  /// The robot's action set (the grid of wheel levels).
  core::ActionSet Actions() const { return core::ActionSet(robot.wheel_levels); }
  /// Control steps between opponent behaviour switches (rounded, >= 1).
  int SwitchSteps() const;
  /// Throws std::invalid_argument naming the first out-of-range field ("opponent.speed: ...").
  void Validate() const;
};

}  // namespace mmrl::sim
