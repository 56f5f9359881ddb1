// The paper's experiment end to end: explore, fit, plan, then evaluate every agent of eval.agents
// on the same N trial seeds (a paired design) in parallel. Returns everything the report needs;
// writes nothing.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "bench/experiment/experiment_config.h"
#include "bench/experiment/learning.h"
#include "sim/trial.h"

namespace mmrl::bench {

/// One agent's evaluation: per-trial results by trial index.
struct AgentRun {
  std::string name;
  std::vector<sim::TrialResult> trials;
  double seconds = 0.0;
};

/// How to run it (nothing here changes the results).
struct RunOptions {
  int threads = 0;        ///< 0 = all cores
  bool progress = false;  ///< progress lines on stderr
};

/// Everything a run produced, with what is needed to reproduce it.
struct ExperimentResult {
  ExperimentConfig config;
  std::string config_path;
  std::string config_dump;      ///< every setting, "key: value" lines (what the hash covers)
  std::uint64_t config_hash = 0;
  std::string revision;         ///< the revision the binary was built from
  int threads = 0;              ///< worker threads actually used

  std::uint64_t transitions = 0;             ///< explored transitions
  std::vector<std::uint64_t> module_transitions;  ///< per module
  std::vector<std::string> modules;          ///< module names, by module index
  std::vector<int> module_of_behaviour;      ///< the module assignment, by behaviour index
  std::vector<PlanStats> plans;              ///< per module, then the one-module system
  std::vector<AgentRun> agents;              ///< in eval.agents order

  std::string figure_agent;      ///< the gated agent whose trial is traced ("" when none ran)
  int figure_trial = -1;         ///< its traced trial index (-1: none)
  sim::TrialResult figure;       ///< its trace (Fig. 5 and Fig. 6)

  double explore_seconds = 0, plan_seconds = 0, eval_seconds = 0, total_seconds = 0;
};

/// The evaluation seed plan (identical for every agent).
SeedPlan EvaluationSeeds(const ExperimentConfig& config);

/// Runs the experiment on a validated config (ParameterError if it would not fit in memory).
ExperimentResult RunExperiment(const ExperimentConfig& config, const std::string& config_path, const RunOptions& options);

}  // namespace mmrl::bench
