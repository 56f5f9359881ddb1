// The numbers a report shows, computed from stored per-trial results only: per agent successes,
// rate and Wilson interval; for multi-module against one-module the paired difference with
// Newcombe's interval, Fisher's exact p (unpaired view) and McNemar's exact p (paired view).
#pragma once

#include <string>
#include <vector>

#include "bench/experiment/experiment.h"
#include "reports/stats.h"

namespace mmrl::reports {

/// One agent's line of the table.
struct AgentSummary {
  std::string name;
  long successes = 0, trials = 0;
  long collided = 0, timeouts = 0, invalid = 0;
  double rate = 0.0;
  Interval wilson;
  double mean_steps_success = 0.0;  ///< mean episode length of successes (control steps)
};

/// Agent A against agent B on the same trial seeds.
struct Comparison {
  std::string a, b;
  PairedCounts pairs;
  double difference = 0.0;  ///< rate A - rate B
  Interval interval;        ///< Newcombe paired, 95%
  double fisher_p = 1.0;
  double mcnemar_p = 1.0;
};

/// Summary of a whole run.
struct Summary {
  std::vector<AgentSummary> agents;
  std::vector<Comparison> comparisons;  ///< multi-module vs one-module first, when both ran
};

/// Summarises one agent's trials.
AgentSummary SummariseAgent(const std::string& name, const std::vector<sim::TrialResult>& trials);
/// Compares A and B trial by trial (same length, same seeds).
Comparison Compare(const bench::AgentRun& a, const bench::AgentRun& b);
/// Everything above for a run.
Summary Summarise(const bench::ExperimentResult& result);

}  // namespace mmrl::reports
