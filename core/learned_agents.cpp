#include "core/learned_agents.h"

#include <stdexcept>

#include "solver/value_iteration.h"

namespace mmrl::core {

ModuleAgent::ModuleAgent(std::shared_ptr<const LearnedSystem> system, AgentKind kind)
    : system_(std::move(system)), kind_(kind), gate_(static_cast<int>(system_->modules.size()), system_->gate),
      p_(system_->modules.size(), 0.0) {
  if (system_->modules.empty()) throw std::invalid_argument("ModuleAgent: the system has no modules");
}

void ModuleAgent::Reset(const Observation& first) {
  gate_.Reset();
  previous_ = first;
  previous_action_ = -1;
  active_ = 0;
  gates_.clear();
}

int ModuleAgent::Act(const Observation& obs, Rng&) {
  const LearnedSystem& sys = *system_;
  const Eigen::MatrixXd* Q = &sys.pooled.Q;
  switch (kind_) {
    case AgentKind::kOneModule:
      active_ = -1;
      break;
    case AgentKind::kOracle:
      active_ = obs.true_behaviour;
      Q = &sys.modules.at(static_cast<std::size_t>(active_)).Q;
      break;
    case AgentKind::kMultiModule:
      if (previous_action_ >= 0) {
        for (std::size_t i = 0; i < sys.modules.size(); ++i) {
          p_[i] = sys.modules[i].opponent->Prob(previous_.opp_cell, previous_action_, obs.opp_cell);
        }
        gate_.Observe(p_);
      }
      active_ = gate_.Selected();
      gate_.NormalisedInto(gates_);  // per step: reuse the buffer
      Q = &sys.modules[static_cast<std::size_t>(active_)].Q;
      break;
  }
  const int action = solver::GreedyAction(*Q, JointState(obs.ball_cell, obs.opp_cell, sys.cells.Count()));
  previous_ = obs;
  previous_action_ = action;
  return action;
}

std::unique_ptr<Agent> ModuleAgent::Fresh() const { return std::make_unique<ModuleAgent>(system_, kind_); }

}  // namespace mmrl::core
