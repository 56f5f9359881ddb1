#include "bench/experiment/sweep_runner.h"

#include <chrono>
#include <cstdio>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include <fmt/format.h>

#include "bench/experiment/agent_registry.h"
#include "bench/experiment/provenance.h"
#include "bench/experiment/resources.h"
#include "bench/runner/threads.h"

namespace mmrl::bench {
namespace {

using Clock = std::chrono::steady_clock;
double Since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

bool Starts(const std::string& line, const char* prefix) { return line.rfind(prefix, 0) == 0; }

// The settings of the canonical dump each stage reads. Fail-safe: a setting counts as read
// unless it is known not to be, so a section added later can only cost a cache miss, never let
// two points share a result they should not.
bool ReadBy(const std::string& line, Stage stage, bool gate_dependent) {
  if (Starts(line, "name:") || Starts(line, "learn.seeds:")) return false;  // neither changes a result
  const bool evaluation = Starts(line, "eval.") || Starts(line, "gate.");
  const bool model = Starts(line, "model.") || Starts(line, "planner.");
  // How modules are assigned is learning's choice: the same episodes are explored either way (a
  // self-assigning point also keeps their order, stored beside the counts as "<experience key> stream").
  const bool assignment = Starts(line, "learn.assignment:") || Starts(line, "learn.self.");
  if (stage == Stage::kExplore) return !evaluation && !model && !assignment;
  if (stage == Stage::kLearn) return !evaluation;
  if (Starts(line, "eval.agents:")) return false;  // the agent is part of the unit, not the list
  if (Starts(line, "gate.") || Starts(line, "eval.adaptive.")) return gate_dependent;  // only gated agents stop early
  return true;
}

// A progress line over the whole sweep: units done, trials/s, time left.
class SweepProgress {
 public:
  SweepProgress(long total_trials, bool enabled) : total_(total_trials), enabled_(enabled), start_(Clock::now()) {}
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

// A unit's result, with the module runs it produced (multi-module) for agents that replay them.
struct Evaluated {
  AgentRun run;
  std::shared_ptr<const std::vector<core::ModuleRun>> gate_runs;
};

}  // namespace

ExploredSeed DeserializeExplored(const std::string& fitted, const std::string& heldout,
                                 const ExperimentConfig& config) {
  const core::CellLayout cells = config.spec.camera.Layout();
  const int actions = config.spec.Actions().Size();
  const core::ModuleMap map = ModuleAssignment(config);
  ExploredSeed e;
  e.fitted = std::make_shared<const core::Experience>(core::Experience::Deserialize(fitted, cells, actions, map));
  e.heldout = std::make_shared<const core::Experience>(core::Experience::Deserialize(heldout, cells, actions, map));
  return e;
}

std::string ExperienceKey(const ExperimentConfig& config) {
  return fmt::format("experience {:016x}", StageKey(config, Stage::kExplore));
}

std::uint64_t StageKey(const ExperimentConfig& config, Stage stage, bool gate_dependent) {
  std::istringstream dump(CanonicalDump(config));
  std::string line, kept;
  const bool self = config.learn.assignment == "self";
  while (std::getline(dump, line)) {
    if (!self && Starts(line, "learn.self.")) continue;  // the rule's settings change only a self point's results
    if (ReadBy(line, stage, gate_dependent)) kept += line + "\n";
  }
  return HashText(kept);
}

void CheckSweepPoints(const std::vector<SweepPointConfig>& points, const RunOptions& options) {
  if (points.empty()) return;
  const ExperimentConfig& first = points.front().config;
  for (const auto& p : points) {
    if (p.config.learn.seeds != first.learn.seeds || p.config.eval.trials != first.eval.trials) {
      throw std::invalid_argument("sweep point '" + p.id +
                                  "' changes learn.seeds or eval.trials: sweep them as separate runs");
    }
    const AdaptiveConfig &a = p.config.eval.adaptive, &f = first.eval.adaptive;
    if (a.enabled != f.enabled || a.baseline != f.baseline || a.alpha != f.alpha || a.block != f.block) {
      throw std::invalid_argument(
          "sweep point '" + p.id +
          "' changes eval.adaptive.*: one sweep has one stopping rule "
          "(its e-BH adjustment is at one level against one baseline); sweep them as separate runs");
    }
    CheckResources(p.config, MachineResources(), EffectiveThreads(options.threads));
  }
}

std::string UnitKey::Text() const {
  const char* kind = stage == Stage::kExplore ? "explore" : stage == Stage::kLearn ? "learn" : "evaluate";
  std::string text = fmt::format("{} {} {:016x}", kind, learn_seed, key);
  if (stage == Stage::kEvaluate) text += fmt::format(":{}:{}", agent, adaptive ? "adaptive" : "fixed");
  return text;
}

ShardShare::ShardShare(const std::vector<SweepPointConfig>& points, int index, int count)
    : index_(index), count_(count) {
  if (count < 1 || index < 0 || index >= count)
    throw std::invalid_argument(fmt::format("shard {}/{}: expected 0 <= i < N", index, count));
  if (points.empty()) return;
  const int seeds = points.front().config.learn.seeds;
  int next = 0;
  for (int k = 0; k < seeds; ++k) {
    for (const auto& p : points) {
      const std::uint64_t lkey = StageKey(p.config, Stage::kLearn), ekey = StageKey(p.config, Stage::kExplore);
      if (owner_.emplace(std::make_pair(k, lkey), next % count).second) {
        ++next;
        learns_of_[{k, ekey}].push_back(lkey);
      }
    }
  }
}

bool ShardShare::Owns(const UnitKey& unit) const {
  if (unit.stage != Stage::kExplore) {
    const auto it = owner_.find({unit.learn_seed, unit.learn_key});
    return it != owner_.end() && it->second == index_;
  }
  const auto it = learns_of_.find({unit.learn_seed, unit.key});
  if (it == learns_of_.end()) return false;
  for (const std::uint64_t lkey : it->second) {
    if (owner_.at({unit.learn_seed, lkey}) == index_) return true;
  }
  return false;
}

int ShardShare::Owned() const {
  int n = 0;
  for (const auto& [group, shard] : owner_) n += shard == index_;
  return n;
}

SweepResult RunSweep(const std::vector<SweepPointConfig>& points, const std::string& base_path,
                     const RunOptions& options, SweepStore* store, int trace_trials) {
  const auto start = Clock::now();
  SweepResult out;
  if (points.empty()) return out;
  CheckSweepPoints(points, options);
  const int seeds = points.front().config.learn.seeds;
  long total_trials = 0;
  for (const auto& p : points)
    total_trials += static_cast<long>(p.config.eval.agents.size()) * p.config.eval.trials * seeds;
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
  }

