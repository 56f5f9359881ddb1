#include "sim/sim_config.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include <fmt/format.h>

#include "sim/soccer_world.h"
#include "sim/world.h"

namespace mmrl::sim {
namespace {

void RequireBand(const std::string& key_min, const std::string& key_max, double lo, double hi, double limit) {
  if (!(lo <= limit)) {
    throw ParameterError(key_min, fmt::format("expected a number in [0, field.length = {}], got {}", limit, lo));
  }
  if (!(hi >= lo && hi <= limit)) {
    throw ParameterError(key_max, fmt::format("expected a number in [{}, field.length = {}], got {}", lo, limit, hi));
  }
}

// Spawns drawn by a fixed probe seed when the settings are checked: if the sampler cannot place
// the bodies for these, the settings are refused before any trial runs (and could hang).
constexpr int kSpawnProbes = 64;
constexpr std::uint64_t kSpawnProbeSeed = 0x5350415750524F42ULL;  // "SPAWPROB"

}  // namespace

int TrialSpec::SwitchSteps() const {
  // Clamped before rounding: a period of more than INT_MAX steps means "never switch"; converting
  // it to int would wrap (1e8 s gave 1 step: a switch every step).
  const double steps = std::round(opponent.switch_period / episode.control_period);
  if (!(steps < static_cast<double>(std::numeric_limits<int>::max()))) return std::numeric_limits<int>::max();
  return std::max(1, static_cast<int>(steps));
}

void TrialSpec::Validate() const {
  CheckFields(*this);
  if (const WorldRow* row = FindWorld(world); row->validate != nullptr) row->validate(*this);  // known: CheckFields
  if (opponent.at_wall == "wrap" &&
      std::find(opponent.behaviours.begin(), opponent.behaviours.end(), "block") != opponent.behaviours.end()) {
    // block drives towards the ball's x: a ball near a side wall would keep it crossing and re-entering
    throw ParameterError(std::vector<std::string>{"opponent.at_wall", "opponent.behaviours"},
                         "at_wall: wrap is for behaviours that move one way; block follows the ball and would "
                         "re-enter again and again while the ball lies near a side wall");
  }
  RequireBand("spawn.robot_y_min", "spawn.robot_y_max", spawn.robot_y_min, spawn.robot_y_max, field.length);
  RequireBand("spawn.opponent_y_min", "spawn.opponent_y_max", spawn.opponent_y_min, spawn.opponent_y_max, field.length);
  RequireBand("spawn.ball_y_min", "spawn.ball_y_max", spawn.ball_y_min, spawn.ball_y_max, field.length);
  const double widest = 2.0 * std::max({robot.half_length, robot.half_width, opponent.half_size, ball.radius});
  if (widest + 2.0 * spawn.min_gap >= field.width) {
    throw ParameterError(std::vector<std::string>{"field.width", "spawn.min_gap"},
                         fmt::format("{} m leaves no room for bodies {} m wide with spawn.min_gap = {} m on each side",
                                     field.width, widest, spawn.min_gap));
  }
  const SpawnRegions regions = SpawnRegionsOf(*this);
  const std::pair<const SpawnRegions::Box*, const char*> boxes[] = {
      {&regions.robot, "robot"}, {&regions.opponent, "opponent"}, {&regions.ball, "ball"}};
  for (const auto& [box, body] : boxes) {
    if (box->Empty()) {
      if (box == &regions.opponent && box->x_lo > box->x_hi && spawn.opponent_side_margin > 0.0 &&
          box->x_lo - spawn.opponent_side_margin <= box->x_hi + spawn.opponent_side_margin) {
        throw ParameterError(
            std::vector<std::string>{"spawn.opponent_side_margin", "field.width"},
            fmt::format("spawn.opponent_side_margin = {} m leaves the opponent no room between the side "
                        "walls of a {} m field",
                        spawn.opponent_side_margin, field.width));
      }
      throw ParameterError({fmt::format("spawn.{}_y_min", body), fmt::format("spawn.{}_y_max", body), "spawn.min_gap"},
                           fmt::format("the {} start band leaves no room for its body ({:.3f} m from each wall)", body,
                                       box->radius + spawn.min_gap));
    }
  }
  for (int i = 0; i < 3; ++i) {
    for (int j = i + 1; j < 3; ++j) {
      const auto& a = *boxes[i].first;
      const auto& b = *boxes[j].first;
      const double need = a.radius + b.radius + spawn.min_gap;
      if (MaxDistance(a, b) < need) {
        throw ParameterError(
            {fmt::format("spawn.{}_y_min", boxes[i].second), fmt::format("spawn.{}_y_max", boxes[i].second),
             fmt::format("spawn.{}_y_min", boxes[j].second), fmt::format("spawn.{}_y_max", boxes[j].second),
             "spawn.min_gap", "field.width"},
            fmt::format("{} and {} can never start {:.3f} m apart (centre to centre) in these bands", boxes[i].second,
                        boxes[j].second, need));
      }
    }
  }
  for (int k = 0; k < kSpawnProbes; ++k) {
    core::Rng rng(core::SplitMix64(kSpawnProbeSeed + static_cast<std::uint64_t>(k)));
    if (!TrySampleSpawn(*this, rng, kSpawnAttempts)) {
      throw ParameterError(
          {"spawn.robot_y_min", "spawn.opponent_y_min", "spawn.ball_y_min", "spawn.min_gap", "field.width"},
          fmt::format("robot, opponent and ball could not be placed {} m apart in {} draws; widen the "
                      "start bands or the field, or lower spawn.min_gap",
                      spawn.min_gap, kSpawnAttempts));
    }
  }
}

}  // namespace mmrl::sim
