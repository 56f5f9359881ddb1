// The agents of the experiment, built on planned modules (Q tables from value iteration):
//   multi-module: a gate (eq. 3 by default) picks the module whose opponent model best predicted
//                 the last T opponent transitions; that module's greedy action is taken
//                 (gate.act: qmdp instead weighs every module's Q by the normalised gates);
//   one-module:   one model of the pooled experience, one policy;
//   oracle:       always the module of the opponent's true current behaviour (via the ModuleMap);
//   fixed:        one module for the whole trial, no gate (a control).
// Every one of them decides by the system's DecisionRule (core/decision_clock.h) and holds the
// action in between. Every `decision_steps` steps: the gate still observes every step's transition
// with the action actually executed, and the module in control is updated every step; only the
// choice of action waits. At state changes (max_hold > 0): the gate observes one transition per
// decision, the whole hold, with each module's probability of it (the product over its steps), and
// the module in control changes only at decisions; the modules were planned for the same rule
// (a semi-MDP, solver/held_actions.h).
// The random and chaser baselines are in baseline_agents.h.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/agent.h"
#include "core/cells.h"
#include "core/decision_clock.h"
#include "core/forward_model.h"
#include "core/gate.h"
#include "core/module_map.h"

namespace mmrl::core {

/// A planned learning module: its opponent model (for the gate; over the layout's contexts) and
/// its action values (over CellLayout::States()).
struct PlannedModule {
  std::string name;  ///< the module's name ("stop", ...) or "pooled"
  std::shared_ptr<const CategoricalModel> opponent;
  Eigen::MatrixXd Q;   ///< S x A
  int iterations = 0;  ///< value-iteration sweeps
  bool converged = false;
};

/// Everything learned: the modules, which behaviour each stands for, and the one-module system.
struct LearnedSystem {
  CellLayout cells;
  ModuleMap map = ModuleMap::OnePerBehaviour({"default"});
  std::vector<PlannedModule> modules;            ///< index = module index of `map`
  PlannedModule pooled;                          ///< the one-module system
  std::shared_ptr<const CategoricalModel> ball;  ///< the shared ball model (gate.signal: joint)
  /// The shared law of the opponent model's context factors (core/context.h; none without
  /// factors). Shared by every module, like the ball's, so no gate signal includes it.
  std::shared_ptr<const ContextModel> context;
  GateContext gate_context;  ///< the task's switching structure, for gates that use it (filter)
  /// > 0: the modules were planned for decisions at state changes (a semi-MDP of holds): agents
  /// choose a new action when the state changes or after this many steps of holding; 0: off
  int max_hold = 0;

  /// The agents' decision rule, deciding every `decision_steps` steps unless at state changes.
  DecisionRule Decisions(int decision_steps) const { return {decision_steps, max_hold}; }
};

/// Each module's greedy action per state (solver::GreedyAction of its Q), the pooled module's
/// last: made once per agent prototype and shared by its Fresh() copies, so a decision is a
/// lookup instead of a walk across a row of a column-major Q.
using GreedyTables = std::vector<std::vector<int>>;
std::shared_ptr<const GreedyTables> MakeGreedyTables(const LearnedSystem& system);

/// Which agent to build.
enum class AgentKind { kMultiModule, kOneModule, kOracle, kFixed };

/// An agent acting greedily on planned modules.
class ModuleAgent final : public Agent {
 public:
  /// `fixed_module` is the module a kFixed agent uses (ignored otherwise); a kMultiModule agent
  /// gates by acting.gate. Checks the system and the settings (modules present and matching the
  /// map, a ball model for gate.signal: joint, decision_steps >= 1) before building anything:
  /// std::invalid_argument (ParameterError for bad gate settings).
  ModuleAgent(std::shared_ptr<const LearnedSystem> system, AgentKind kind, ActingSettings acting = {},
              int fixed_module = 0);
  void Reset(const Observation& first) override;
  int Act(const Observation& obs, Rng& rng) override;
  int ActiveModule() const override { return active_; }
  std::span<const double> Gates() const override;
  std::unique_ptr<Agent> Fresh() const override;
  /// The gate settings in force (used by kMultiModule only).
  const GateConfig& GateSettings() const { return acting_.gate; }

 private:
  /// Feeds the gate the transition previous_ -> obs (at state changes: the hold, when it ends
  /// here), picks the module; returns its action when `decide`, else the held one.
  int ActGated(const Observation& obs, int s, bool decide);

  /// The tables are made by the public constructor and shared by every Fresh() copy.
  ModuleAgent(std::shared_ptr<const LearnedSystem> system, AgentKind kind, int fixed_module, ActingSettings acting,
              std::shared_ptr<const GreedyTables> greedy);
  int Greedy(int module, int s) const;  // module -1: the pooled one

  std::shared_ptr<const LearnedSystem> system_;
  std::shared_ptr<const GreedyTables> greedy_;
  AgentKind kind_;
  int fixed_module_;
  ActingSettings acting_;
  bool joint_signal_ = false, qmdp_ = false;
  std::unique_ptr<Gate> gate_;  // multi-module only
  Observation previous_;
  int previous_action_ = -1;
  DecisionClock clock_;
  int active_ = 0;
  std::vector<double> p_, q_;
  mutable std::vector<double> gates_;  // the gate's normalised weights, made when asked (Gates(), QMDP)
  mutable bool gates_stale_ = false;
  std::vector<double> held_log_p_;  // at state changes: each module's log-probability of the hold so far
  int held_frames_ = 0;
};

}  // namespace mmrl::core
