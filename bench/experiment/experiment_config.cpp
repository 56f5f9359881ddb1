#include "bench/experiment/experiment_config.h"

#include <algorithm>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>

namespace mmrl::bench {

const std::vector<std::string>& KnownAgents() {
  static const std::vector<std::string> names = {"multi-module", "one-module", "oracle", "random"};
  return names;
}

sim::TrialSpec ExperimentConfig::ExplorationSpec() const {
  sim::TrialSpec s = spec;
  s.episode.max_steps = explore.max_steps;
  if (explore.spawn_anywhere) {
    const double L = s.field.length;
    s.spawn.robot_y_min = s.spawn.opponent_y_min = s.spawn.ball_y_min = 0.0;
    s.spawn.robot_y_max = s.spawn.opponent_y_max = s.spawn.ball_y_max = L;
    s.spawn.heading_spread = std::numbers::pi;
  }
  return s;
}

void ExperimentConfig::Validate() const {
  spec.Validate();
  auto at_least = [](const char* key, int v, int lo) {
    if (v < lo) throw std::invalid_argument(fmt::format("{}: expected an integer >= {}, got {}", key, lo, v));
  };
  at_least("explore.episodes", explore.episodes, 1);
  at_least("explore.max_steps", explore.max_steps, 1);
  at_least("explore.hold_steps", explore.hold_steps, 1);
  model.Validate();
  planner.Validate();
  gate.Validate();
  at_least("eval.trials", eval.trials, 1);
  if (eval.agents.empty()) throw std::invalid_argument("eval.agents: expected at least one agent");
  for (const auto& a : eval.agents) {
    if (std::find(KnownAgents().begin(), KnownAgents().end(), a) == KnownAgents().end()) {
      throw std::invalid_argument(
          fmt::format("eval.agents: unknown agent '{}', expected multi-module, one-module, oracle or random", a));
    }
  }
  if (std::count(eval.agents.begin(), eval.agents.end(), eval.agents.front()) > 1) {
    throw std::invalid_argument(fmt::format("eval.agents: '{}' is listed twice", eval.agents.front()));
  }
}

}  // namespace mmrl::bench
