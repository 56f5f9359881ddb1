// What the gate did, measured on the trials of one learned system: how often the module in
// control was the module of the opponent's true behaviour (per step, and as a confusion matrix),
// how long it took to get there after a switch, how sure the gate was (entropy), and how much
// being right could matter at all (policy disagreement). Also how distinguishable the behaviours
// are in the first place: each opponent model's log-loss on each behaviour's held-out data.
#pragma once

#include <span>
#include <vector>

#include "core/experience.h"
#include "core/learned_agents.h"
#include "core/shuffled_agent.h"
#include "sim/trial.h"

namespace mmrl::bench {

/// Steps from a switch of the true behaviour's module to the first step the agent's module is it.
struct SwitchLatency {
  int steps = 0;  ///< 0: right at the switch step itself
  /// The trial ended, or the behaviour switched again, before that; `steps` is then the last
  /// latency observed without the event (the event time is known to be larger).
  bool censored = false;
};

/// The identification record of one agent on one learned system.
struct GateDiagnostics {
  long steps = 0;                            ///< control steps with a module in control
  long correct = 0;                          ///< of them, the module of the true behaviour
  std::vector<std::vector<long>> confusion;  ///< [true behaviour][module in control] step counts
  std::vector<SwitchLatency> latencies;      ///< one per switch of the true module within a trial
  double entropy_sum = 0.0;                  ///< sum over steps of the gates' entropy (nats)
  long entropy_steps = 0;                    ///< steps that had gates
  /// Steps whose state the modules' greedy actions disagree on (not all the same): the share of
  /// the agent's own visited states where identification can change the action at all.
  long disagree = 0;
  /// Steps where the module in control would act differently from the true behaviour's module.
  long costly = 0;
};

/// Diagnostics of `trials` (recorded with briefs) on `system`, whose map sends each of
/// `behaviours` behaviours to a module. Empty (steps 0) for agents without modules.
GateDiagnostics Diagnose(std::span<const sim::TrialResult> trials, const core::LearnedSystem& system, int behaviours);

/// `confusion` [behaviour][module] with its columns merged by each module's majority behaviour
/// (`majority[m]`): [behaviour][majority behaviour of the module in control].
std::vector<std::vector<long>> ByMajority(const std::vector<std::vector<long>>& confusion,
                                          const std::vector<int>& majority, int behaviours);

/// The runs (module, length) of consecutive steps under one module, over all `trials` in order:
/// what the shuffled-gate control replays. The last run of a trial is cut by the trial's end.
std::vector<core::ModuleRun> ModuleRuns(std::span<const sim::TrialResult> trials);

/// L[i][j]: mean -log P_i(o' | o, a) over module j's held-out opponent transitions, in nats per
/// step, for every opponent model i of `system`. L[i][j] - L[j][j] is the evidence per step that
/// behaviour j gives against module i; a row of `heldout` with no transitions gives NaN.
std::vector<std::vector<double>> CrossLogLoss(const core::Experience& heldout, const core::LearnedSystem& system);
/// The same for any opponent models, one per module of `heldout`.
std::vector<std::vector<double>> CrossLogLoss(const core::Experience& heldout,
                                              std::span<const core::CategoricalModel* const> models);

}  // namespace mmrl::bench
