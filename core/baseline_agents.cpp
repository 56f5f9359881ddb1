#include "core/baseline_agents.h"

#include <cmath>
#include <stdexcept>

namespace mmrl::core {

RandomAgent::RandomAgent(int num_actions, int hold) : num_actions_(num_actions), hold_(hold) {
  if (num_actions < 1) throw std::invalid_argument("RandomAgent: num_actions must be >= 1");
  if (hold < 1) throw std::invalid_argument("RandomAgent: hold must be >= 1");
}

int RandomAgent::Act(const Observation&, Rng& rng) {
  if (held_ == 0) action_ = rng.Index(num_actions_);
  held_ = (held_ + 1) % hold_;
  return action_;
}

RandomUntilChangeAgent::RandomUntilChangeAgent(int num_actions, int cap)
    : num_actions_(num_actions), cap_(cap), clock_({.every = 1, .change_cap = cap}) {
  if (num_actions < 1) throw std::invalid_argument("RandomUntilChangeAgent: num_actions must be >= 1");
  if (cap < 1) throw std::invalid_argument("RandomUntilChangeAgent: cap must be >= 1");
}

int RandomUntilChangeAgent::Act(const Observation& obs, Rng& rng) {
  if (clock_.Decide(obs)) action_ = rng.Index(num_actions_);
  return action_;
}

ChaserAgent::ChaserAgent(const ActionSet& actions, double aim_rad)
    : aim_(aim_rad),
      forward_(actions.Nearest(1.0, 1.0)),
      left_(actions.Nearest(-1.0, 1.0)),
      right_(actions.Nearest(1.0, -1.0)) {}

int ChaserAgent::Act(const Observation& obs, Rng&) {
  if (std::abs(obs.ball_bearing) <= aim_) return forward_;
  return obs.ball_bearing > 0.0 ? left_ : right_;  // bearing counter-clockwise positive
}

}  // namespace mmrl::core
