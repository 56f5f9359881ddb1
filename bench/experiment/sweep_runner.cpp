#include "bench/experiment/sweep_runner.h"

#include <chrono>
#include <cstdio>
#include <map>
#include <memory>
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
  if (stage == Stage::kExplore) return !evaluation && !model;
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

// An exploration read back from the store.
ExploredSeed Deserialized(const std::string& fitted, const std::string& heldout, const ExperimentConfig& config) {
  const core::CellLayout cells = config.spec.camera.Layout();
  const int actions = config.spec.Actions().Size();
  const core::ModuleMap map = ModuleAssignment(config);
  ExploredSeed e;
  e.fitted = std::make_shared<const core::Experience>(core::Experience::Deserialize(fitted, cells, actions, map));
  e.heldout = std::make_shared<const core::Experience>(core::Experience::Deserialize(heldout, cells, actions, map));
  return e;
}

}  // namespace

std::uint64_t StageKey(const ExperimentConfig& config, Stage stage, bool gate_dependent) {
  std::istringstream dump(CanonicalDump(config));
  std::string line, kept;
  while (std::getline(dump, line)) {
    if (ReadBy(line, stage, gate_dependent)) kept += line + "\n";
  }
  return HashText(kept);
}

void CheckSweepPoints(const std::vector<SweepPointConfig>& points, const RunOptions& options) {
  if (points.empty()) return;
  const ExperimentConfig& first = points.front().config;
  for (const auto& p : points) {
    if (p.config.learn.seeds != first.learn.seeds || p.config.eval.trials != first.eval.trials) {
      throw std::invalid_argument("sweep point '" + p.id + "' changes learn.seeds or eval.trials: sweep them as separate runs");
    }
    const AdaptiveConfig &a = p.config.eval.adaptive, &f = first.eval.adaptive;
    if (a.enabled != f.enabled || a.baseline != f.baseline || a.alpha != f.alpha || a.block != f.block) {
      throw std::invalid_argument("sweep point '" + p.id + "' changes eval.adaptive.*: one sweep has one stopping rule "
                                  "(its e-BH adjustment is at one level against one baseline); sweep them as separate runs");
    }
    CheckResources(p.config, MachineResources(), EffectiveThreads(options.threads));
  }
}

SweepResult RunSweep(const std::vector<SweepPointConfig>& points, const std::string& base_path, const RunOptions& options,
                     SweepStore* store, int trace_trials) {
  const auto start = Clock::now();
  SweepResult out;
  if (points.empty()) return out;
  CheckSweepPoints(points, options);
  const int seeds = points.front().config.learn.seeds;
  long total_trials = 0;
  for (const auto& p : points) total_trials += static_cast<long>(p.config.eval.agents.size()) * p.config.eval.trials * seeds;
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
  for (int k = 0; k < seeds; ++k) {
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
      if (store) {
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

      const std::uint64_t explore_key = StageKey(config, Stage::kExplore);
      auto e = explored.find(explore_key);
      if (e == explored.end()) {
        const std::string key = fmt::format("experience {:016x}", explore_key);
        std::optional<ExploredSeed> loaded;
        if (store) {
          const auto fitted = store->LoadBlob(k, key + " fitted"), heldout = store->LoadBlob(k, key + " held-out");
          if (fitted && heldout) loaded = Deserialized(*fitted, *heldout, config);
        }
        if (loaded) {
          e = explored.emplace(explore_key, std::move(*loaded)).first;
          ++out.counts.explore_resumed;
        } else {
          e = explored.emplace(explore_key, ExploreSeed(config, k, quiet)).first;
          ++out.counts.explored;
          out.points[pi].explore_seconds += e->second.seconds;
          seed.explore_seconds = e->second.seconds;
          if (store) {
            store->SaveBlob(k, key + " fitted", e->second.fitted->Serialize());
            store->SaveBlob(k, key + " held-out", e->second.heldout->Serialize());
          }
        }
      } else {
        ++out.counts.explore_reused;
      }
      const std::uint64_t learn_key = StageKey(config, Stage::kLearn);
      auto l = learned.find(learn_key);
      if (l == learned.end()) {
        l = learned.emplace(learn_key, LearnSeed(e->second, config, quiet)).first;
        ++out.counts.learned;
        out.points[pi].plan_seconds += l->second.seconds;
        seed.plan_seconds = l->second.seconds;
      } else {
        ++out.counts.learn_reused;
      }
      seed.transitions = e->second.fitted->Transitions();
      seed.heldout_transitions = e->second.heldout->Transitions();
      seed.module_transitions.clear();
      for (int m = 0; m < e->second.fitted->Modules(); ++m) seed.module_transitions.push_back(e->second.fitted->Opponent(m).Total());
      seed.plans = l->second.plans;
      seed.cross_logloss = l->second.cross_logloss;
      if (store && !stored_seed) {
        LearnSeedResult info = seed;
        info.agents.clear();
        store->SaveSeed(point, info);
      }

      const auto t = Clock::now();
      std::shared_ptr<const std::vector<core::ModuleRun>> gate_runs;
      bool pending_replay = false;  // an agent still to run replays the gate's runs
      for (std::size_t i = 0; i < done.size(); ++i) pending_replay |= !done[i] && FindAgent(config.eval.agents[i])->needs_gate_runs;
      const AgentRun* baseline = nullptr;  // the adaptive budget's baseline (evaluated first)
      for (const std::size_t i : EvaluationOrder(config)) {
        const std::string& name = config.eval.agents[i];
        const bool is_baseline = config.eval.adaptive.enabled && name == config.eval.adaptive.baseline;
        if (done[i]) {
          if (is_baseline) baseline = &seed.agents[i];
          // Resumed: the gate's block is stored, but an agent that replays its module runs is not.
          // Rerun the gate for its runs (the same results, not stored again).
          if (name == "multi-module" && pending_replay) EvaluateAgent(config, k, l->second, name, gate_runs, quiet, baseline);
          continue;
        }
        const auto key = std::make_tuple(StageKey(config, Stage::kEvaluate, DependsOnGate(name)), name, Adaptive(config, name));
        auto hit = evaluated.find(key);
        if (hit == evaluated.end()) {
          std::shared_ptr<const std::vector<core::ModuleRun>> runs = gate_runs;
          AgentRun run = EvaluateAgent(config, k, l->second, name, runs, quiet, baseline);
          out.counts.trials_run += static_cast<long>(run.trials.size());
          hit = evaluated.emplace(key, Evaluated{std::move(run), runs}).first;
          ++out.counts.evaluated;
        } else {
          ++out.counts.eval_reused;
        }
        const std::shared_ptr<const std::vector<core::ModuleRun>> runs_before = gate_runs;
        if (name == "multi-module") gate_runs = hit->second.gate_runs;
        seed.agents[i] = hit->second.run;
        if (is_baseline) baseline = &seed.agents[i];
        const int ran = static_cast<int>(seed.agents[i].trials.size());
        if (store && trace_trials > 0 && FindAgent(name)->reads_gate) {
          for (int trial = 0; trial < std::min(trace_trials, ran); ++trial) {
            store->SaveTrace(point, k, name, trial, TraceTrial(config, k, l->second, name, runs_before, trial));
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