  SweepProgress progress(total_trials, options.progress);
  RunOptions quiet = options;
  quiet.progress = false;  // one sweep line instead of a line per batch
  auto claim = [&](const UnitKey& unit) { return store == nullptr || store->Claim(unit); };
  auto explore_key_text = [](std::uint64_t key) { return fmt::format("experience {:016x}", key); };
  // Explorations a self-assigning point needs keep their stream whichever point explores them
  // first, so a supervised point before a self point does not make it explore again.
  std::set<std::uint64_t> stream_keys;
  for (const auto& p : points) {
    if (p.config.learn.assignment == "self") stream_keys.insert(StageKey(p.config, Stage::kExplore));
  }
  auto explore = [&](const ExperimentConfig& config, int k, std::size_t pi) {
    const std::uint64_t key = StageKey(config, Stage::kExplore);
    ExperimentConfig exploring = config;
    if (stream_keys.count(key)) exploring.learn.assignment = "self";  // the same episodes, their order kept too
    ExploredSeed e = ExploreSeed(exploring, k, quiet);
    ++out.counts.explored;
    out.points[pi].explore_seconds += e.seconds;
    out.points[pi].seeds[static_cast<std::size_t>(k)].explore_seconds = e.seconds;
    if (store) {
      store->SaveBlob(k, explore_key_text(key) + " fitted", e.fitted->Serialize());
      if (e.stream) store->SaveBlob(k, explore_key_text(key) + " stream", e.stream->Serialize());  // before the marker
      store->SaveBlob(k, explore_key_text(key) + " held-out", e.heldout->Serialize());
      store->RecordUnit({{Stage::kExplore, k, key, 0, "", false}, points[pi].index, e.seconds, 0});
    }
    return e;
  };

