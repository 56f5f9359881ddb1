// The paper's experiment end to end, once per learning seed: explore, fit, plan, then evaluate
// every agent of eval.agents on the seed's N trial seeds (a paired design) in parallel, and
// diagnose what every agent with modules identified. Returns everything the report needs;
// writes nothing.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "bench/experiment/diagnostics.h"
#include "bench/experiment/experiment_config.h"
#include "bench/experiment/learning.h"
#include "bench/experiment/stages.h"
#include "common/records.h"
#include "sim/trial.h"

namespace mmrl::bench {

/// One learning seed: explore, fit and plan anew, then every agent on the seed's trial seeds. What
/// it explored and planned is its record (records::LearnSeedRecord, stored and sent as it is); its
/// agents are the pipeline's runs (with the simulator's trial results), which hide the record's
/// own `agents` list (left empty here; run_record.cpp makes it from these runs).
struct LearnSeedResult : records::LearnSeedRecord {
  std::vector<std::uint64_t> module_transitions;  ///< fitted, per module
  std::vector<AgentRun> agents;                   ///< in eval.agents order
  /// The record's lookup reads its (empty) list: look the runs up in `agents`.
  const records::AgentRecord* Agent(const std::string&) const = delete;
};

/// Everything a run produced, with what is needed to reproduce it.
struct ExperimentResult {
  ExperimentConfig config;
  std::string config_path;
  std::string config_dump;  ///< every setting, "key: value" lines (what the hash covers)
  std::uint64_t config_hash = 0;
  std::string revision;  ///< the revision the binary was built from
  int threads = 0;       ///< worker threads actually used

  std::vector<std::string> modules;      ///< module names, by module index
  std::vector<int> module_of_behaviour;  ///< the module assignment, by behaviour index
  std::vector<LearnSeedResult> seeds;    ///< by learning seed

  std::string figure_agent;  ///< the gated agent whose trial is traced ("" when none ran)
  int figure_trial = -1;     ///< its traced trial index on learning seed 0 (-1: none)
  sim::TrialResult figure;   ///< its trace (Fig. 5 and Fig. 6)

  double explore_seconds = 0, plan_seconds = 0, eval_seconds = 0, total_seconds = 0;  ///< over all seeds
};

/// The trial RunExperiment traces for the report's figures (Fig. 5 and 6), into out.figure*: of
/// the first gated agent in evaluation order on learning seed 0, whose results are `agents` (in
/// eval.agents order) on the system `learned`. For a run whose units ran elsewhere (MPI ranks).
void TraceFigure(const ExperimentConfig& config, const LearnedSeed& learned, const std::vector<AgentRun>& agents,
                 const RunOptions& options, ExperimentResult& out);

/// Runs the experiment on a validated config (ParameterError if it would not fit in memory).
ExperimentResult RunExperiment(const ExperimentConfig& config, const std::string& config_path,
                               const RunOptions& options);

}  // namespace mmrl::bench
