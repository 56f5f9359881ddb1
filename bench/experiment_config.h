// The whole configuration of a run, as plain data with defaults. Only bench/ reads YAML into it
// (config_loader.h); tests and benchmarks build it in code.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "sim/sim_config.h"

namespace mmrl::bench {

/// Evaluation trials.
struct EvalConfig {
  int trials = 2000;  ///< trials per agent, >= 1 (the same seeds for every agent: paired design)
};

/// Everything one run needs.
struct ExperimentConfig {
  std::string name = "experiment";  ///< shown in reports
  std::uint64_t seed = 1;           ///< base seed of every trial seed
  sim::TrialSpec spec;
  EvalConfig eval;

  /// Throws std::invalid_argument whose message starts with the offending dotted key.
  void Validate() const;
};

}  // namespace mmrl::bench
