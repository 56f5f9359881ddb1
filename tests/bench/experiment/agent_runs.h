// Reading one learning seed's agent runs in experiment tests (positive control, self assignment).
#pragma once

#include <stdexcept>
#include <string>

#include "bench/experiment/experiment.h"

namespace mmrl::bench::test {

/// The run of agent `name` on `seed`; std::runtime_error when it did not run.
inline const AgentRun& Agent(const LearnSeedResult& seed, const std::string& name) {
  for (const auto& a : seed.agents) {
    if (a.name == name) return a;
  }
  throw std::runtime_error("no agent " + name);
}

/// Share of its trials that caught the ball.
inline double Rate(const AgentRun& run) {
  long caught = 0;
  for (const auto& t : run.trials) caught += t.Success();
  return static_cast<double>(caught) / static_cast<double>(run.trials.size());
}

/// Identification accuracy: steps in the true behaviour's module / steps with a module.
inline double Accuracy(const AgentRun& run) {
  return static_cast<double>(run.diagnostics->correct) / static_cast<double>(run.diagnostics->steps);
}

}  // namespace mmrl::bench::test
