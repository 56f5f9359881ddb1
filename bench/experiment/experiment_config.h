// The whole configuration of a run, as plain data with defaults. Only bench/ reads YAML into it
// (config_loader.h); tests and benchmarks build it in code.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/learning_config.h"
#include "sim/sim_config.h"
#include "solver/value_iteration.h"

namespace mmrl::bench {

/// The random exploration that gathers experience (section 4.1: "the learning agent behaves
/// randomly while it gathers the data ... and builds up models").
struct ExploreConfig {
  int episodes = 6000;     ///< exploration episodes, run in parallel, >= 1
  int max_steps = 300;     ///< control steps per episode at most, >= 1
  int hold_steps = 8;      ///< a random action is held this many control steps (8: 0.26 s, the robot reaches speed), >= 1
  bool spawn_anywhere = true;  ///< robot, ball and opponent start anywhere on the field (all cells get visited)
};

/// Evaluation trials.
struct EvalConfig {
  int trials = 2000;  ///< trials per agent, >= 1 (the same seeds for every agent: paired design)
  std::vector<std::string> agents = {"multi-module", "one-module", "oracle", "random"};  ///< agents to evaluate
};

/// Everything one run needs.
struct ExperimentConfig {
  std::string name = "experiment";  ///< shown in reports
  std::uint64_t seed = 1;           ///< base seed of every trial seed
  sim::TrialSpec spec;
  ExploreConfig explore;
  core::ModelConfig model;
  solver::ValueIterationConfig planner;
  core::GateConfig gate;
  EvalConfig eval;

  /// The spec exploration episodes run in (spawn anywhere, exploration episode length).
  sim::TrialSpec ExplorationSpec() const;
  /// Throws std::invalid_argument whose message starts with the offending dotted key.
  void Validate() const;
};

/// The agents `eval.agents` may name.
const std::vector<std::string>& KnownAgents();

}  // namespace mmrl::bench
