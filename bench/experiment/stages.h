// The stages of one learning seed, as separate steps so a sweep can cache and reuse them: explore
// (fitted and held-out episodes), fit and plan, evaluate one agent. The experiment (experiment.h)
// and the sweep runner (sweep_runner.h) both compose these.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "bench/experiment/diagnostics.h"
#include "bench/experiment/experiment_config.h"
#include "bench/experiment/learning.h"
#include "bench/experiment/sequential.h"
#include "core/experience.h"
#include "core/learned_agents.h"
#include "core/shuffled_agent.h"
#include "sim/trial.h"

namespace mmrl::bench {

/// How to run (nothing here changes the results).
struct RunOptions {
  int threads = 0;        ///< 0 = all cores
  bool progress = false;  ///< progress lines on stderr
};

/// What learning seed k explored.
struct ExploredSeed {
  std::shared_ptr<const core::Experience> fitted, heldout;
  /// The fitted episodes' opponent transitions in order (learn.assignment: self; else null).
  std::shared_ptr<const core::TransitionStream> stream;
  double seconds = 0.0;
};

/// What learning seed k learned from it.
struct LearnedSeed {
  std::shared_ptr<const core::LearnedSystem> system;
  std::vector<records::PlanRecord> plans;          ///< per module, then the one-module system
  std::vector<std::vector<double>> cross_logloss;  ///< [model][behaviour's module] (empty: no held-out data)
  std::optional<SelfLearned> self;                 ///< the self-assigned modules (learn.assignment: self)
  double seconds = 0.0;
};

/// One agent's evaluation on one learned system: per-trial results by trial index.
struct AgentRun {
  std::string name;
  std::vector<sim::TrialResult> trials;  ///< without their per-step briefs (dropped once diagnosed)
  double seconds = 0.0;
  std::optional<records::DiagnosticsRecord> diagnostics;  ///< for agents with modules
  std::optional<SequentialStop> stop;                     ///< with an adaptive budget: where the unit ended
};

/// True when agent `name` runs with an adaptive budget under `config`: eval.adaptive.enabled and
/// its results depend on the gate, except a control that replays multi-module's module runs
/// (shuffled-gate) and, when such a control is listed, multi-module itself: the control's pool
/// of runs must be the full run's, or it would depend on where multi-module stopped.
bool Adaptive(const ExperimentConfig& config, const std::string& name);

/// The evaluation seed plan of learning seed `learn_seed` (identical for every agent, and for
/// every sweep point: common random numbers, so points and baselines are paired).
SeedPlan EvaluationSeeds(const ExperimentConfig& config, int learn_seed = 0);

/// Explores learning seed k's fitted and held-out episodes.
ExploredSeed ExploreSeed(const ExperimentConfig& config, int k, const RunOptions& options);

/// Fits and plans on what was explored; with learn.assignment: self also the self-assigned
/// modules (std::invalid_argument when `explored` has no stream).
LearnedSeed LearnSeed(const ExploredSeed& explored, const ExperimentConfig& config, const RunOptions& options);

/// Evaluates agent `name` on learning seed k's trial seeds with the learned system, records its
/// diagnostics, and drops the per-step briefs. `gate_runs` is what an agent that replays the gate
/// (shuffled-gate) needs; for multi-module the runs it produced are written into it. When
/// Adaptive(config, name), `baseline` must be the run of eval.adaptive.baseline on the same seed:
/// the trials then run in blocks of eval.adaptive.block and stop once the paired comparison with
/// it is decided (sequential.h); the trials run are the first ones of the full run, unchanged.
AgentRun EvaluateAgent(const ExperimentConfig& config, int k, const LearnedSeed& learned, const std::string& name,
                       std::shared_ptr<const std::vector<core::ModuleRun>>& gate_runs, const RunOptions& options,
                       const AgentRun* baseline = nullptr);

/// Trial `trial` of agent `name` on learning seed k again, with its per-step trace (the same
/// trial EvaluateAgent ran: same seed, same agent).
sim::TrialResult TraceTrial(const ExperimentConfig& config, int k, const LearnedSeed& learned, const std::string& name,
                            const std::shared_ptr<const std::vector<core::ModuleRun>>& gate_runs, int trial);

/// Eval agents in the order they must run: the adaptive baseline (when given) first, those that
/// replay the gate's runs after the others.
std::vector<std::size_t> EvaluationOrder(const std::vector<std::string>& agents, const std::string& first = "");
/// EvaluationOrder with config's adaptive baseline first when adaptive budgets are on.
std::vector<std::size_t> EvaluationOrder(const ExperimentConfig& config);

}  // namespace mmrl::bench
