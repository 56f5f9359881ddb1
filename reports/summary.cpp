#include "reports/summary.h"

#include <stdexcept>

namespace mmrl::reports {

AgentSummary SummariseAgent(const std::string& name, const std::vector<sim::TrialResult>& trials) {
  AgentSummary s;
  s.name = name;
  s.trials = static_cast<long>(trials.size());
  long success_steps = 0;
  for (const auto& t : trials) {
    switch (t.outcome) {
      case sim::Outcome::kCaught: ++s.successes; success_steps += t.steps; break;
      case sim::Outcome::kCollided: ++s.collided; break;
      case sim::Outcome::kTimeout: ++s.timeouts; break;
      case sim::Outcome::kInvalid: ++s.invalid; break;
    }
  }
  if (s.trials > 0) {
    s.rate = static_cast<double>(s.successes) / s.trials;
    s.wilson = Wilson(s.successes, s.trials);
  }
  s.mean_steps_success = s.successes > 0 ? static_cast<double>(success_steps) / s.successes : 0.0;
  return s;
}

Comparison Compare(const bench::AgentRun& a, const bench::AgentRun& b) {
  if (a.trials.size() != b.trials.size() || a.trials.empty()) {
    throw std::invalid_argument("Compare: the agents must have run the same non-empty set of trials");
  }
  Comparison c;
  c.a = a.name;
  c.b = b.name;
  for (std::size_t i = 0; i < a.trials.size(); ++i) {
    const bool sa = a.trials[i].Success(), sb = b.trials[i].Success();
    if (sa && sb) ++c.pairs.both;
    else if (sa) ++c.pairs.a_only;
    else if (sb) ++c.pairs.b_only;
    else ++c.pairs.neither;
  }
  const long n = c.pairs.N();
  const long ka = c.pairs.both + c.pairs.a_only, kb = c.pairs.both + c.pairs.b_only;
  c.difference = static_cast<double>(ka - kb) / n;
  c.interval = NewcombePairedDifference(c.pairs);
  c.fisher_p = FisherExactTwoSided(ka, n, kb, n);
  c.mcnemar_p = McNemarExact(c.pairs);
  return c;
}

Summary Summarise(const bench::ExperimentResult& result) {
  Summary s;
  for (const auto& a : result.agents) s.agents.push_back(SummariseAgent(a.name, a.trials));
  const std::pair<const char*, const char*> pairs[] = {
      {"multi-module", "one-module"}, {"oracle", "multi-module"}, {"multi-module", "random"}};
  for (const auto& [x, y] : pairs) {
    const auto *a = result.Agent(x), *b = result.Agent(y);
    if (a && b) s.comparisons.push_back(Compare(*a, *b));
  }
  return s;
}

}  // namespace mmrl::reports
