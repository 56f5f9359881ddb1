// What the gate did, measured on the trials of one learned system: how often the module in
// control was the module of the opponent's true behaviour (per step, and as a confusion matrix),
// how long it took to get there after a switch, how sure the gate was (entropy), and how much
// being right could matter at all (policy disagreement). Also how distinguishable the behaviours
// are in the first place: each opponent model's log-loss on each behaviour's held-out data.
#pragma once

#include <span>
#include <vector>

#include "common/records.h"
#include "core/experience.h"
#include "core/learned_agents.h"
#include "core/shuffled_agent.h"
#include "sim/trial.h"

namespace mmrl::bench {

/// Diagnostics of `trials` (recorded with briefs) on `system`, whose map sends each of
/// `behaviours` behaviours to a module. Empty (steps 0) for agents without modules. A latency
/// (steps from a switch of the true module to the first step the agent's module is it) of 0 is
/// right at the switch step; a censored one ended (trial end, another switch) before the event and
/// holds the last latency observed without it.
records::DiagnosticsRecord Diagnose(std::span<const sim::TrialResult> trials, const core::LearnedSystem& system,
                                    int behaviours);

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
