#include "core/learned_agents.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "common/check.h"
#include "solver/value_iteration.h"

namespace mmrl::core {
namespace {

const std::shared_ptr<const LearnedSystem>& Checked(const std::shared_ptr<const LearnedSystem>& system, AgentKind kind,
                                                    int fixed_module, const ActingSettings& acting) {
  if (!system) throw std::invalid_argument("ModuleAgent: no learned system");
  if (system->modules.empty()) throw std::invalid_argument("ModuleAgent: the system has no modules");
  if (acting.decision_steps < 1 || system->max_hold < 0) {
    throw std::invalid_argument("ModuleAgent: decision_steps " + std::to_string(acting.decision_steps) +
                                " and max_hold " + std::to_string(system->max_hold) +
                                " out of range, expected >= 1 and >= 0");
  }
  if (static_cast<int>(system->modules.size()) != system->map.Modules()) {
    throw std::invalid_argument("ModuleAgent: the system's modules do not match its module map");
  }
  if (kind == AgentKind::kFixed && (fixed_module < 0 || fixed_module >= system->map.Modules())) {
    throw std::invalid_argument("ModuleAgent: fixed module " + std::to_string(fixed_module) + " out of range");
  }
  return system;
}

}  // namespace

std::shared_ptr<const GreedyTables> MakeGreedyTables(const LearnedSystem& sys) {
  auto tables = std::make_shared<GreedyTables>();
  const auto add = [&](const Eigen::MatrixXd& Q) {
    std::vector<int> best(static_cast<std::size_t>(Q.rows()));
    for (int s = 0; s < Q.rows(); ++s) best[static_cast<std::size_t>(s)] = solver::GreedyAction(Q, s);
    tables->push_back(std::move(best));
  };
  for (const auto& m : sys.modules) add(m.Q);
  add(sys.pooled.Q);
  return tables;
}

ModuleAgent::ModuleAgent(std::shared_ptr<const LearnedSystem> system, AgentKind kind, ActingSettings acting,
                         int fixed_module)
    : ModuleAgent(Checked(system, kind, fixed_module, acting), kind, fixed_module, acting,
                  MakeGreedyTables(*Checked(system, kind, fixed_module, acting))) {}

ModuleAgent::ModuleAgent(std::shared_ptr<const LearnedSystem> system, AgentKind kind, int fixed_module,
                         ActingSettings acting, std::shared_ptr<const GreedyTables> greedy)
    : system_(std::move(system)),
      greedy_(std::move(greedy)),
      kind_(kind),
      fixed_module_(fixed_module),
      acting_(std::move(acting)),
      clock_(system_->Decisions(acting_.decision_steps)) {
  if (kind_ == AgentKind::kMultiModule) {
    acting_.gate.Validate();
    joint_signal_ = acting_.gate.signal == "joint";
    qmdp_ = acting_.gate.act == "qmdp";
    if (joint_signal_ && !system_->ball) {
      throw std::invalid_argument("ModuleAgent: gate.signal 'joint' needs the system's ball model");
    }
    for (const auto& m : system_->modules) {
      if (qmdp_ && (m.Q.rows() != system_->modules[0].Q.rows() || m.Q.cols() != system_->modules[0].Q.cols())) {
        throw std::invalid_argument("ModuleAgent: gate.act 'qmdp' needs every module's Q of one shape");
      }
    }
    gate_ = MakeGate(system_->map.Modules(), acting_.gate, system_->gate_context);
  }
  p_.assign(system_->modules.size(), 0.0);
  held_log_p_.assign(system_->modules.size(), 0.0);
  q_.assign(static_cast<std::size_t>(system_->modules[0].Q.cols()), 0.0);
}

int ModuleAgent::Greedy(int module, int s) const {
  const std::vector<int>& best = (*greedy_)[module < 0 ? greedy_->size() - 1 : static_cast<std::size_t>(module)];
  MMRL_VALIDATE(s >= 0 && s < static_cast<int>(best.size()));
  return best[static_cast<std::size_t>(s)];
}

std::span<const double> ModuleAgent::Gates() const {
  if (gates_stale_) {
    gate_->NormalisedInto(gates_);
    gates_stale_ = false;
  }
  return gates_;
}

void ModuleAgent::Reset(const Observation& first) {
  if (gate_) gate_->Reset();
  previous_ = first;
  previous_action_ = -1;
  clock_.Reset();
  std::fill(held_log_p_.begin(), held_log_p_.end(), 0.0);
  held_frames_ = 0;
  active_ = kind_ == AgentKind::kFixed ? fixed_module_ : 0;
  gates_.clear();
  gates_stale_ = false;
}

int ModuleAgent::Act(const Observation& obs, Rng&) {
  const LearnedSystem& sys = *system_;
  const int s = StateOf(sys.cells, obs);
  const bool decide = clock_.Decide(obs);
  int action = previous_action_;
  if (kind_ == AgentKind::kMultiModule) {
    action = ActGated(obs, s, decide);
  } else {
    switch (kind_) {
      case AgentKind::kOneModule:
        active_ = -1;
        break;
      case AgentKind::kOracle:
        active_ = sys.map.ModuleOf(obs.true_behaviour);
        break;
      case AgentKind::kFixed:
        active_ = fixed_module_;
        break;
      case AgentKind::kMultiModule:
        break;
    }
    if (decide) action = Greedy(active_, s);  // active_ -1: the pooled module
  }
  previous_ = obs;
  previous_action_ = action;
  return action;
}

int ModuleAgent::ActGated(const Observation& obs, int s, bool decide) {
  const LearnedSystem& sys = *system_;
  if (previous_action_ >= 0) {
    // The ball factor is the same for every module; with signal "opponent" it is exactly 1.
    const double ball = joint_signal_ ? sys.ball->Prob(previous_.ball_cell, previous_action_, obs.ball_cell) : 1.0;
    const int context = ContextOf(sys.cells, previous_);
    for (std::size_t i = 0; i < sys.modules.size(); ++i) {
      p_[i] = ball * sys.modules[i].opponent->Prob(context, previous_action_, obs.opp_cell);
    }
    if (!clock_.Rule().AtChanges()) {
      gate_->Observe(p_);
    } else {  // the hold's probability is the product over its steps; scored when it ends
      for (std::size_t i = 0; i < p_.size(); ++i) held_log_p_[i] += std::log(p_[i]);
      ++held_frames_;
      if (decide) {
        gate_->ObserveHeld(held_log_p_, held_frames_);
        std::fill(held_log_p_.begin(), held_log_p_.end(), 0.0);
        held_frames_ = 0;
      }
    }
  }
  active_ = gate_->Selected();
  gates_stale_ = true;  // normalised only when read (the per-step diagnostics, QMDP)
  if (!decide) return previous_action_;
  if (!qmdp_) return Greedy(active_, s);
  Gates();
  // QMDP: the action best on average over the belief, as if the module became known after this
  // step. Ties go to the lowest action, as in GreedyAction.
  std::fill(q_.begin(), q_.end(), 0.0);
  for (std::size_t i = 0; i < sys.modules.size(); ++i) {
    const Eigen::MatrixXd& Q = sys.modules[i].Q;
    MMRL_VALIDATE(s >= 0 && s < Q.rows());
    for (std::size_t a = 0; a < q_.size(); ++a) q_[a] += gates_[i] * Q(s, static_cast<Eigen::Index>(a));
  }
  return ArgMaxFirst(q_);
}

std::unique_ptr<Agent> ModuleAgent::Fresh() const {
  return std::unique_ptr<Agent>(new ModuleAgent(system_, kind_, fixed_module_, acting_, greedy_));
}

}  // namespace mmrl::core
