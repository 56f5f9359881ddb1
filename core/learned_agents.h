// The agents of the experiment, built on planned modules (Q tables from value iteration):
//   multi-module: the gate of eq. 3 picks the module whose opponent model best predicted the
//                 last T opponent transitions; that module's greedy action is taken;
//   one-module:   one model of the pooled experience, one policy;
//   oracle:       always the module of the opponent's true current behaviour (upper bound).
// The random agent (lower bound) is in baseline_agents.h.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/agent.h"
#include "core/cells.h"
#include "core/forward_model.h"
#include "core/gate.h"

namespace mmrl::core {

/// A planned learning module: its opponent model (for the gate) and its action values.
struct PlannedModule {
  std::string name;                    ///< the behaviour it was assigned ("stop", ...) or "pooled"
  std::shared_ptr<const CategoricalModel> opponent;
  Eigen::MatrixXd Q;                   ///< S x A
  int iterations = 0;                  ///< value-iteration sweeps
  bool converged = false;
};

/// Everything learned: the modules (one per behaviour) and the one-module system.
struct LearnedSystem {
  CellLayout cells;
  std::vector<PlannedModule> modules;  ///< index = behaviour index
  PlannedModule pooled;                ///< the one-module system
  GateConfig gate;
};

/// Which agent to build.
enum class AgentKind { kMultiModule, kOneModule, kOracle };

/// An agent acting greedily on planned modules.
class ModuleAgent final : public Agent {
 public:
  ModuleAgent(std::shared_ptr<const LearnedSystem> system, AgentKind kind);
  void Reset(const Observation& first) override;
  int Act(const Observation& obs, Rng& rng) override;
  int ActiveModule() const override { return active_; }
  std::span<const double> Gates() const override { return gates_; }
  std::unique_ptr<Agent> Fresh() const override;

 private:
  std::shared_ptr<const LearnedSystem> system_;
  AgentKind kind_;
  Gate gate_;
  Observation previous_;
  int previous_action_ = -1;
  int active_ = 0;
  std::vector<double> p_, gates_;
};

}  // namespace mmrl::core
