// The agents a run can evaluate, one registry entry each: name, what it is, what it needs, the
// paper's Table 1 value where the paper reports one, and the group it competes in. The contrasts
// of a run are declared here too, before anything runs. Adding an agent (a gate variant, a
// control) is one entry in agent_registry.cpp; the config check, the experiment, the report and
// the figures all read these tables.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/records.h"
#include "core/agent.h"
#include "core/learned_agents.h"
#include "core/shuffled_agent.h"
#include "sim/sim_config.h"

namespace mmrl::bench {

/// What a factory may build an agent from.
struct AgentContext {
  const sim::TrialSpec* spec = nullptr;               ///< the evaluation spec
  std::shared_ptr<const core::LearnedSystem> system;  ///< the learned modules; null before learning
  /// The gated agent's module runs on this learned system (for the shuffled-gate control).
  std::shared_ptr<const std::vector<core::ModuleRun>> gate_runs;
  /// The self-assigned modules (learn.assignment: self); null otherwise.
  std::shared_ptr<const core::LearnedSystem> self_system;
  core::ActingSettings acting;  ///< the evaluation's gate.* and eval.decision_steps
};

/// One registered agent. Rows name their fields (agent_registry.cpp), and code decides by these
/// fields, never by an agent's name.
struct AgentEntry {
  std::string name;
  std::string description;
  std::function<std::unique_ptr<core::Agent>(const AgentContext&)> make;
  bool needs_learning = false;  ///< built on the learned system (explore, fit, plan first)
  bool reads_truth = false;     ///< sees the opponent's true behaviour (a ceiling, not a method)
  bool reads_gate = false;      ///< its behaviour depends on gate.* settings
  bool needs_self = false;      ///< acts with the self-assigned modules (learn.assignment: self)
  /// Replays the module runs of the agent that provides them (provides_gate_runs; evaluated after it).
  bool needs_gate_runs = false;
  /// The gated agent whose module runs a replaying control (shuffled-gate) replays: one row.
  bool provides_gate_runs = false;
  /// The agent whose own policy the identifiability ceiling scores its gate on: one row.
  bool ceiling_policy = false;
  /// The behaviour whose module it acts with alone (a fixed-module control): the run must learn
  /// that module (opponent.behaviours lists it). "" for none.
  std::string needs_module;
  std::optional<records::PublishedRate> paper;  ///< the paper's Table 1 value, if it reports one
  /// A group whose best member a contrast may name as "best:<group>" ("fixed": one module for
  /// the whole trial; "gate": the gates other than eq. 3). "" for none.
  std::string group;
};

/// A contrast declared before running: rate(a) - rate(b) on the same trial seeds. "best:<group>"
/// stands for the group's best member, chosen on the other learning seeds than the one scored.
struct DeclaredContrast {
  std::string a, b;
  std::string question;  ///< what it asks, in words
};

/// The contrasts every report tests (those whose agents all ran), in order; their p-values are
/// adjusted together (Holm).
const std::vector<DeclaredContrast>& DeclaredContrasts();

/// Every registered agent, in a fixed order.
const std::vector<AgentEntry>& Agents();
/// The entry named `name`, or nullptr.
const AgentEntry* FindAgent(const std::string& name);
/// The agent whose module runs replaying controls replay (the row with provides_gate_runs).
const AgentEntry& GateRunsSource();
/// The agent whose policy the identifiability ceiling scores (the row with ceiling_policy).
const AgentEntry& CeilingPolicyAgent();
/// True when agent `name` is registered and provides the gate runs others replay.
bool ProvidesGateRuns(const std::string& name);
/// True when agent `name`'s results can depend on gate.* (it reads the gate or replays its runs;
/// unknown names count as dependent).
bool DependsOnGate(const std::string& name);
/// Builds agent `name`; std::invalid_argument when it is unknown or needs a system that is missing.
std::unique_ptr<core::Agent> MakeAgent(const std::string& name, const AgentContext& context);

}  // namespace mmrl::bench
