#include "core/shuffled_agent.h"

#include <stdexcept>
#include <string>

#include "common/check.h"
#include "solver/value_iteration.h"

namespace mmrl::core {
namespace {

const std::shared_ptr<const std::vector<ModuleRun>>& Checked(const std::shared_ptr<const LearnedSystem>& system,
                                                             const std::shared_ptr<const std::vector<ModuleRun>>& runs,
                                                             int decision_steps) {
  if (!system || system->modules.empty()) throw std::invalid_argument("ShuffledModuleAgent: no learned modules");
  if (decision_steps < 1 || system->max_hold < 0) {
    throw std::invalid_argument("ShuffledModuleAgent: decision_steps must be >= 1 and max_hold >= 0");
  }
  if (!runs || runs->empty()) throw std::invalid_argument("ShuffledModuleAgent: no gate runs to replay");
  for (const ModuleRun& r : *runs) {
    if (r.module < 0 || r.module >= static_cast<int>(system->modules.size()) || r.length < 1) {
      throw std::invalid_argument("ShuffledModuleAgent: bad run (module " + std::to_string(r.module) + ", length " +
                                  std::to_string(r.length) + ")");
    }
  }
  return runs;
}

}  // namespace

ShuffledModuleAgent::ShuffledModuleAgent(std::shared_ptr<const LearnedSystem> system,
                                         std::shared_ptr<const std::vector<ModuleRun>> runs, int decision_steps)
    : ShuffledModuleAgent(system, runs, decision_steps, system ? MakeGreedyTables(*system) : nullptr) {}

ShuffledModuleAgent::ShuffledModuleAgent(std::shared_ptr<const LearnedSystem> system,
                                         std::shared_ptr<const std::vector<ModuleRun>> runs, int decision_steps,
                                         std::shared_ptr<const GreedyTables> greedy)
    : system_(std::move(system)),
      runs_(Checked(system_, runs, decision_steps)),
      greedy_(std::move(greedy)),
      decision_steps_(decision_steps),
      clock_(system_->Decisions(decision_steps)) {}

void ShuffledModuleAgent::Reset(const Observation&) {
  active_ = 0;
  remaining_ = 0;
  clock_.Reset();
  action_ = -1;
}

int ShuffledModuleAgent::Act(const Observation& obs, Rng& rng) {
  if (remaining_ == 0) {
    const ModuleRun& run = (*runs_)[static_cast<std::size_t>(rng.Index(static_cast<int>(runs_->size())))];
    active_ = run.module;
    remaining_ = run.length;
  }
  --remaining_;
  const bool decide = clock_.Decide(obs);
  if (!decide) return action_;
  const std::vector<int>& best = (*greedy_)[static_cast<std::size_t>(active_)];
  const int s = StateOf(system_->cells, obs);
  MMRL_VALIDATE(s >= 0 && s < static_cast<int>(best.size()));
  action_ = best[static_cast<std::size_t>(s)];
  return action_;
}

std::unique_ptr<Agent> ShuffledModuleAgent::Fresh() const {
  return std::unique_ptr<Agent>(new ShuffledModuleAgent(system_, runs_, decision_steps_, greedy_));
}

}  // namespace mmrl::core
