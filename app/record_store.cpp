#include "app/record_store.h"

#include <chrono>
#include <thread>

namespace mmrl::app {

std::optional<records::AgentRecord> LocalRecords::LoadAgent(int point, int learn_seed, const std::string& agent,
                                                            bool adaptive, int trials) {
  std::lock_guard lock(mutex_);
  const std::optional<records::StopRecord> stop = adaptive ? store_.ReadStop(point, learn_seed, agent) : std::nullopt;
  if (adaptive && !stop) return std::nullopt;
  const int needed = stop ? stop->trials : trials;
  if (store_.TrialsDone(point, learn_seed, agent) < needed) return std::nullopt;
  records::AgentRecord a;
  a.name = agent;
  a.trials = store_.ReadTrials(point, learn_seed, agent);
  a.trials.resize(static_cast<std::size_t>(needed));
  a.diagnostics = store_.ReadDiagnostics(point, learn_seed, agent);
  a.stop = stop;
  return a;
}

bool LocalRecords::HasAgent(int point, int learn_seed, const std::string& agent, bool adaptive, int trials) {
  std::lock_guard lock(mutex_);
  const std::optional<records::StopRecord> stop = adaptive ? store_.ReadStop(point, learn_seed, agent) : std::nullopt;
  if (adaptive && !stop) return false;
  return store_.TrialsDone(point, learn_seed, agent) >= (stop ? stop->trials : trials);
}

void LocalRecords::SaveAgent(int point, int learn_seed, int agent_index, const records::AgentRecord& agent) {
  std::lock_guard lock(mutex_);
  records::AgentRecord row = agent;
  row.trials.clear();
  store_.WriteAgent(point, learn_seed, agent_index, row);
  if (agent.diagnostics) store_.WriteDiagnostics(point, learn_seed, agent.name, *agent.diagnostics);
  if (agent.stop) store_.WriteStop(point, learn_seed, agent.name, *agent.stop);
  store_.WriteTrials(point, learn_seed, agent.name, 0,
                     agent.trials);  // last, in one transaction: complete trials mean a complete unit
}

std::optional<records::LearnSeedRecord> LocalRecords::LoadLearnSeed(int point, int learn_seed) {
  std::lock_guard lock(mutex_);
  auto it = stored_.find(point);
  if (it == stored_.end()) it = stored_.emplace(point, store_.ReadPoint(point)).first;
  for (const auto& s : it->second.learn_seeds) {
    if (s.index != learn_seed) continue;
    if (s.plans.empty()) return std::nullopt;  // written by an older store, or cut short: store it again
    records::LearnSeedRecord bare = s;
    bare.agents.clear();
    return bare;
  }
  return std::nullopt;
}

void LocalRecords::SaveLearnSeed(int point, const records::LearnSeedRecord& seed) {
  std::lock_guard lock(mutex_);
  store_.WritePlans(point, seed.index, seed.plans);  // first: a learn-seed row means its plans are stored
  store_.WriteLearnSeed(point, seed);
}

// Blobs belong to the whole sweep, not to a point: point -1 in the models table.
std::optional<std::string> LocalRecords::LoadBlob(int learn_seed, const std::string& key) {
  std::lock_guard lock(mutex_);
  return store_.ReadModel(-1, learn_seed, key);
}

void LocalRecords::SaveBlob(int learn_seed, const std::string& key, const std::string& bytes) {
  std::lock_guard lock(mutex_);
  store_.WriteModel(-1, learn_seed, key, bytes);
}

void LocalRecords::SaveTrace(int point, int learn_seed, int agent_index, const records::AgentRecord& bare, int trial,
                             const std::vector<records::TraceRow>& rows) {
  std::lock_guard lock(mutex_);
  // Recorded before the unit's trials (WriteAgent again later is a replace), so traces of a unit cut
  // short are written again when it is rerun.
  store_.WriteAgent(point, learn_seed, agent_index, bare);
  store_.WriteTrace(point, learn_seed, bare.name, trial, rows);
}

void LocalRecords::SaveUnit(const bench::UnitRow& unit) {
  std::lock_guard lock(mutex_);
  store_.WriteUnit(unit);
}

bool LocalRecords::ClaimFor(const std::string& unit, int rank) {
  std::lock_guard lock(mutex_);
  return claims_.emplace(unit, rank).first->second == rank;
}

long LocalRecords::Claimed() {
  std::lock_guard lock(mutex_);
  return static_cast<long>(claims_.size());
}

namespace {
// Polls `load` until it yields: 2 ms at first, doubling to 50 ms (an exploration takes seconds).
template <class T, class F>
std::optional<T> Poll(F load) {
  auto wait = std::chrono::milliseconds(2);
  for (;;) {
    if (std::optional<T> v = load()) return v;
    std::this_thread::sleep_for(wait);
    wait = std::min(wait * 2, std::chrono::milliseconds(50));
  }
}
}  // namespace

std::optional<records::AgentRecord> SharedRecords::AwaitAgent(int point, int learn_seed, const std::string& agent,
                                                              bool adaptive, int trials) {
  return Poll<records::AgentRecord>([&] { return inner_.LoadAgent(point, learn_seed, agent, adaptive, trials); });
}

std::optional<std::string> SharedRecords::AwaitBlob(int learn_seed, const std::string& key) {
  return Poll<std::string>([&] { return inner_.LoadBlob(learn_seed, key); });
}

}  // namespace mmrl::app
