#include "app/record_store.h"

#include "bench/experiment/stages.h"

#include <chrono>
#include <stdexcept>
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

LocalRecords::~LocalRecords() {
  try {
    Tick(true);
  } catch (const std::exception&) {
    // The open batch is lost, as a crash would lose it; the store stays consistent.
  }
}

void LocalRecords::Writing() {
  if (group_.units > 1 && !store_.InBatch()) {
    store_.BeginBatch();
    batch_start_ = std::chrono::steady_clock::now();
    batched_ = 0;
  }
}

void LocalRecords::Wrote() {
  ++writes_;
  if (group_.units > 1 && ++batched_ >= group_.units) store_.CommitBatch();
}

void LocalRecords::Tick(bool force) {
  std::lock_guard lock(mutex_);
  if (!store_.InBatch()) return;
  const double age = std::chrono::duration<double>(std::chrono::steady_clock::now() - batch_start_).count();
  if (force || age >= group_.seconds) store_.CommitBatch();
}

long LocalRecords::Writes() {
  std::lock_guard lock(mutex_);
  return writes_;
}

void LocalRecords::SaveAgent(int point, int learn_seed, int agent_index, const records::AgentRecord& agent) {
  std::lock_guard lock(mutex_);
  Writing();
  records::AgentRecord row = agent;
  row.trials.clear();
  store_.WriteAgent(point, learn_seed, agent_index, row);
  if (agent.diagnostics) store_.WriteDiagnostics(point, learn_seed, agent.name, *agent.diagnostics);
  if (agent.stop) store_.WriteStop(point, learn_seed, agent.name, *agent.stop);
  store_.WriteTrials(point, learn_seed, agent.name, 0,
                     agent.trials);  // last, in one transaction: complete trials mean a complete unit
  Wrote();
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
  Writing();
  store_.WritePlans(point, seed.index, seed.plans);  // first: a learn-seed row means its plans are stored
  store_.WriteLearnSeed(point, seed);
  Wrote();
}

// Blobs belong to the whole sweep, not to a point: point -1 in the models table.
std::optional<std::string> LocalRecords::LoadBlob(int learn_seed, const std::string& key) {
  std::lock_guard lock(mutex_);
  return store_.ReadModel(-1, learn_seed, key);
}

void LocalRecords::SaveBlob(int learn_seed, const std::string& key, const std::string& bytes) {
  std::lock_guard lock(mutex_);
  Writing();
  store_.WriteModel(-1, learn_seed, key, bytes);
  Wrote();
}

void LocalRecords::SaveTrace(int point, int learn_seed, int agent_index, const records::AgentRecord& bare, int trial,
                             const std::vector<records::TraceRow>& rows) {
  std::lock_guard lock(mutex_);
  Writing();
  // Recorded before the unit's trials (WriteAgent again later is a replace), so traces of a unit cut
  // short are written again when it is rerun.
  store_.WriteAgent(point, learn_seed, agent_index, bare);
  store_.WriteTrace(point, learn_seed, bare.name, trial, rows);
  Wrote();
}

void LocalRecords::SaveUnit(const bench::UnitRow& unit) {
  std::lock_guard lock(mutex_);
  Writing();
  store_.WriteUnit(unit);
  Wrote();
}

bool LocalRecords::LearnSeedStored(int point, int learn_seed) {
  std::lock_guard lock(mutex_);
  return store_.LearnSeedStored(point, learn_seed);
}

long LocalRecords::StartQueue(const std::vector<bench::SweepPointConfig>& points, int ranks) {
  const std::vector<bench::PlannedUnit> plan = bench::PlanUnits(points);
  std::vector<bench::QueuedUnit> units;
  std::vector<bool> pending;
  std::vector<std::vector<int>> todo;
  for (const bench::PlannedUnit& u : plan) {
    const int k = u.key.learn_seed;
    std::vector<int> left;
    for (const int p : u.points) {
      const bench::SweepPointConfig& point = points[static_cast<std::size_t>(p)];
      const std::string& agent = u.key.agent;
      const bool stored =
          u.key.stage == bench::Stage::kExplore ? HasBlob(k, bench::ExperienceKey(point.config) + " held-out")
          : u.key.stage == bench::Stage::kLearn
              ? LearnSeedStored(point.index, k)
              : HasAgent(point.index, k, agent, bench::Adaptive(point.config, agent), point.config.eval.trials);
      if (!stored) left.push_back(p);
      if (u.key.stage == bench::Stage::kExplore) break;  // stored once for all its points
    }
    units.push_back({u.key.stage == bench::Stage::kExplore, u.system});
    pending.push_back(!left.empty());
    todo.push_back(std::move(left));
  }
  std::lock_guard lock(mutex_);
  queue_.emplace(units, pending, ranks);
  todo_ = std::move(todo);
  return queue_->Left();
}

std::optional<bench::HandedUnit> LocalRecords::NextUnit(int rank) {
  std::lock_guard lock(mutex_);
  if (!queue_) throw std::logic_error("LocalRecords::NextUnit: no queue was started");
  const std::optional<int> u = queue_->Next(rank);
  if (!u) return std::nullopt;
  return bench::HandedUnit{*u, todo_[static_cast<std::size_t>(*u)]};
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
