// What a run will need before it starts: memory of each stage, estimated from the settings, and
// refused with the figure and the setting to change when it cannot fit. The explicit planner form
// holds each module's joint matrices: the Dirichlet prior makes every joint row dense, so a module
// holds actions x K^4 entries for K cells per object (camera sectors x rings + 2). The factored
// form (the default) holds actions x 2 K^2.
#pragma once

#include <cstdint>

#include "bench/experiment/experiment_config.h"

namespace mmrl::bench {

/// The machine a run is checked against.
struct Machine {
  std::uint64_t memory_bytes = 0;  ///< physical memory
  int cores = 1;                   ///< hardware threads (bounds how many modules plan at once)
};

/// This machine (sysconf and std::thread::hardware_concurrency).
Machine MachineResources();

/// Estimated peak bytes of each stage.
struct StageMemory {
  std::uint64_t explore = 0;              ///< experience counts of every exploration block
  std::uint64_t plan = 0;                 ///< joint matrices of the modules planned at once, plus every Q table
  std::uint64_t per_module = 0;           ///< one module's joint matrices
  std::uint64_t nonzeros_per_action = 0;  ///< entries of one joint matrix
  /// Every trial result kept (all learning seeds and agents, with its report record) plus one
  /// batch's per-step briefs (dropped once diagnosed).
  std::uint64_t evaluate = 0;
};

/// The estimate for `config` on `machine` with `threads` workers (modules planned at once).
StageMemory EstimateMemory(const ExperimentConfig& config, const Machine& machine, int threads);

/// Throws ParameterError naming camera.sectors and camera.ring_edges (the settings that size the
/// model) when a stage needs more than 80% of the machine's memory or a joint matrix has more
/// entries than 32-bit indices address; for evaluation, naming eval.trials, learn.seeds,
/// eval.agents and episode.max_steps.
void CheckResources(const ExperimentConfig& config, const Machine& machine, int threads);

/// For `mmrl trials`: one batch of config.eval.trials trials of one agent, every result kept.
/// Throws ParameterError naming eval.trials when it needs more than 80% of the machine's memory.
void CheckTrialBatch(const ExperimentConfig& config, const Machine& machine);

}  // namespace mmrl::bench
