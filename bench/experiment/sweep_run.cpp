// RunSweep: every learning seed of every point, explored, learned and evaluated when a unit this
// process runs needs them, with stage caches (a unit of the same settings is run once) and the
// store (a unit stored is read back, not run). Under a store shared with other processes (MPI),
// the units a queue hands this process instead, one after another (unit_queue.h).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>
#include <tuple>

#include <fmt/format.h>

#include "bench/config/config_error.h"
#include "bench/experiment/agent_registry.h"
#include "bench/experiment/provenance.h"
#include "bench/experiment/sweep_runner.h"
#include "bench/experiment/unit_queue.h"
#include "bench/runner/threads.h"

namespace mmrl::bench {
namespace {

using Clock = std::chrono::steady_clock;
double Since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// A progress line over the whole sweep: units done, trials/s, time left.
class SweepProgress {
 public:
  SweepProgress(long total_trials, bool enabled) : total_(total_trials), enabled_(enabled), start_(Clock::now()) {}
  SweepProgress(const SweepProgress&) = delete;
  SweepProgress& operator=(const SweepProgress&) = delete;
  /// `trials` run or read back; `skipped` trials of the budget an adaptive unit did not need.
  void Add(long trials, int point, int points, int seed, int seeds, long skipped = 0) {
    done_ += trials;
    total_ -= skipped;
    if (!enabled_) return;
    const double s = Since(start_), rate = s > 0 ? static_cast<double>(done_) / s : 0.0;
    const double left = rate > 0 ? static_cast<double>(total_ - done_) / rate : 0.0;
    std::fprintf(stderr, "\rsweep: point %d/%d, learning seed %d/%d, %ld/%ld trials, %.0f trials/s, %.0f s left   ",
                 point + 1, points, seed + 1, seeds, done_, total_, rate, left);
    std::fflush(stderr);
  }
  ~SweepProgress() {
    if (enabled_) std::fprintf(stderr, "\n");
  }

 private:
  long total_, done_ = 0;
  bool enabled_;
  Clock::time_point start_;
};

// A unit's result, with the module runs it produced (GateRunsSource) for agents that replay them.
struct Evaluated {
  AgentRun run;
  std::shared_ptr<const std::vector<core::ModuleRun>> gate_runs;
};

using GateRuns = std::shared_ptr<const std::vector<core::ModuleRun>>;

std::string ExploreKeyText(std::uint64_t key) { return fmt::format("experience {:016x}", key); }

// The caches of one learning seed: nothing of seed k is reused by seed k + 1.
struct SeedCaches {
  std::map<std::uint64_t, ExploredSeed> explored;
  std::map<std::uint64_t, LearnedSeed> learned;
  // An evaluation is shared by units of the same settings, agent and budget rule (whether it
  // stops early can depend on the other agents listed: see Adaptive()).
  std::map<std::tuple<std::uint64_t, std::string, bool>, Evaluated> evaluated;
};

// The whole sweep: its points' results, the store, the progress line.
class SweepRun {
 public:
  SweepRun(const std::vector<SweepPointConfig>& points, const std::string& base_path, const RunOptions& options,
           SweepStore* store, int trace_trials);
  SweepResult Run();

  const std::vector<SweepPointConfig>& points;
  SweepStore* const store;
  const int trace_trials;
  const int seeds;
  RunOptions quiet;  ///< the options of every stage: one sweep line instead of a line per batch
  SweepResult out;
  SweepProgress progress;
  const bool shared;  ///< other processes share the store: a queue hands out the units

  /// Whether this process runs `unit` (a job-array shard runs its share; a handed unit is run).
  bool Claim(const UnitKey& unit) const { return store == nullptr || shared || store->Claim(unit); }
  /// Explores learning seed k of point pi and stores what it explored.
  ExploredSeed Explore(const ExperimentConfig& config, int k, std::size_t pi);

