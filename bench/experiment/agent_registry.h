// The agents a run can evaluate, one registry entry each: name, what it is, what it needs, the
// paper's Table 1 value where the paper reports one, and the contrasts declared for it before
// anything runs. Adding an agent (a gate variant, a control) is one entry in agent_registry.cpp;
// the config check, the experiment, the report and the figures all read this table.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/agent.h"
#include "core/learned_agents.h"
#include "sim/sim_config.h"

namespace mmrl::bench {

/// What a factory may build an agent from.
struct AgentContext {
  const sim::TrialSpec* spec = nullptr;                ///< the evaluation spec
  std::shared_ptr<const core::LearnedSystem> system;  ///< the learned modules; null before learning
};

/// A success count the paper reports (Table 1).
struct PaperResult {
  long successes = 0;
  long trials = 0;
};

/// One registered agent.
struct AgentEntry {
  std::string name;
  std::string description;
  bool needs_learning = false;  ///< built on the learned system (explore, fit, plan first)
  bool reads_truth = false;     ///< sees the opponent's true behaviour (a ceiling, not a method)
  bool reads_gate = false;      ///< its behaviour depends on gate.* settings
  std::optional<PaperResult> paper;        ///< the paper's Table 1 value, if it reports one
  std::vector<std::string> compared_with;  ///< contrasts "this - other", declared before running
  std::function<std::unique_ptr<core::Agent>(const AgentContext&)> make;
};

/// Every registered agent, in a fixed order.
const std::vector<AgentEntry>& Agents();
/// The entry named `name`, or nullptr.
const AgentEntry* FindAgent(const std::string& name);
/// Builds agent `name`; std::invalid_argument when it is unknown or needs a system that is missing.
std::unique_ptr<core::Agent> MakeAgent(const std::string& name, const AgentContext& context);

}  // namespace mmrl::bench
