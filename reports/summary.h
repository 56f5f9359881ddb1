// The numbers a report shows, computed from stored per-trial records only.
//   Per learning seed: per agent successes, outcomes, rate and Wilson interval; for each declared
//   contrast the trial-level paired difference (Newcombe), McNemar's exact p (paired) and Fisher's
//   exact p (unpaired view). These are conditional on that one learned system.
//   Across learning seeds (the unit of inference): per agent the mean rate with a t interval; per
//   declared contrast the per-seed paired differences, their t interval and p, Holm-adjusted over
//   the contrasts; "best:<group>" picked for each seed on the other seeds (leave one seed out).
//   Identification diagnostics per agent with modules, pooled and across seeds.
#pragma once

#include <cmath>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "common/records.h"
#include "reports/stats.h"

namespace mmrl::reports {

/// One agent's line of the table on one learned system.
struct AgentSummary {
  std::string name;
  long successes = 0, trials = 0;
  std::map<std::string, long> outcomes;  ///< trials per outcome name
  double rate = 0.0;
  Interval wilson;
  double mean_steps_success = 0.0;  ///< mean episode length of successes (control steps)
  std::optional<PublishedRate> paper;

  /// Trials that ended with `outcome` (0 when none did).
  long Outcome(const std::string& outcome) const {
    const auto it = outcomes.find(outcome);
    return it == outcomes.end() ? 0 : it->second;
  }
};

/// Agent A against agent B on the same trial seeds of one learned system.
struct Comparison {
  std::string a, b;
  PairedCounts pairs;       ///< over the trials both ran (pairs.N())
  double difference = 0.0;  ///< rate A - rate B
  Interval interval;        ///< Newcombe paired, 95%
  double fisher_p = 1.0;
  double mcnemar_p = 1.0;
  std::optional<double> barnard_p;       ///< Barnard's unconditional exact p (unpaired; learning seed 0's tests only)
  std::optional<double> paper_fisher_p;  ///< Fisher's p of the paper's own counts, when it reports both
  bool descriptive_only = false;         ///< A or B stopped by an adaptive budget: these fixed-n tests do not hold
};

/// One learning seed's table and trial-level tests.
struct SeedSummary {
  int index = 0;
  std::vector<AgentSummary> agents;
  std::vector<Comparison> comparisons;  ///< declared contrasts, "best:" resolved for this seed
};

/// One agent over the learning seeds.
struct AgentAcross {
  std::string name, description;
  std::optional<PublishedRate> paper;
  std::vector<double> rates;  ///< by learning seed
  MeanInterval mean;          ///< t over the seeds' rates
  double min = 0.0, max = 0.0;
  long successes = 0, trials = 0;        ///< pooled (for reference only: trials are not independent across one system)
  std::map<std::string, long> outcomes;  ///< pooled
};

/// A declared contrast over the learning seeds.
struct ContrastSummary {
  std::string a, b, question;
  std::vector<std::string> a_used, b_used;  ///< the concrete agent on each seed (differs from a/b for "best:")
  std::vector<double> differences;          ///< per learning seed, rate A - rate B on the seed's paired trials
  MeanInterval mean;                        ///< t over the seeds
  double holm_p = 1.0;                      ///< NaN with one seed
  double margin = 0.0;                      ///< the declared equivalence margin (0: none)
  double tost_p = std::nan("");             ///< TOST within +-margin across seeds (EquivalenceP); NaN: no test
  double tost_holm_p = std::nan("");        ///< Holm over the same family as holm_p
  int seeds_a_better = 0;                   ///< seeds with difference > 0
  bool leave_one_out = true;                ///< "best:" chosen on other seeds (false with one seed: in-sample)
  bool descriptive_only = false;            ///< an agent of it stopped by an adaptive budget: the t test does not hold
};

/// The identification record of one agent over the learning seeds.
struct DiagnosticsSummary {
  std::string name;
  std::vector<double> accuracy;  ///< per learning seed: steps in the true behaviour's module / steps
  MeanInterval mean_accuracy;
  std::vector<std::vector<long>> confusion;  ///< pooled [true behaviour][module]
  std::vector<SurvivalPoint> latency;        ///< Kaplan-Meier of switch-to-right-module latency, pooled
  long switches = 0, censored = 0;
  int median_latency = -1;            ///< steps; -1: the curve never reaches 0.5
  double identified_within_30 = 0.0;  ///< 1 - S(29): identified within 30 steps (1 s) of a switch
  double mean_entropy = -1.0;         ///< nats per step; -1 without gates
  double disagreement = 0.0;          ///< share of its steps whose state the modules act differently in
  double costly = 0.0;                ///< share of its steps acted unlike the true module would
  /// [true behaviour] share of its steps whose opponent was pinned (truth: driven, moving < 2 mm;
  /// 0 for a store written before it was recorded)
  std::vector<double> pinned_share;
};

/// What self module assignment found over the learning seeds (learn.assignment: self).
struct SelfAssignmentSummary {
  int behaviours = 0;                ///< the true number
  std::vector<int> seeds;            ///< the learning seeds that self-assigned (the index of the vectors below)
  std::vector<int> modules;          ///< per learning seed, modules created
  std::vector<double> purity;        ///< per seed, over all transitions
  std::vector<double> worst_purity;  ///< per seed, its least pure module's
  std::vector<double> ari;           ///< per seed, adjusted Rand index against the behaviours
  MeanInterval mean_modules, mean_purity, mean_ari;  ///< t over the seeds
  int seeds_right_count = 0;                         ///< seeds that created exactly `behaviours` modules
  int seeds_one_module = 0;                          ///< seeds that created one module
  double mean_seconds = 0.0;                         ///< assignment + planning per seed
};

/// The self-assignment summary of `run`, or nullopt when no seed self-assigned.
std::optional<SelfAssignmentSummary> SummariseSelfAssignment(const RunRecord& run);

/// Summary of a whole run.
struct Summary {
  std::vector<SeedSummary> seeds;
  std::vector<AgentAcross> agents;                       ///< in report order
  std::vector<ContrastSummary> contrasts;                ///< declared, in order, those whose agents ran
  std::vector<DiagnosticsSummary> diagnostics;           ///< agents with modules, in report order
  std::vector<std::vector<double>> cross_logloss;        ///< mean over seeds, [model][behaviour's module]
  std::optional<SelfAssignmentSummary> self_assignment;  ///< learn.assignment: self only
  int learn_seeds = 0;
  long trials_per_seed = 0;
  std::vector<std::string> adaptive_agents;  ///< agents that ran with an adaptive budget (a stop on some seed)
};

/// Summarises one agent's trials.
AgentSummary SummariseAgent(const AgentRecord& agent);
/// Compares A and B trial by trial on the trials both ran: all of them, or, when the shorter is an
/// adaptive unit that stopped early (its stop names its length), its trials. std::invalid_argument
/// when they share none, differ in length otherwise, or a shared trial index ran different seeds.
Comparison Compare(const AgentRecord& a, const AgentRecord& b);
/// A contrast over the learning seeds of `run` ("best:<group>" resolved per seed, leave one seed
/// out); the trial-level comparison of every seed into `per_seed`. nullopt when an agent of it did
/// not run. The Holm adjustment is left to the caller (it depends on the family).
std::optional<ContrastSummary> CompareAcrossSeeds(const RunRecord& run, const Contrast& contrast,
                                                  std::vector<Comparison>* per_seed = nullptr);
/// Everything above for a run (std::invalid_argument if its seeds ran different agents).
Summary Summarise(const RunRecord& run);

}  // namespace mmrl::reports
