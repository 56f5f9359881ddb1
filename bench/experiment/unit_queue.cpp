#include "bench/experiment/unit_queue.h"

#include <map>
#include <stdexcept>
#include <string>
#include <tuple>

#include "bench/experiment/agent_registry.h"
#include "bench/experiment/stages.h"

namespace mmrl::bench {

std::vector<PlannedUnit> PlanUnits(const std::vector<SweepPointConfig>& points) {
  std::vector<PlannedUnit> plan;
  if (points.empty()) return plan;
  std::map<std::tuple<int, int, std::uint64_t, std::string, bool>, int> index;  // (stage, seed, key, agent, adaptive)
  std::map<std::pair<int, std::uint64_t>, int> systems;                         // (seed, learn key) -> system
  auto add = [&](const UnitKey& key, int pi) {
    const auto id = std::make_tuple(static_cast<int>(key.stage), key.learn_seed, key.key, key.agent, key.adaptive);
    auto [it, fresh] = index.emplace(id, static_cast<int>(plan.size()));
    if (fresh) {
      PlannedUnit u{key, {}, -1};
      if (key.stage != Stage::kExplore) {
        u.system = systems.emplace(std::make_pair(key.learn_seed, key.learn_key), static_cast<int>(systems.size()))
                       .first->second;
      }
      plan.push_back(std::move(u));
    }
    plan[static_cast<std::size_t>(it->second)].points.push_back(pi);
  };
  const int seeds = points.front().config.learn.seeds;
  for (int k = 0; k < seeds; ++k) {
    for (std::size_t pi = 0; pi < points.size(); ++pi) {
      const ExperimentConfig& config = points[pi].config;
      const std::uint64_t explore = StageKey(config, Stage::kExplore), learn = StageKey(config, Stage::kLearn);
      const int p = static_cast<int>(pi);
      add({Stage::kExplore, k, explore, 0, "", false}, p);
      add({Stage::kLearn, k, learn, learn, "", false}, p);
      for (const std::size_t i : EvaluationOrder(config)) {
        const std::string& name = config.eval.agents[i];
        add({Stage::kEvaluate, k, StageKey(config, Stage::kEvaluate, DependsOnGate(name)), learn, name,
             Adaptive(config, name)},
            p);
      }
    }
  }
  return plan;
}

UnitQueue::UnitQueue(const std::vector<QueuedUnit>& units, const std::vector<bool>& pending, int ranks)
    : held_(static_cast<std::size_t>(ranks < 1 ? 1 : ranks)) {
  if (pending.size() != units.size()) throw std::invalid_argument("UnitQueue: one pending flag per unit");
  for (std::size_t i = 0; i < units.size(); ++i) {
    const QueuedUnit& u = units[i];
    if (!u.explore && u.system < 0) throw std::invalid_argument("UnitQueue: a unit without its learned system");
    if (!u.explore && static_cast<std::size_t>(u.system) >= free_.size()) {
      free_.resize(static_cast<std::size_t>(u.system) + 1);
    }
    if (!pending[i]) continue;
    ++left_;
    if (u.explore)
      explores_.push_back(static_cast<int>(i));
    else
      free_[static_cast<std::size_t>(u.system)].push_back(static_cast<int>(i));
  }
  started_.assign(free_.size(), false);
}

int UnitQueue::Take(int system, int rank) {
  auto& q = free_[static_cast<std::size_t>(system)];
  const int u = q.front();
  q.pop_front();
  if (!started_[static_cast<std::size_t>(system)]) started_[static_cast<std::size_t>(system)] = true;
  auto& held = held_[static_cast<std::size_t>(rank)];
  if (std::find(held.begin(), held.end(), system) == held.end()) held.push_back(system);
  --left_;
  return u;
}

std::optional<int> UnitQueue::Next(int rank) {
  if (rank < 0 || static_cast<std::size_t>(rank) >= held_.size())
    throw std::invalid_argument("UnitQueue: no rank " + std::to_string(rank));
  if (!explores_.empty()) {
    const int u = explores_.front();
    explores_.pop_front();
    --left_;
    return u;
  }
  // Its own systems first (it holds them learned), dropping those with nothing left.
  auto& held = held_[static_cast<std::size_t>(rank)];
  for (auto it = held.begin(); it != held.end();) {
    if (!free_[static_cast<std::size_t>(*it)].empty()) return Take(*it, rank);
    it = held.erase(it);
  }
  // A system nobody has started: each rank learns systems of its own while there are any.
  for (; next_fresh_ < static_cast<int>(free_.size()); ++next_fresh_) {
    const auto s = static_cast<std::size_t>(next_fresh_);
    if (!started_[s] && !free_[s].empty()) return Take(next_fresh_, rank);
  }
  // Then help with the system that has the most units left.
  int best = -1;
  for (int s = 0; s < static_cast<int>(free_.size()); ++s) {
    if (!free_[static_cast<std::size_t>(s)].empty() &&
        (best < 0 || free_[static_cast<std::size_t>(s)].size() > free_[static_cast<std::size_t>(best)].size())) {
      best = s;
    }
  }
  if (best >= 0) return Take(best, rank);
  return std::nullopt;
}

}  // namespace mmrl::bench
