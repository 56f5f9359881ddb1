#include "sim/sim_config.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "sim/opponent.h"

namespace mmrl::sim {
namespace {

void RequirePositive(const char* key, double v) {
  if (!(v > 0.0) || !std::isfinite(v)) throw std::invalid_argument(fmt::format("{}: expected a number > 0, got {}", key, v));
}
void RequireNonNegative(const char* key, double v) {
  if (!(v >= 0.0) || !std::isfinite(v)) throw std::invalid_argument(fmt::format("{}: expected a number >= 0, got {}", key, v));
}
void RequireAtLeast(const char* key, int v, int lo) {
  if (v < lo) throw std::invalid_argument(fmt::format("{}: expected an integer >= {}, got {}", key, lo, v));
}
void RequireBand(const char* key_min, const char* key_max, double lo, double hi, double limit) {
  if (!(lo >= 0.0 && lo <= limit)) {
    throw std::invalid_argument(fmt::format("{}: expected a number in [0, field.length = {}], got {}", key_min, limit, lo));
  }
  if (!(hi >= lo && hi <= limit)) {
    throw std::invalid_argument(fmt::format("{}: expected a number in [{}, field.length = {}], got {}", key_max, lo, limit, hi));
  }
}

}  // namespace

int TrialSpec::SwitchSteps() const {
  return std::max(1, static_cast<int>(std::lround(opponent.switch_period / episode.control_period)));
}

void TrialSpec::Validate() const {
  RequirePositive("field.width", field.width);
  RequirePositive("field.length", field.length);
  RequirePositive("field.wall_thickness", field.wall_thickness);
  RequirePositive("robot.half_length", robot.half_length);
  RequirePositive("robot.half_width", robot.half_width);
  RequirePositive("robot.density", robot.density);
  RequirePositive("robot.wheel_base", robot.wheel_base);
  RequirePositive("robot.max_wheel_force", robot.max_wheel_force);
  RequireNonNegative("robot.linear_damping", robot.linear_damping);
  RequireNonNegative("robot.angular_damping", robot.angular_damping);
  RequirePositive("robot.catch_depth", robot.catch_depth);
  RequirePositive("robot.catch_half_width", robot.catch_half_width);
  if (robot.wheel_levels.empty()) throw std::invalid_argument("robot.wheel_levels: expected at least one level");
  for (double l : robot.wheel_levels) {
    if (!(l >= -1.0 && l <= 1.0)) throw std::invalid_argument(fmt::format("robot.wheel_levels: expected levels in [-1, 1], got {}", l));
  }
  RequirePositive("ball.radius", ball.radius);
  RequirePositive("ball.density", ball.density);
  RequireNonNegative("ball.linear_damping", ball.linear_damping);
  if (!(ball.restitution >= 0.0 && ball.restitution <= 1.0)) {
    throw std::invalid_argument(fmt::format("ball.restitution: expected a number in [0, 1], got {}", ball.restitution));
  }
  RequirePositive("opponent.half_size", opponent.half_size);
  RequirePositive("opponent.density", opponent.density);
  RequirePositive("opponent.speed", opponent.speed);
  RequirePositive("opponent.switch_period", opponent.switch_period);
  if (opponent.behaviours.empty()) throw std::invalid_argument("opponent.behaviours: expected at least one behaviour");
  for (const auto& name : opponent.behaviours) {
    if (!IsKnownBehaviour(name)) {
      throw std::invalid_argument(fmt::format("opponent.behaviours: unknown behaviour '{}', expected one of {}", name,
                                              KnownBehaviourNames()));
    }
  }
  RequireAtLeast("camera.sectors", camera.sectors, 1);
  RequirePositive("camera.mirror_scale", camera.mirror_scale);
  if (camera.ring_edges.empty()) throw std::invalid_argument("camera.ring_edges: expected at least one edge");
  for (std::size_t i = 0; i < camera.ring_edges.size(); ++i) {
    const double e = camera.ring_edges[i];
    const double prev = i == 0 ? 0.0 : camera.ring_edges[i - 1];
    if (!(e > prev && e < 1.0)) {
      throw std::invalid_argument(fmt::format("camera.ring_edges: expected increasing image radii in (0, 1), got {}", e));
    }
  }
  RequirePositive("episode.control_period", episode.control_period);
  RequireAtLeast("episode.substeps", episode.substeps, 1);
  RequireAtLeast("episode.max_steps", episode.max_steps, 1);
  RequireAtLeast("episode.velocity_iterations", episode.velocity_iterations, 1);
  RequireAtLeast("episode.position_iterations", episode.position_iterations, 1);
  RequireBand("spawn.robot_y_min", "spawn.robot_y_max", spawn.robot_y_min, spawn.robot_y_max, field.length);
  RequireBand("spawn.opponent_y_min", "spawn.opponent_y_max", spawn.opponent_y_min, spawn.opponent_y_max, field.length);
  RequireBand("spawn.ball_y_min", "spawn.ball_y_max", spawn.ball_y_min, spawn.ball_y_max, field.length);
  RequireNonNegative("spawn.heading_spread", spawn.heading_spread);
  RequireNonNegative("spawn.min_gap", spawn.min_gap);
  const double widest = 2.0 * std::max({robot.half_length, robot.half_width, opponent.half_size, ball.radius});
  if (widest + 2.0 * spawn.min_gap >= field.width) {
    throw std::invalid_argument(fmt::format("field.width: {} m leaves no room for bodies {} m wide", field.width, widest));
  }
}

}  // namespace mmrl::sim
