#include "core/learned_agents.h"

#include <stdexcept>

#include "common/check.h"
#include "solver/value_iteration.h"

namespace mmrl::core {
namespace {

const std::shared_ptr<const LearnedSystem>& Checked(const std::shared_ptr<const LearnedSystem>& system, AgentKind kind,
                                                    int fixed_module) {
  if (!system) throw std::invalid_argument("ModuleAgent: no learned system");
  if (system->modules.empty()) throw std::invalid_argument("ModuleAgent: the system has no modules");
  if (static_cast<int>(system->modules.size()) != system->map.Modules()) {
    throw std::invalid_argument("ModuleAgent: the system's modules do not match its module map");
  }
  if (kind == AgentKind::kFixed && (fixed_module < 0 || fixed_module >= system->map.Modules())) {
    throw std::invalid_argument("ModuleAgent: fixed module " + std::to_string(fixed_module) + " out of range");
  }
  return system;
}

}  // namespace

ModuleAgent::ModuleAgent(std::shared_ptr<const LearnedSystem> system, AgentKind kind, int fixed_module)
    : system_(Checked(system, kind, fixed_module)), kind_(kind), fixed_module_(fixed_module) {
  if (kind_ == AgentKind::kMultiModule) gate_ = MakeGate(system_->map.Modules(), system_->gate);
  p_.assign(system_->modules.size(), 0.0);
}

void ModuleAgent::Reset(const Observation& first) {
  if (gate_) gate_->Reset();
  previous_ = first;
  previous_action_ = -1;
  active_ = kind_ == AgentKind::kFixed ? fixed_module_ : 0;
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
      active_ = sys.map.ModuleOf(obs.true_behaviour);
      Q = &sys.modules[static_cast<std::size_t>(active_)].Q;
      break;
    case AgentKind::kFixed:
      active_ = fixed_module_;
      Q = &sys.modules[static_cast<std::size_t>(active_)].Q;
      break;
    case AgentKind::kMultiModule:
      if (previous_action_ >= 0) {
        for (std::size_t i = 0; i < sys.modules.size(); ++i) {
          p_[i] = sys.modules[i].opponent->Prob(previous_.opp_cell, previous_action_, obs.opp_cell);
        }
        gate_->Observe(p_);
      }
      active_ = gate_->Selected();
      gate_->NormalisedInto(gates_);  // per step: reuse the buffer
      Q = &sys.modules[static_cast<std::size_t>(active_)].Q;
      break;
  }
  const int s = JointState(obs.ball_cell, obs.opp_cell, sys.cells.Count());
  MMRL_VALIDATE(s >= 0 && s < Q->rows());
  const int action = solver::GreedyAction(*Q, s);
  previous_ = obs;
  previous_action_ = action;
  return action;
}

std::unique_ptr<Agent> ModuleAgent::Fresh() const { return std::make_unique<ModuleAgent>(system_, kind_, fixed_module_); }

}  // namespace mmrl::core
