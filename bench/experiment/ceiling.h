// The identifiability ceiling of an observation design, measured from the simulator: `mmrl
// identifiability`. Runs many exploration episodes (the same spec, cells, actions and random
// policy as learning, on a seed stream of its own), fits each behaviour's true law of the
// discretised opponent transition on most of them and scores the rest (core/identifiability.h):
// per-step KL between behaviours, mutual information, the Bayes-optimal filter's accuracy by
// time since a redraw. Beside it, learning seed 0's own models (fitted on explore.episodes as a
// run fits them) are scored on the same test episodes, and on the run's own held-out episodes as
// the run report does: how far the learned system is from the ceiling.
#pragma once

#include <algorithm>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "bench/experiment/context_factor.h"
#include "bench/experiment/experiment_config.h"
#include "bench/runner/batch_runner.h"
#include "core/identifiability.h"

namespace mmrl::bench {

/// How much to simulate, and designs the learning pipeline does not have yet, measured here first
/// (the ceiling says whether building them is worth it).
struct CeilingOptions {
  int fit_episodes = 0;   ///< episodes the true laws are fitted on; 0: 10 x explore.episodes
  int test_episodes = 0;  ///< disjoint episodes every figure is computed on; 0: 2 x explore.episodes
  /// Heading in the state: the landmark's (far goal centre's) bearing sector, of this many
  /// sectors, joins the opponent's cell as the context: P_b(o' | o, h, a). 0: the config's
  /// camera.heading_sectors (none when it is 1).
  int heading_sectors = 0;
  /// The laws' context besides the opponent's cell and the action: registered context factors
  /// (bench/experiment/context_factor.h), in order. Unset: the heading when it is measured, else
  /// none (the learner's context).
  std::optional<std::vector<std::string>> context;
  /// Decisions at state changes: exploration holds each random action until the observed state
  /// changes or this many control steps pass, and a transition is one such decision, its outcome
  /// (next opponent cell, the bin floor(log2) of the control steps it lasted). 0: off (a
  /// transition per control step); -1: the config's (decisions.max_hold with
  /// decisions.at_state_changes, else off).
  int decide_at_changes = -1;
  bool learned = true;  ///< also score learning seed 0's models (only for the pipeline's own design)
  int policy_trials =
      0;  ///< trials of learning seed 0's multi-module agent the ceiling is also scored on; 0: eval.trials
  int threads = 0;
  bool progress = false;
};

/// What `mmrl identifiability` reports.
struct Ceiling {
  std::vector<std::string> behaviours;
  int fit_episodes = 0, test_episodes = 0;
  int period_steps = 0;                            ///< control steps per behaviour period (the filter's horizon)
  int heading_sectors = 0, decide_at_changes = 0;  ///< the design measured (CeilingOptions)
  std::vector<std::string> context;                ///< the context factors of the laws, in order
  int context_levels = 1;                          ///< the values of the context (their levels' product)
  double control_period = 0.0;                     ///< s per step
  core::Identifiability
      ceiling;  ///< laws fitted on every fit episode (up to 16 groups: standard errors of test and fit)
  bool learned = false;
  int learned_episodes = 0;
  core::Identifiability learned_on_test;  ///< learning seed 0's laws (model.prior) on the ceiling's test episodes
  /// [i][j]: L[j][i] - L[i][i] of the run's held-out cross log-loss (model j on behaviour i's
  /// held-out data, minus model i's), the figure a run report gives, comparable to kl[i][j].
  std::vector<std::vector<double>> learned_heldout_gap;
  /// Under the learned policy instead of the exploration policy: learning seed 0's multi-module
  /// agent on its first policy_trials evaluation trials (the same trials `mmrl run` scores it on),
  /// every step scored by the ceiling's laws, by its own learned laws, and by its gate.
  int policy_trials = 0;
  core::Identifiability ceiling_on_policy, learned_on_policy;
  core::Estimate gate_on_policy;  ///< share of those steps the gate's module is the true behaviour's
  double seconds = 0.0;           ///< in all
  double estimate_seconds = 0.0;  ///< of which the estimator (the rest simulates episodes)
};

/// The bin of a decision's length tau (control steps): floor(log2 tau), so 1 | 2-3 | 4-7 | 8-15 | ...
/// (the length carries the speed of what changed; exact lengths would spread the laws too thin).
int LengthBin(int tau);

/// Turns one trial's control steps into the ceiling's steps, one per decision of the exploring
/// agent (core::RandomAgent at state changes): a decision starts at the first step and after one ends,
/// and ends when the observed cells or the landmark's bearing sector (with `heading` > 1) change,
/// `cap` steps pass or a terminal cell is reached;
/// without `decisions` every step is one. A decision that runs into a behaviour redraw is dropped
/// (its steps are under two behaviours), and so is one cut by a timeout (its length is unknown).
/// A step's context is the opponent's cell x the context list's index (the cell the most
/// significant), its outcome the next cell x the length bin. std::logic_error if the action changes inside a
/// decision (the agent and the segmenter disagree on where decisions end).
class DecisionSegmenter {
 public:
  /// The context is `context` (default: the heading sector when `heading` > 1, else none).
  DecisionSegmenter(int heading, int cap, int switch_steps, int terminal, bool decisions,
                    std::optional<ContextList> context = std::nullopt)
      : heading_(std::max(1, heading)),
        cap_(std::max(1, cap)),
        switch_steps_(switch_steps),
        terminal_(terminal),
        decisions_(decisions),
        context_(context ? std::move(*context) : ContextList::Default({.heading_sectors = heading_})) {}
  /// One control step (as sim::TransitionSink sees it); `emit` gets each finished decision.
  void Step(const core::Observation& from, int a, const core::Observation& to,
            const std::function<void(const core::LabelledStep&)>& emit);

 private:
  int heading_, cap_, switch_steps_, terminal_;
  bool decisions_;
  bool open_ = false, valid_ = true, pinned_ = false;
  core::Observation start_;
  int action_ = 0, age_ = 0, draw_ = 0, frames_ = 0, step_ = 0;
  int previous_action_ = -1, previous_cell_ = -1;  ///< of the decision before the open one (-1: none yet)
  int hold_age_ = 0;  ///< decisions in a row before the open one with the previous decision's action
  ContextList context_;
};

/// Peak bytes MeasureCeiling holds (test steps at most max_steps per episode, fit counts per block).
std::uint64_t CeilingMemory(const ExperimentConfig& config, const CeilingOptions& options);

/// Measures the ceiling of `config`'s observation design.
Ceiling MeasureCeiling(const ExperimentConfig& config, const CeilingOptions& options);

/// The seed stream of the ceiling's episodes (distinct from exploration's and evaluation's).
SeedPlan CeilingSeeds(const ExperimentConfig& config);

}  // namespace mmrl::bench
