#include "reports/summary.h"

#include <stdexcept>

namespace mmrl::reports {

AgentSummary SummariseAgent(const AgentRecord& agent) {
  AgentSummary s;
  s.name = agent.name;
  s.paper = agent.paper;
  s.trials = static_cast<long>(agent.trials.size());
  long success_steps = 0;
  for (const auto& t : agent.trials) {
    ++s.outcomes[t.outcome];
    if (t.success) {
      ++s.successes;
      success_steps += t.steps;
    }
  }
  if (s.trials > 0) {
    s.rate = static_cast<double>(s.successes) / static_cast<double>(s.trials);
    s.wilson = Wilson(s.successes, s.trials);
  }
  s.mean_steps_success = s.successes > 0 ? static_cast<double>(success_steps) / static_cast<double>(s.successes) : 0.0;
  return s;
}

Comparison Compare(const AgentRecord& a, const AgentRecord& b) {
  if (a.trials.size() != b.trials.size() || a.trials.empty()) {
    throw std::invalid_argument("Compare: '" + a.name + "' and '" + b.name + "' must have run the same non-empty set of trials");
  }
  Comparison c;
  c.a = a.name;
  c.b = b.name;
  for (std::size_t i = 0; i < a.trials.size(); ++i) {
    if (a.trials[i].seed != b.trials[i].seed) {
      throw std::invalid_argument("Compare: trial " + std::to_string(i) + " of '" + a.name + "' and '" + b.name +
                                  "' ran different seeds: the comparison would not be paired");
    }
    const bool sa = a.trials[i].success, sb = b.trials[i].success;
    if (sa && sb) ++c.pairs.both;
    else if (sa) ++c.pairs.a_only;
    else if (sb) ++c.pairs.b_only;
    else ++c.pairs.neither;
  }
  const long n = c.pairs.N();
  const long ka = c.pairs.both + c.pairs.a_only, kb = c.pairs.both + c.pairs.b_only;
  c.difference = static_cast<double>(ka - kb) / static_cast<double>(n);
  c.interval = NewcombePairedDifference(c.pairs);
  c.fisher_p = FisherExactTwoSided(ka, n, kb, n);
  c.mcnemar_p = McNemarExact(c.pairs);
  if (a.paper && b.paper) {
    c.paper_fisher_p = FisherExactTwoSided(a.paper->successes, a.paper->trials, b.paper->successes, b.paper->trials);
  }
  return c;
}

Summary Summarise(const RunRecord& run) {
  Summary s;
  for (const auto& a : run.agents) s.agents.push_back(SummariseAgent(a));
  for (const auto& contrast : run.contrasts) {
    const AgentRecord *a = run.Agent(contrast.a), *b = run.Agent(contrast.b);
    if (a && b) s.comparisons.push_back(Compare(*a, *b));
  }
  return s;
}

}  // namespace mmrl::reports
