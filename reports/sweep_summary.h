// A sweep's numbers: for every point and every gated agent, the success rate and identification
// accuracy over the learning seeds (t intervals across seeds, never pooled trials), and against
// each baseline (one-module, oracle, the best fixed module chosen on the other seeds) the per-seed
// paired difference with its t interval and p-value, adjusted across all points and gated agents
// of the sweep by Holm (family-wise) and Benjamini-Hochberg (false discovery rate).
#pragma once

#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "common/records.h"
#include "reports/summary.h"

namespace mmrl::reports {

/// One point of a sweep: its settings and its whole run.
struct SweepPointRecord {
  int index = 0;
  std::string id;                                             ///< "gate.lambda=5,gate.window=10"
  std::vector<std::pair<std::string, std::string>> settings;  ///< the swept keys and their values here
  RunRecord run;
};

/// A whole sweep.
struct SweepRecord {
  std::string name, base_config, sweep_text, revision;
  std::uint64_t seed = 0;
  std::vector<std::string> axes;  ///< swept keys, in sweep order
  std::vector<SweepPointRecord> points;
  double seconds = 0.0;
  std::string reuse;  ///< what the stage caches saved, in words
};

/// A gated agent at one point against one baseline.
struct SweepContrast {
  std::string baseline;
  ContrastSummary contrast;         ///< agent - baseline over the learning seeds
  double holm_p = 1.0, bh_p = 1.0;  ///< adjusted over every (point, gated agent) of the sweep
};

/// A gated agent's adaptive budget at one point (sequential.h in bench/experiment): per learning
/// seed its trials stopped once the e-value against `baseline` reached 1/alpha. The e-values of
/// the seeds multiply (independent learned systems) to one for "equal to the baseline on every
/// learned system"; e-BH adjusts them over the sweep's cells.
struct SweepStop {
  std::string baseline;
  double alpha = 0.05;
  int seeds = 0, decided = 0;  ///< learning seeds with a stop record / that stopped decided
  int agent_better = 0;        ///< decided seeds where the agent won more discordant pairs
  double log_e = 0.0;          ///< sum over the seeds of log E (natural log)
  double ebh = 1.0;            ///< e-BH adjusted level over the sweep (reject at FDR alpha iff <= alpha)
};

/// A gated agent at one point.
struct SweepCell {
  int point = 0;
  std::string agent;
  MeanInterval rate;
  MeanInterval accuracy;            ///< identification accuracy (n = 0 without diagnostics)
  int median_latency = -1;          ///< steps from a switch to the right module, pooled Kaplan-Meier; -1: never half
  double identified_within_30 = 0;  ///< share of switches identified within 30 steps (pooled)
  long trials = 0;                  ///< per learning seed (the mean when an adaptive budget stopped some early)
  long min_trials = 0, max_trials = 0;           ///< fewest and most trials on one learning seed
  long pooled_successes = 0, pooled_trials = 0;  ///< over all seeds (for reference: not independent trials)
  Interval wilson, clopper_pearson;              ///< of the pooled counts (for reference only)
  std::vector<SweepContrast> vs;  ///< over the trials both ran on each seed (an adaptive unit may have stopped)
  std::optional<SweepStop> stop;  ///< units run with an adaptive budget only
};

/// The run report's declared contrasts (agent registry) at one point, their Holm p adjusted over
/// every (point, declared contrast) of the sweep (distinct results counted once), replacing the
/// run's own within-point adjustment.
struct SweepDeclared {
  int point = 0;
  std::vector<ContrastSummary> contrasts;  ///< in declared order, those whose agents ran
};

/// Everything the sweep report shows.
struct SweepSummary {
  std::vector<std::string> gated_agents, baselines;
  std::vector<SweepCell> cells;             ///< point-major, then gated agent
  std::vector<AgentAcross> baseline_rates;  ///< the baselines at the first point (they do not read gate.*)
  /// The baselines at every point, by point: they differ between points when the sweep varies
  /// more than gate.* (camera cells, opponent speed, ...).
  std::vector<std::vector<AgentAcross>> baseline_rates_by_point;
  int learn_seeds = 0;
  std::map<std::string, int>
      hypotheses;                       ///< per baseline: distinct results adjusted over (identical points count once)
  std::vector<SweepDeclared> declared;  ///< per point: the declared contrasts (oracle - best:fixed, ...)
  int declared_hypotheses = 0;          ///< distinct results their Holm adjustment runs over
  int adaptive_hypotheses = 0;          ///< distinct e-values adjusted by e-BH (0: no adaptive budgets)
  std::string adaptive_baseline;        ///< the stopping rule's baseline and level (one rule per sweep)
  double adaptive_alpha = 0.05;
  long adaptive_trials_run = 0, adaptive_budget = 0;  ///< gated trials run / the trials a fixed budget would run
};

/// The numbers of a sweep; baselines are those of one-module, oracle and best:fixed that ran.
SweepSummary SummariseSweep(const SweepRecord& sweep);

}  // namespace mmrl::reports