 private:
  void RunHanded();
  SeedCaches& CachesOf(int k);
  std::map<int, SeedCaches> caches_;  // shared: the learning seeds this process holds, at most a few
  std::deque<int> recent_;            // their seeds, least recently used first
  static long TotalTrials(const std::vector<SweepPointConfig>& points);
  // Explorations a self-assigning point needs keep their stream whichever point explores them
  // first, so a supervised point before a self point does not make it explore again.
  std::set<std::uint64_t> stream_keys_;
  Clock::time_point start_ = Clock::now();
};

// Learning seed k of point pi: what is stored is read back, what a unit this process runs needs
// is explored and learned (from the caches when another point made it), and the agents not yet
// stored are evaluated in evaluation order.
class PointSeed {
 public:
  PointSeed(SweepRun& sweep, SeedCaches& caches, int k, std::size_t pi);
  void Run();
  /// A handed learned system: learned (or from the caches) and its record stored for this point.
  void StoreLearning();
  /// A handed evaluation: run (or from the caches) and stored for this point.
  void StoreEvaluation(const std::string& agent);

 private:
  bool ReadStored();  // true when the unit is finished: nothing to learn or run
  const ExploredSeed& WithStream(ExploredSeed& e);
  const ExploredSeed& Explored();
  const LearnedSeed& Learned();
  void FillSeed();
  GateRuns ReplayedRuns();
  const AgentRun* BaselineRun();
  void EvaluateAgent(std::size_t i);

