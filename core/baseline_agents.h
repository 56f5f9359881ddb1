// Sanity baselines that need no learning: uniform random actions, and a scripted chaser.
#pragma once

#include "core/action_set.h"
#include "core/agent.h"
#include "core/decision_clock.h"

namespace mmrl::core {

/// A uniformly random action, held by a DecisionRule: `hold` control steps (the lower bound with
/// hold = 1; the exploration policy with a longer hold, so random motion covers more of the field),
/// or until the observed state changes (rule.max_hold > 0: the exploration policy of decisions at
/// state changes, core/decision_clock.h).
class RandomAgent final : public Agent {
 public:
  explicit RandomAgent(int num_actions, int hold = 1) : RandomAgent(num_actions, DecisionRule{hold, 0}) {}
  /// `num_actions` >= 1, rule.every >= 1, rule.max_hold >= 0 (std::invalid_argument).
  RandomAgent(int num_actions, DecisionRule rule);
  void Reset(const Observation&) override { clock_.Reset(); }
  int Act(const Observation& obs, Rng& rng) override;
  std::unique_ptr<Agent> Fresh() const override { return std::make_unique<RandomAgent>(num_actions_, clock_.Rule()); }

 private:
  int num_actions_;
  DecisionClock clock_;
  int action_ = 0;
};

/// Drives at the ball: turns on the spot towards the ball's true bearing (the camera centroid
/// before discretisation), goes straight when it is within `aim_rad` ahead; ignores the opponent.
class ChaserAgent final : public Agent {
 public:
  ChaserAgent(const ActionSet& actions, double aim_rad = 0.3);
  void Reset(const Observation&) override {}
  int Act(const Observation& obs, Rng& rng) override;
  std::unique_ptr<Agent> Fresh() const override { return std::make_unique<ChaserAgent>(*this); }

 private:
  double aim_;
  int forward_, left_, right_;
};

}  // namespace mmrl::core
