#include "sim/spawn.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace mmrl::sim {
namespace {

double Distance(Vec2 a, Vec2 b) { return std::hypot(a.x - b.x, a.y - b.y); }

SpawnRegions::Box BoxOf(const TrialSpec& spec, double r, double y_min, double y_max, double side_margin = 0.0) {
  const double g = spec.spawn.min_gap;
  return {r + g + side_margin, spec.field.width - r - g - side_margin, std::max(y_min, r + g),
          std::min(y_max, spec.field.length - r - g), r};
}

}  // namespace

SpawnRegions SpawnRegionsOf(const TrialSpec& spec) {
  const auto& s = spec.spawn;
  SpawnRegions out;
  out.robot = BoxOf(spec, std::hypot(spec.robot.half_length, spec.robot.half_width), s.robot_y_min, s.robot_y_max);
  out.opponent = BoxOf(spec, spec.opponent.half_size * std::numbers::sqrt2, s.opponent_y_min, s.opponent_y_max,
                       s.opponent_side_margin);
  out.ball = BoxOf(spec, spec.ball.radius, s.ball_y_min, s.ball_y_max);
  return out;
}

double MaxDistance(const SpawnRegions::Box& a, const SpawnRegions::Box& b) {
  const double dx = std::max(std::abs(a.x_hi - b.x_lo), std::abs(b.x_hi - a.x_lo));
  const double dy = std::max(std::abs(a.y_hi - b.y_lo), std::abs(b.y_hi - a.y_lo));
  return std::hypot(dx, dy);
}

std::optional<Spawn> TrySampleSpawn(const TrialSpec& spec, core::Rng& rng, int max_attempts) {
  const SpawnRegions reg = SpawnRegionsOf(spec);
  const double gap = spec.spawn.min_gap;
  auto draw = [&](const SpawnRegions::Box& b) {
    return Vec2{rng.Uniform(b.x_lo, b.x_hi), rng.Uniform(b.y_lo, b.y_hi)};
  };
  for (int attempt = 0; attempt < max_attempts; ++attempt) {
    Spawn out;
    const Vec2 robot = draw(reg.robot);
    out.robot = {robot.x, robot.y,
                 0.5 * std::numbers::pi + rng.Uniform(-spec.spawn.heading_spread, spec.spawn.heading_spread)};
    out.opponent = draw(reg.opponent);
    out.ball = draw(reg.ball);
    if (Distance(robot, out.opponent) < reg.robot.radius + reg.opponent.radius + gap) continue;
    if (Distance(robot, out.ball) < reg.robot.radius + reg.ball.radius + gap) continue;
    if (Distance(out.ball, out.opponent) < reg.opponent.radius + reg.ball.radius + gap) continue;
    return out;
  }
  return std::nullopt;
}

}  // namespace mmrl::sim
