// The identifiability ceiling of an observation design, measured from the simulator: `mmrl
// identifiability`. Runs many exploration episodes (the same spec, cells, actions and random
// policy as learning, on a seed stream of its own), fits each behaviour's true law of the
// discretised opponent transition on most of them and scores the rest (core/identifiability.h):
// per-step KL between behaviours, mutual information, the Bayes-optimal filter's accuracy by
// time since a redraw. Beside it, learning seed 0's own models (fitted on explore.episodes as a
// run fits them) are scored on the same test episodes, and on the run's own held-out episodes as
// the run report does: how far the learned system is from the ceiling.
#pragma once

#include <string>
#include <vector>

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
  /// sectors, joins the opponent's cell as the context: P_b(o' | o, h, a). 0: off.
  int heading_sectors = 0;
  /// Decisions at state changes: exploration holds each random action until the observed cells
  /// change or this many control steps pass, and a transition is one such decision, its outcome
  /// (next opponent cell, the bin floor(log2) of the control steps it lasted). 0: off (a
  /// transition per control step).
  int decide_at_changes = 0;
  bool learned = true;    ///< also score learning seed 0's models (only for the pipeline's own design)
  int threads = 0;
  bool progress = false;
};

/// What `mmrl identifiability` reports.
struct Ceiling {
  std::vector<std::string> behaviours;
  int fit_episodes = 0, test_episodes = 0;
  int period_steps = 0;           ///< control steps per behaviour period (the filter's horizon)
  int heading_sectors = 0, decide_at_changes = 0;  ///< the design measured (CeilingOptions)
  double control_period = 0.0;    ///< s per step
  core::Identifiability ceiling;  ///< laws fitted on every fit episode (4 groups: standard errors of test and fit)
  bool learned = false;
  int learned_episodes = 0;
  core::Identifiability learned_on_test;  ///< learning seed 0's laws (model.prior) on the ceiling's test episodes
  /// [i][j]: L[j][i] - L[i][i] of the run's held-out cross log-loss (model j on behaviour i's
  /// held-out data, minus model i's), the figure a run report gives, comparable to kl[i][j].
  std::vector<std::vector<double>> learned_heldout_gap;
  double seconds = 0.0;           ///< in all
  double estimate_seconds = 0.0;  ///< of which the estimator (the rest simulates episodes)
};

/// Peak bytes MeasureCeiling holds (test steps at most max_steps per episode, fit counts per block).
std::uint64_t CeilingMemory(const ExperimentConfig& config, const CeilingOptions& options);

/// Measures the ceiling of `config`'s observation design.
Ceiling MeasureCeiling(const ExperimentConfig& config, const CeilingOptions& options);

/// The seed stream of the ceiling's episodes (distinct from exploration's and evaluation's).
SeedPlan CeilingSeeds(const ExperimentConfig& config);

}  // namespace mmrl::bench
