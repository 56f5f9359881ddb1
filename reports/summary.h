// The numbers a report shows, computed from stored per-trial records only: per agent successes,
// outcomes, rate and Wilson interval; for each declared contrast the paired difference with
// Newcombe's interval, McNemar's exact p (paired) and Fisher's exact p (unpaired view).
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "reports/records.h"
#include "reports/stats.h"

namespace mmrl::reports {

/// One agent's line of the table.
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

/// Agent A against agent B on the same trial seeds.
struct Comparison {
  std::string a, b;
  PairedCounts pairs;
  double difference = 0.0;  ///< rate A - rate B
  Interval interval;        ///< Newcombe paired, 95%
  double fisher_p = 1.0;
  double mcnemar_p = 1.0;
  std::optional<double> paper_fisher_p;  ///< Fisher's p of the paper's own counts, when it reports both
};

/// Summary of a whole run.
struct Summary {
  std::vector<AgentSummary> agents;
  std::vector<Comparison> comparisons;  ///< the run's declared contrasts, in order
};

/// Summarises one agent's trials.
AgentSummary SummariseAgent(const AgentRecord& agent);
/// Compares A and B trial by trial; std::invalid_argument unless they ran the same seeds.
Comparison Compare(const AgentRecord& a, const AgentRecord& b);
/// Everything above for a run (contrasts whose agents did not both run are left out).
Summary Summarise(const RunRecord& run);

}  // namespace mmrl::reports
