// The shuffled-gate control: modules chosen independently of the observations, with the gate's
// own module frequencies and dwell times. It replays runs (module, length) drawn uniformly from
// the runs the gated agent produced, one after another, so in the long run each module holds
// control for the same share of steps as under the gate, for stretches of the same lengths, but
// never because of what the opponent did. If it scores as well as the gate, the gate's choices
// carry no information the policy can use. Its draws come from the trial's own random stream,
// which also draws the opponent's later behaviours, so (as for the random agent) its pairing with
// the other agents holds for the start positions and the first behaviour, not for later switches.
#pragma once

#include <memory>
#include <vector>

#include "core/agent.h"
#include "core/learned_agents.h"

namespace mmrl::core {

/// A stretch of consecutive control steps under one module.
struct ModuleRun {
  int module = 0;
  int length = 1;  ///< control steps, >= 1
};

/// Acts greedily on the module of the current replayed run.
class ShuffledModuleAgent final : public Agent {
 public:
  /// `runs` non-empty, every module index valid for `system`, every length >= 1, decision_steps
  /// (eval.decision_steps) >= 1 and the system's max_hold >= 0 (std::invalid_argument).
  ShuffledModuleAgent(std::shared_ptr<const LearnedSystem> system, std::shared_ptr<const std::vector<ModuleRun>> runs,
                      int decision_steps = 1);
  void Reset(const Observation& first) override;
  /// Draws a new run from `rng` whenever the current one is used up (the trial's own stream);
  /// runs advance every step, the action changes only at decisions (the system's rule).
  int Act(const Observation& obs, Rng& rng) override;
  int ActiveModule() const override { return active_; }
  std::unique_ptr<Agent> Fresh() const override;

 private:
  ShuffledModuleAgent(std::shared_ptr<const LearnedSystem> system, std::shared_ptr<const std::vector<ModuleRun>> runs,
                      int decision_steps, std::shared_ptr<const GreedyTables> greedy);

  std::shared_ptr<const LearnedSystem> system_;
  std::shared_ptr<const std::vector<ModuleRun>> runs_;
  std::shared_ptr<const GreedyTables> greedy_;  // shared by Fresh() copies
  int decision_steps_ = 1;
  int active_ = 0;
  int remaining_ = 0;
  DecisionClock clock_;  // the decision rule
  int action_ = -1;      // the action held until the next decision
};

}  // namespace mmrl::core
