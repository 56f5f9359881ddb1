#include "core/baseline_agents.h"

#include <cmath>
#include <stdexcept>

namespace mmrl::core {

RandomAgent::RandomAgent(int num_actions, DecisionRule rule) : num_actions_(num_actions), clock_(rule) {
  if (num_actions < 1) throw std::invalid_argument("RandomAgent: num_actions must be >= 1");
  if (rule.every < 1 || rule.max_hold < 0) {
    throw std::invalid_argument("RandomAgent: hold must be >= 1 and max_hold >= 0");
  }
}

int RandomAgent::Act(const Observation& obs, Rng& rng) {
  if (clock_.Decide(obs)) action_ = rng.Index(num_actions_);
  return action_;
}

ChaserAgent::ChaserAgent(const ActionSet& actions, double aim_rad)
    : aim_(aim_rad),
      forward_(actions.Nearest(1.0, 1.0)),
      left_(actions.Nearest(-1.0, 1.0)),
      right_(actions.Nearest(1.0, -1.0)) {}

int ChaserAgent::Act(const Observation& obs, Rng&) {
  const double bearing = obs.ball_bearing.Radians();
  if (std::abs(bearing) <= aim_) return forward_;
  return bearing > 0.0 ? left_ : right_;  // bearing counter-clockwise positive
}

}  // namespace mmrl::core