  SweepRun& sweep_;
  SeedCaches& caches_;
  const int k_;
  const std::size_t pi_;
  const ExperimentConfig& config_;
  const int point_;
  LearnSeedResult& seed_;
  std::vector<bool> done_;
  const std::uint64_t explore_key_, learn_key_;
  bool explore_asked_ = false, learn_asked_ = false;  // counts a reuse once per point
  GateRuns gate_runs_;
  const AgentRun* baseline_ = nullptr;  // the adaptive budget's baseline (evaluated first)
  std::optional<AgentRun> awaited_baseline_;
};

long SweepRun::TotalTrials(const std::vector<SweepPointConfig>& points) {
  long total = 0;
  for (const auto& p : points) {
    total += static_cast<long>(p.config.eval.agents.size()) * p.config.eval.trials * p.config.learn.seeds;
  }
  return total;
}

SweepRun::SweepRun(const std::vector<SweepPointConfig>& points_, const std::string& base_path,
                   const RunOptions& options, SweepStore* store_, int trace_trials_)
    : points(points_),
      store(store_),
      trace_trials(trace_trials_),
      seeds(points_.front().config.learn.seeds),
      quiet(options),
      progress(TotalTrials(points_), options.progress),
      shared(store_ != nullptr && store_->Shared()) {
  quiet.progress = false;
  const std::string revision = BuildRevision();
  for (const auto& p : points) {
    ExperimentResult r;
    r.config = p.config;
    r.config_path = base_path;
    r.config_dump = CanonicalDump(p.config);
    r.config_hash = HashText(r.config_dump);
    r.revision = revision;
    r.threads = EffectiveThreads(options.threads);
    const core::ModuleMap map = ModuleAssignment(p.config);
    r.modules = map.Names();
    r.module_of_behaviour = map.OfBehaviour();
    r.seeds.resize(static_cast<std::size_t>(seeds));
    out.points.push_back(std::move(r));
    if (p.config.learn.assignment == "self") stream_keys_.insert(StageKey(p.config, Stage::kExplore));
  }
}

ExploredSeed SweepRun::Explore(const ExperimentConfig& config, int k, std::size_t pi) {
  const std::uint64_t key = StageKey(config, Stage::kExplore);
  ExperimentConfig exploring = config;
  if (stream_keys_.count(key)) exploring.learn.assignment = "self";  // the same episodes, their order kept too
  ExploredSeed e = ExploreSeed(exploring, k, quiet);
  ++out.counts.explored;
  out.points[pi].explore_seconds += e.seconds;
  out.points[pi].seeds[static_cast<std::size_t>(k)].explore_seconds = e.seconds;
  if (store) {
    store->SaveBlob(k, ExploreKeyText(key) + " fitted", e.fitted->Serialize());
    if (e.stream) store->SaveBlob(k, ExploreKeyText(key) + " stream", e.stream->Serialize());  // before the marker
    store->SaveBlob(k, ExploreKeyText(key) + " held-out", e.heldout->Serialize());
    store->RecordUnit({{Stage::kExplore, k, key, 0, "", false}, points[pi].index, e.seconds, 0});
  }
  return e;
}

SweepResult SweepRun::Run() {
  if (shared) {
    RunHanded();
  } else {
    for (int k = 0; k < seeds; ++k) {
      SeedCaches caches;
      for (std::size_t pi = 0; pi < points.size(); ++pi) PointSeed(*this, caches, k, pi).Run();
    }
  }
  out.seconds = Since(start_);
  for (auto& p : out.points) p.total_seconds = p.explore_seconds + p.plan_seconds + p.eval_seconds;
  return std::move(out);
}

// A process holds the caches of a few learning seeds (a learned system and its explorations each);
// the queue hands a process units of the systems it holds where it can, so few are learned twice.
SeedCaches& SweepRun::CachesOf(int k) {
  constexpr std::size_t kHeld = 4;
  if (auto it = std::find(recent_.begin(), recent_.end(), k); it != recent_.end()) recent_.erase(it);
  recent_.push_back(k);
  if (recent_.size() > kHeld) {
    caches_.erase(recent_.front());
    recent_.pop_front();
  }
  return caches_[k];
}

// Shared: the units rank 0's queue hands this process, one at a time, each stored for the points
// it serves that the store lacks.
void SweepRun::RunHanded() {
  const std::vector<PlannedUnit> plan = PlanUnits(points);
  while (const std::optional<HandedUnit> handed = store->NextUnit()) {
    if (handed->index < 0 || static_cast<std::size_t>(handed->index) >= plan.size()) {
      throw std::runtime_error(fmt::format("sweep: handed unit {} of a plan of {}", handed->index, plan.size()));
    }
    const PlannedUnit& unit = plan[static_cast<std::size_t>(handed->index)];
    const int k = unit.key.learn_seed;
    SeedCaches& caches = CachesOf(k);
    for (const int p : handed->points) {
      if (p < 0 || static_cast<std::size_t>(p) >= points.size())
        throw std::runtime_error(fmt::format("sweep: handed point {} of {}", p, points.size()));
    }
    if (unit.key.stage == Stage::kExplore) {
      const auto pi = static_cast<std::size_t>(unit.points.front());
      if (!caches.explored.count(unit.key.key))
        caches.explored.emplace(unit.key.key, Explore(points[pi].config, k, pi));
      continue;
    }
    for (const int p : handed->points) {
      PointSeed seed(*this, caches, k, static_cast<std::size_t>(p));
      if (unit.key.stage == Stage::kLearn)
        seed.StoreLearning();
      else
        seed.StoreEvaluation(unit.key.agent);
    }
  }
}

PointSeed::PointSeed(SweepRun& sweep, SeedCaches& caches, int k, std::size_t pi)
    : sweep_(sweep),
      caches_(caches),
      k_(k),
      pi_(pi),
      config_(sweep.points[pi].config),
      point_(sweep.points[pi].index),
      seed_(sweep.out.points[pi].seeds[static_cast<std::size_t>(k)]),
      done_(config_.eval.agents.size(), false),
      explore_key_(StageKey(config_, Stage::kExplore)),
      learn_key_(StageKey(config_, Stage::kLearn)) {
  seed_.index = k;
  seed_.agents.resize(config_.eval.agents.size());
}

bool PointSeed::ReadStored() {
  SweepStore* store = sweep_.store;
  bool all_stored = store != nullptr;
  if (store) {
    for (std::size_t i = 0; i < config_.eval.agents.size(); ++i) {
      if (auto run = store->LoadRun(point_, k_, config_.eval.agents[i])) {
        seed_.agents[i] = std::move(*run);
        done_[i] = true;
        ++sweep_.out.counts.eval_resumed;
        const long n = static_cast<long>(seed_.agents[i].trials.size());
        sweep_.progress.Add(n, static_cast<int>(pi_), static_cast<int>(sweep_.points.size()), k_, sweep_.seeds,
                            config_.eval.trials - n);
      } else {
        all_stored = false;
      }
    }
  }
  std::optional<LearnSeedResult> stored_seed = store ? store->LoadSeed(point_, k_) : std::nullopt;
  if (all_stored && stored_seed) {  // a finished unit: nothing to learn or run
    stored_seed->agents = std::move(seed_.agents);
    seed_ = std::move(*stored_seed);
    return true;
  }
  if (stored_seed) {  // its learning record is stored: only agents are left to run
    std::vector<AgentRun> agents = std::move(seed_.agents);
    seed_ = *stored_seed;
    seed_.agents = std::move(agents);
  }
  const bool owns_learning = sweep_.Claim({Stage::kLearn, k_, learn_key_, learn_key_, "", false});
  if (owns_learning && (!store || !stored_seed)) FillSeed();
  if (store && !stored_seed && owns_learning) {
    LearnSeedResult info = seed_;
    info.agents.clear();
    store->SaveSeed(point_, info);
  }
  return false;
}

// A stored exploration read back: a blob that does not decode (a damaged store, or one written
// by another build) is an error naming the seed and the key, as an input error.
template <class Decode>
auto Decoded(int learn_seed, const std::string& key, Decode&& decode) {
  try {
    return decode();
  } catch (const std::invalid_argument& e) {
    throw ConfigError(fmt::format(
        "the results store: its exploration '{}' of learning seed {} cannot be read ({}); the store was damaged or "
        "written by another build: rerun into a new store",
        key, learn_seed, e.what()));
  }
}

// A self-assigning point needs the episodes' order too: an exploration kept or stored without it
// (explored for a supervised point) is read back with its stream, or run again (the same
// episodes: the counts come out the same).
const ExploredSeed& PointSeed::WithStream(ExploredSeed& e) {
  if (config_.learn.assignment != "self" || e.stream) return e;
  const auto bytes = sweep_.store ? sweep_.store->LoadBlob(k_, ExploreKeyText(explore_key_) + " stream") : std::nullopt;
  if (bytes) {
    e.stream = Decoded(k_, ExploreKeyText(explore_key_) + " stream", [&] {
      return std::make_shared<const core::TransitionStream>(core::TransitionStream::Deserialize(*bytes));
    });
  } else
    e = sweep_.Explore(config_, k_, pi_);
  return e;
}

// Explored when a unit this process runs needs it, not before: from this seed's cache, from the
// store (shared: waiting for the process the queue handed it to, as it hands explorations out
// first), or run.
const ExploredSeed& PointSeed::Explored() {
  auto e = caches_.explored.find(explore_key_);
  if (e != caches_.explored.end()) {
    WithStream(e->second);
    sweep_.out.counts.explore_reused += !explore_asked_;
    explore_asked_ = true;
    return e->second;
  }
  explore_asked_ = true;
  const std::string key = ExploreKeyText(explore_key_);
  std::optional<ExploredSeed> loaded;
  if (SweepStore* store = sweep_.store) {
    const bool mine = !sweep_.shared;  // shared: another process explores it, or has
    const auto heldout = mine ? store->LoadBlob(k_, key + " held-out") : store->AwaitBlob(k_, key + " held-out");
    const auto fitted = heldout ? store->LoadBlob(k_, key + " fitted") : std::nullopt;
    if (fitted && heldout) loaded = Decoded(k_, key, [&] { return DeserializeExplored(*fitted, *heldout, config_); });
    if (!loaded && !mine) {
      throw std::runtime_error("sweep: the exploration " + key + " of learning seed " + std::to_string(k_) +
                               " was claimed elsewhere but never stored");
    }
  }
  if (loaded) {
    ++sweep_.out.counts.explore_resumed;
    return WithStream(caches_.explored.emplace(explore_key_, std::move(*loaded)).first->second);
  }
  return caches_.explored.emplace(explore_key_, sweep_.Explore(config_, k_, pi_)).first->second;
}

const LearnedSeed& PointSeed::Learned() {
  auto l = caches_.learned.find(learn_key_);
  if (l != caches_.learned.end()) {
    sweep_.out.counts.learn_reused += !learn_asked_;
    learn_asked_ = true;
    return l->second;
  }
  learn_asked_ = true;
  const ExploredSeed& e = Explored();
  l = caches_.learned.emplace(learn_key_, LearnSeed(e, config_, sweep_.quiet)).first;
  ++sweep_.out.counts.learned;
  sweep_.out.points[pi_].plan_seconds += l->second.seconds;
  seed_.plan_seconds = l->second.seconds;
  if (sweep_.store) {
    sweep_.store->RecordUnit({{Stage::kLearn, k_, learn_key_, learn_key_, "", false}, point_, l->second.seconds, 0});
  }
  return l->second;
}

void PointSeed::FillSeed() {
  const ExploredSeed& e = Explored();
  const LearnedSeed& l = Learned();
  seed_.explored_transitions = e.fitted->Transitions();
  seed_.heldout_transitions = e.heldout->Transitions();
  seed_.module_transitions.clear();
  for (int m = 0; m < e.fitted->Modules(); ++m) seed_.module_transitions.push_back(e.fitted->Opponent(m).Total());
  seed_.plans = l.plans;
  seed_.cross_logloss = l.cross_logloss;
  if (l.self) seed_.self_assignment = SelfRecord(*l.self);
}

// The gate's module runs, for an agent that replays them: from this point's GateRunsSource unit
// when it ran here, else run again (the same results, not stored again).
GateRuns PointSeed::ReplayedRuns() {
  if (gate_runs_) return gate_runs_;
  const std::string& source = GateRunsSource().name;
  const auto hit = caches_.evaluated.find(
      std::make_tuple(StageKey(config_, Stage::kEvaluate, DependsOnGate(source)), source, Adaptive(config_, source)));
  if (hit != caches_.evaluated.end() && hit->second.gate_runs) return gate_runs_ = hit->second.gate_runs;
  bench::EvaluateAgent(config_, k_, Learned(), source, gate_runs_, sweep_.quiet);
  return gate_runs_;
}

const AgentRun* PointSeed::BaselineRun() {
  if (baseline_ || !config_.eval.adaptive.enabled) return baseline_;
  const std::string& name = config_.eval.adaptive.baseline;
  const auto hit = caches_.evaluated.find(
      std::make_tuple(StageKey(config_, Stage::kEvaluate, DependsOnGate(name)), name, Adaptive(config_, name)));
  if (hit != caches_.evaluated.end()) return baseline_ = &hit->second.run;  // run here
  awaited_baseline_ = sweep_.store ? sweep_.store->AwaitRun(point_, k_, config_.eval.adaptive.baseline) : std::nullopt;
  if (!awaited_baseline_) {
    throw std::runtime_error("sweep: the adaptive baseline " + config_.eval.adaptive.baseline + " of learning seed " +
                             std::to_string(k_) + " was never stored");
  }
  return baseline_ = &*awaited_baseline_;
}

void PointSeed::EvaluateAgent(std::size_t i) {
  SweepStore* store = sweep_.store;
  SweepCounts& counts = sweep_.out.counts;
  const std::string& name = config_.eval.agents[i];
  const bool is_baseline = config_.eval.adaptive.enabled && name == config_.eval.adaptive.baseline;
  if (done_[i]) {
    if (is_baseline) baseline_ = &seed_.agents[i];
    return;
  }
  const AgentEntry& entry = *FindAgent(name);
  const bool adaptive = Adaptive(config_, name);
  const std::uint64_t eval_key = StageKey(config_, Stage::kEvaluate, DependsOnGate(name));
  const auto key = std::make_tuple(eval_key, name, adaptive);
  auto hit = caches_.evaluated.find(key);
  if (hit == caches_.evaluated.end()) {
    if (!sweep_.Claim({Stage::kEvaluate, k_, eval_key, learn_key_, name, adaptive})) return;  // another process runs it
    GateRuns runs = entry.needs_gate_runs ? ReplayedRuns() : gate_runs_;
    const AgentRun* against = adaptive ? BaselineRun() : baseline_;
    AgentRun run = bench::EvaluateAgent(config_, k_, Learned(), name, runs, sweep_.quiet, against);
    counts.trials_run += static_cast<long>(run.trials.size());
    if (store) {
      store->RecordUnit({{Stage::kEvaluate, k_, eval_key, learn_key_, name, adaptive},
                         point_,
                         run.seconds,
                         static_cast<long>(run.trials.size())});
    }
    hit = caches_.evaluated.emplace(key, Evaluated{std::move(run), runs}).first;
    ++counts.evaluated;
  } else {
    ++counts.eval_reused;
  }
  const GateRuns runs_before = gate_runs_;
  if (entry.provides_gate_runs) gate_runs_ = hit->second.gate_runs;
  seed_.agents[i] = hit->second.run;
  if (is_baseline) baseline_ = &seed_.agents[i];
  const int ran = static_cast<int>(seed_.agents[i].trials.size());
  if (store && sweep_.trace_trials > 0 && entry.reads_gate) {
    const GateRuns trace_runs = entry.needs_gate_runs ? ReplayedRuns() : runs_before;
    for (int trial = 0; trial < std::min(sweep_.trace_trials, ran); ++trial) {
      store->SaveTrace(point_, k_, name, trial, TraceTrial(config_, k_, Learned(), name, trace_runs, trial));
      ++counts.traces;
    }
  }
  if (store) store->SaveRun(point_, k_, seed_.agents[i], EvaluationSeeds(config_, k_));
  sweep_.progress.Add(ran, static_cast<int>(pi_), static_cast<int>(sweep_.points.size()), k_, sweep_.seeds,
                      config_.eval.trials - ran);
}

void PointSeed::StoreLearning() {
  FillSeed();
  LearnSeedResult info = seed_;
  info.agents.clear();
  sweep_.store->SaveSeed(point_, info);
}

void PointSeed::StoreEvaluation(const std::string& agent) {
  const auto& agents = config_.eval.agents;
  const auto at = std::find(agents.begin(), agents.end(), agent);
  if (at == agents.end()) throw std::runtime_error("sweep: handed agent '" + agent + "' is not listed at this point");
  EvaluateAgent(static_cast<std::size_t>(at - agents.begin()));
}

void PointSeed::Run() {
  if (ReadStored()) return;
  const auto t = Clock::now();
  for (const std::size_t i : EvaluationOrder(config_)) EvaluateAgent(i);
  seed_.eval_seconds = Since(t);
  sweep_.out.points[pi_].eval_seconds += seed_.eval_seconds;
}

}  // namespace

SweepResult RunSweep(const std::vector<SweepPointConfig>& points, const std::string& base_path,
                     const RunOptions& options, SweepStore* store, int trace_trials) {
  if (points.empty()) return {};
  CheckSweepPoints(points, options);
  return SweepRun(points, base_path, options, store, trace_trials).Run();
}

}  // namespace mmrl::bench