  // Shared: every exploration this process claims runs first, so that explorations (the longest
  // units) run side by side on different processes instead of one after another.
  std::map<std::pair<int, std::uint64_t>, ExploredSeed> early;
  if (store && store->Shared()) {
    for (int step = 0, k0 = store->FirstSeed(seeds); step < seeds; ++step) {
      const int k = (k0 + step) % seeds;
      for (std::size_t pi = 0; pi < points.size(); ++pi) {
        const ExperimentConfig& config = points[pi].config;
        const std::uint64_t key = StageKey(config, Stage::kExplore);
        if (early.count({k, key}) || store->HasBlob(k, explore_key_text(key) + " held-out")) continue;
        if (claim({Stage::kExplore, k, key, 0, "", false}))
          early.emplace(std::make_pair(k, key), explore(config, k, pi));
      }
    }
  }

  for (int step = 0, k0 = store ? store->FirstSeed(seeds) : 0; step < seeds; ++step) {
    const int k = (k0 + step) % seeds;
    // Caches live for one learning seed: nothing of seed k is reused by seed k + 1.
    std::map<std::uint64_t, ExploredSeed> explored;
    std::map<std::uint64_t, LearnedSeed> learned;
    // An evaluation is shared by units of the same settings, agent and budget rule (whether it
    // stops early can depend on the other agents listed: see Adaptive()).
    std::map<std::tuple<std::uint64_t, std::string, bool>, Evaluated> evaluated;
    for (std::size_t pi = 0; pi < points.size(); ++pi) {
      const ExperimentConfig& config = points[pi].config;
      const int point = points[pi].index;
      LearnSeedResult& seed = out.points[pi].seeds[static_cast<std::size_t>(k)];
      seed.index = k;
      seed.agents.resize(config.eval.agents.size());

      std::vector<bool> done(config.eval.agents.size(), false);
      bool all_stored = store != nullptr;
      // Shared with other processes: whether a unit is stored is enough (its results are read
      // only if a unit run here needs them); alone: read back for the returned result.
      const bool shared = store && store->Shared();
      if (shared) {
        for (std::size_t i = 0; i < config.eval.agents.size(); ++i) {
          done[i] = store->HasRun(point, k, config.eval.agents[i]);
          all_stored = all_stored && done[i];
          out.counts.eval_resumed += done[i];
        }
      } else if (store) {
        for (std::size_t i = 0; i < config.eval.agents.size(); ++i) {
          if (auto run = store->LoadRun(point, k, config.eval.agents[i])) {
            seed.agents[i] = std::move(*run);
            done[i] = true;
            ++out.counts.eval_resumed;
            const long n = static_cast<long>(seed.agents[i].trials.size());
            progress.Add(n, static_cast<int>(pi), static_cast<int>(points.size()), k, seeds, config.eval.trials - n);
          } else {
            all_stored = false;
          }
        }
      }
      std::optional<LearnSeedResult> stored_seed = store ? store->LoadSeed(point, k) : std::nullopt;
      if (all_stored && stored_seed) {  // a finished unit: nothing to learn or run
        stored_seed->agents = std::move(seed.agents);
        seed = std::move(*stored_seed);
        continue;
      }
      if (stored_seed) {  // its learning record is stored: only agents are left to run
        std::vector<AgentRun> agents = std::move(seed.agents);
        seed = *stored_seed;
        seed.agents = std::move(agents);
      }

      // Explored and learned when a unit this process runs needs them, not before.
      const std::uint64_t explore_key = StageKey(config, Stage::kExplore), learn_key = StageKey(config, Stage::kLearn);
      bool explore_asked = false, learn_asked = false;  // counts a reuse once per point
      // A self-assigning point needs the episodes' order too: an exploration kept or stored
      // without it (explored for a supervised point) is read back with its stream, or run again
      // (the same episodes: the counts come out the same).
      const bool needs_stream = config.learn.assignment == "self";
      auto with_stream = [&](ExploredSeed& e) -> const ExploredSeed& {
        if (!needs_stream || e.stream) return e;
        const auto bytes = store ? store->LoadBlob(k, explore_key_text(explore_key) + " stream") : std::nullopt;
        if (bytes)
          e.stream = std::make_shared<const core::TransitionStream>(core::TransitionStream::Deserialize(*bytes));
        else
          e = explore(config, k, pi);
        return e;
      };
      auto explored_seed = [&]() -> const ExploredSeed& {
        auto e = explored.find(explore_key);
        if (e != explored.end()) with_stream(e->second);
        if (e != explored.end()) {
          out.counts.explore_reused += !explore_asked;
          explore_asked = true;
          return e->second;
        }
        explore_asked = true;
        if (auto it = early.find({k, explore_key}); it != early.end()) {
          e = explored.emplace(explore_key, std::move(it->second)).first;
          early.erase(it);
          return with_stream(e->second);
        }
        const std::string key = explore_key_text(explore_key);
        std::optional<ExploredSeed> loaded;
        if (store) {
          // Claimed by another process: wait for it to be stored.
          const bool mine = !store->Shared() || claim({Stage::kExplore, k, explore_key, 0, "", false});
          const auto heldout = mine ? store->LoadBlob(k, key + " held-out") : store->AwaitBlob(k, key + " held-out");
          const auto fitted = heldout ? store->LoadBlob(k, key + " fitted") : std::nullopt;
          if (fitted && heldout) loaded = DeserializeExplored(*fitted, *heldout, config);
          if (!loaded && !mine)
            throw std::runtime_error("sweep: the exploration " + key + " of learning seed " + std::to_string(k) +
                                     " was claimed elsewhere but never stored");
        }
        if (loaded) {
          ++out.counts.explore_resumed;
          return with_stream(explored.emplace(explore_key, std::move(*loaded)).first->second);
        }
        return explored.emplace(explore_key, explore(config, k, pi)).first->second;
      };
      auto learned_seed = [&]() -> const LearnedSeed& {
        auto l = learned.find(learn_key);
        if (l != learned.end()) {
          out.counts.learn_reused += !learn_asked;
          learn_asked = true;
          return l->second;
        }
        learn_asked = true;
        const ExploredSeed& e = explored_seed();
        l = learned.emplace(learn_key, LearnSeed(e, config, quiet)).first;
        ++out.counts.learned;
        out.points[pi].plan_seconds += l->second.seconds;
        seed.plan_seconds = l->second.seconds;
        if (store)
          store->RecordUnit({{Stage::kLearn, k, learn_key, learn_key, "", false}, point, l->second.seconds, 0});
        return l->second;
      };
      auto fill_seed = [&]() {
        const ExploredSeed& e = explored_seed();
        const LearnedSeed& l = learned_seed();
        seed.explored_transitions = e.fitted->Transitions();
        seed.heldout_transitions = e.heldout->Transitions();
        seed.module_transitions.clear();
        for (int m = 0; m < e.fitted->Modules(); ++m) seed.module_transitions.push_back(e.fitted->Opponent(m).Total());
        seed.plans = l.plans;
        seed.cross_logloss = l.cross_logloss;
        if (l.self) seed.self_assignment = SelfRecord(*l.self);
      };
      const bool owns_learning = claim({Stage::kLearn, k, learn_key, learn_key, "", false});
      if (owns_learning && (!store || !stored_seed)) fill_seed();
      if (store && !stored_seed && owns_learning) {
        LearnSeedResult info = seed;
        info.agents.clear();
        store->SaveSeed(point, info);
      }

      const auto t = Clock::now();
      std::shared_ptr<const std::vector<core::ModuleRun>> gate_runs;
      // The gate's module runs, for an agent that replays them: from this point's GateRunsSource
      // unit when it ran here, else run again (the same results, not stored again).
      auto replayed_runs = [&]() {
        if (!gate_runs) EvaluateAgent(config, k, learned_seed(), GateRunsSource().name, gate_runs, quiet);
        return gate_runs;
      };
      const AgentRun* baseline = nullptr;  // the adaptive budget's baseline (evaluated first)
      std::optional<AgentRun> awaited_baseline;
      auto baseline_run = [&]() -> const AgentRun* {
        if (baseline || !config.eval.adaptive.enabled) return baseline;
        awaited_baseline = store ? store->AwaitRun(point, k, config.eval.adaptive.baseline) : std::nullopt;
        if (!awaited_baseline)
          throw std::runtime_error("sweep: the adaptive baseline " + config.eval.adaptive.baseline +
                                   " of learning seed " + std::to_string(k) + " was never stored");
        return baseline = &*awaited_baseline;
      };
      for (const std::size_t i : EvaluationOrder(config)) {
        const std::string& name = config.eval.agents[i];
        const bool is_baseline = config.eval.adaptive.enabled && name == config.eval.adaptive.baseline;
        if (done[i]) {
          if (is_baseline && !shared) baseline = &seed.agents[i];  // shared: read when needed (baseline_run)
          continue;
        }
        const bool adaptive = Adaptive(config, name);
        const std::uint64_t eval_key = StageKey(config, Stage::kEvaluate, DependsOnGate(name));
        const auto key = std::make_tuple(eval_key, name, adaptive);
        auto hit = evaluated.find(key);
        if (hit == evaluated.end()) {
          if (!claim({Stage::kEvaluate, k, eval_key, learn_key, name, adaptive})) continue;  // another process runs it
          std::shared_ptr<const std::vector<core::ModuleRun>> runs =
              FindAgent(name)->needs_gate_runs ? replayed_runs() : gate_runs;
          const AgentRun* against = adaptive ? baseline_run() : baseline;
          AgentRun run = EvaluateAgent(config, k, learned_seed(), name, runs, quiet, against);
          out.counts.trials_run += static_cast<long>(run.trials.size());
          if (store)
            store->RecordUnit({{Stage::kEvaluate, k, eval_key, learn_key, name, adaptive},
                               point,
                               run.seconds,
                               static_cast<long>(run.trials.size())});
          hit = evaluated.emplace(key, Evaluated{std::move(run), runs}).first;
          ++out.counts.evaluated;
        } else {
          ++out.counts.eval_reused;
        }
        const std::shared_ptr<const std::vector<core::ModuleRun>> runs_before = gate_runs;
        if (ProvidesGateRuns(name)) gate_runs = hit->second.gate_runs;
        seed.agents[i] = hit->second.run;
        if (is_baseline) baseline = &seed.agents[i];
        const int ran = static_cast<int>(seed.agents[i].trials.size());
        if (store && trace_trials > 0 && FindAgent(name)->reads_gate) {
          const auto trace_runs = FindAgent(name)->needs_gate_runs ? replayed_runs() : runs_before;
          for (int trial = 0; trial < std::min(trace_trials, ran); ++trial) {
            store->SaveTrace(point, k, name, trial, TraceTrial(config, k, learned_seed(), name, trace_runs, trial));
            ++out.counts.traces;
          }
        }
        if (store) store->SaveRun(point, k, seed.agents[i], EvaluationSeeds(config, k));
        progress.Add(ran, static_cast<int>(pi), static_cast<int>(points.size()), k, seeds, config.eval.trials - ran);
      }
      seed.eval_seconds = Since(t);
      out.points[pi].eval_seconds += seed.eval_seconds;
    }
  }
  out.seconds = Since(start);
  for (auto& p : out.points) p.total_seconds = p.explore_seconds + p.plan_seconds + p.eval_seconds;
  return out;
}

}  // namespace mmrl::bench
