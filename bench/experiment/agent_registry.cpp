#include "bench/experiment/agent_registry.h"

#include <algorithm>
#include <stdexcept>

#include "bench/experiment/experiment_config.h"
#include "common/registry.h"
#include "core/baseline_agents.h"
#include "core/shuffled_agent.h"

// Rows name the fields they set (designated initializers); the others keep their defaults, which
// is what GCC's -Wmissing-field-initializers warns of.
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"

namespace mmrl::bench {
namespace {

std::function<std::unique_ptr<core::Agent>(const AgentContext&)> Modules(core::AgentKind kind) {
  return [kind](const AgentContext& c) -> std::unique_ptr<core::Agent> {
    return std::make_unique<core::ModuleAgent>(c.system, kind, c.acting);
  };
}

// A multi-module agent whose gate kind and acting rule are the entry's; every other gate.*
// setting (window, lambda, signal) is the run's.
std::function<std::unique_ptr<core::Agent>(const AgentContext&)> Gated(std::string kind, std::string act) {
  return [kind, act](const AgentContext& c) -> std::unique_ptr<core::Agent> {
    core::ActingSettings acting = c.acting;
    acting.gate.kind = kind;
    acting.gate.act = act;
    return std::make_unique<core::ModuleAgent>(c.system, core::AgentKind::kMultiModule, acting);
  };
}

std::vector<AgentEntry> MakeTable() {
  std::vector<AgentEntry> t;
  t.push_back({.name = "multi-module",
               .description = "the paper's system: the gate of eq. 3 (gate.*) picks the module that acts",
               .make = Modules(core::AgentKind::kMultiModule),
               .needs_learning = true,
               .reads_gate = true,
               .provides_gate_runs = true,
               .ceiling_policy = true,
               .paper = records::PublishedRate{61, 100}});
  // Gate variants (gate.kind / gate.act fixed here, the other gate.* settings read from the run).
  const auto gate_variant = [](std::string name, std::string description, std::string kind, std::string act) {
    return AgentEntry{.name = std::move(name),
                      .description = std::move(description),
                      .make = Gated(std::move(kind), std::move(act)),
                      .needs_learning = true,
                      .reads_gate = true,
                      .group = "gate"};
  };
  t.push_back(gate_variant(
      "likelihood-gate",
      "multi-module with the likelihood gate: sum of log p over the last T steps (MOSAIC-style, no lambda)",
      "likelihood", "select"));
  t.push_back(
      gate_variant("filter-gate",
                   "multi-module with the exact Bayesian filter over modules, reset at the behaviour redraws (knows S)",
                   "filter", "select"));
  t.push_back(gate_variant("filter-qmdp", "the filter's belief, acting by QMDP: argmax_a sum_i b_i Q_i(s, a)", "filter",
                           "qmdp"));
  t.push_back(gate_variant(
      "hmm-gate",
      "multi-module with an HMM forward filter over modules, switching hazard 1/T per step (not told the period)",
      "hmm", "select"));
  // The paper's future work: modules created and fed from unlabelled experience (learn.assignment: self).
  t.push_back(
      {.name = "self-assignment",
       .description =
           "self-assigned modules (created from the unlabelled exploration stream) with the run's gate (gate.*)",
       .make = [](const AgentContext& c) -> std::unique_ptr<core::Agent> {
         if (!c.self_system) {
           throw std::invalid_argument("agent 'self-assignment' needs self-assigned modules (learn.assignment: self)");
         }
         return std::make_unique<core::ModuleAgent>(c.self_system, core::AgentKind::kMultiModule, c.acting);
       },
       .needs_learning = true,
       .reads_gate = true,
       .needs_self = true});
  t.push_back({.name = "one-module",
               .description = "one model of all the experience pooled, one policy",
               .make = Modules(core::AgentKind::kOneModule),
               .needs_learning = true,
               .paper = records::PublishedRate{50, 100}});
  t.push_back({.name = "oracle",
               .description = "the module of the opponent's true behaviour at every step (reads the truth)",
               .make = Modules(core::AgentKind::kOracle),
               .needs_learning = true,
               .reads_truth = true});
  t.push_back(
      {.name = "shuffled-gate",
       .description = "control: modules replayed in runs drawn from multi-module's own, blind to the observations",
       .make = [](const AgentContext& c) -> std::unique_ptr<core::Agent> {
         if (!c.gate_runs) {
           throw std::invalid_argument("agent 'shuffled-gate' needs the module runs of '" + GateRunsSource().name +
                                       "'");
         }
         return std::make_unique<core::ShuffledModuleAgent>(c.system, c.gate_runs, c.acting.decision_steps);
       },
       .needs_learning = true,
       .needs_gate_runs = true});
  t.push_back({.name = "random",
               .description = "a uniformly random action every step (the floor)",
               .make = [](const AgentContext& c) -> std::unique_ptr<core::Agent> {
                 return std::make_unique<core::RandomAgent>(c.spec->Actions().Size());
               }});
  t.push_back({.name = "chaser",
               .description = "scripted: turns to the ball's true bearing and drives at it, ignoring the opponent",
               .make = [](const AgentContext& c) -> std::unique_ptr<core::Agent> {
                 return std::make_unique<core::ChaserAgent>(c.spec->Actions());
               },
               .reads_truth = true});
  // Controls: one module for the whole trial, no gate, for every behaviour's module. They show
  // what identification can add over simply picking a module (the gate study's baseline).
  for (const auto& behaviour : sim::BehaviourNames()) {
    t.push_back({.name = "fixed-" + behaviour,
                 .description = "control: the '" + behaviour + "' module for the whole trial, no gate",
                 .make = [behaviour](const AgentContext& c) -> std::unique_ptr<core::Agent> {
                   const auto& names = c.system->map.Names();
                   const auto it = std::find(names.begin(), names.end(), behaviour);
                   if (it == names.end()) {
                     throw std::invalid_argument("agent 'fixed-" + behaviour + "': this run has no module '" +
                                                 behaviour + "' (see opponent.behaviours)");
                   }
                   return std::make_unique<core::ModuleAgent>(c.system, core::AgentKind::kFixed, c.acting,
                                                              static_cast<int>(it - names.begin()));
                 },
                 .needs_learning = true,
                 .needs_module = behaviour,
                 .group = "fixed"});
  }
  return t;
}

// The one row with `capability`: the table is wrong (a programming error) without exactly one.
const AgentEntry& TheOneWith(bool AgentEntry::*capability, const char* what) {
  const AgentEntry* found = nullptr;
  for (const auto& e : Agents()) {
    if (!(e.*capability)) continue;
    if (found != nullptr) throw std::logic_error(std::string("agent registry: two rows are ") + what);
    found = &e;
  }
  if (found == nullptr) throw std::logic_error(std::string("agent registry: no row is ") + what);
  return *found;
}

}  // namespace

const std::vector<DeclaredContrast>& DeclaredContrasts() {
  static const std::vector<DeclaredContrast> table = {
      {"multi-module", "one-module", "the paper's claim: do modules and the gate beat one pooled model?"},
      {"multi-module", "best:fixed", "does gating beat simply using the best single module for the whole trial?"},
      {"oracle", "best:fixed",
       "are the modules competent: does knowing the true behaviour beat the best single module?"},
      {"oracle", "multi-module", "what could perfect identification still add over the gate?"},
      {"multi-module", "shuffled-gate",
       "do the gate's choices carry information, beyond its module frequencies and dwell times?"},
      {"best:gate", "multi-module", "does a better gate than eq. 3 help?"},
      {"self-assignment", "multi-module",
       "what does assigning modules from the data alone cost against the labelled modules?"},
      {"self-assignment", "one-module", "do self-assigned modules beat one pooled model?"},
      {"self-assignment", "best:fixed", "do self-assigned modules with the gate beat the best single labelled module?"},
  };
  return table;
}

const std::vector<AgentEntry>& Agents() {
  static const std::vector<AgentEntry> table = MakeTable();
  return table;
}

const AgentEntry* FindAgent(const std::string& name) { return FindRow(Agents(), name); }

const AgentEntry& GateRunsSource() {
  static const AgentEntry& e = TheOneWith(&AgentEntry::provides_gate_runs, "the source of the gate runs");
  return e;
}

const AgentEntry& CeilingPolicyAgent() {
  static const AgentEntry& e = TheOneWith(&AgentEntry::ceiling_policy, "the ceiling's policy");
  return e;
}

bool ProvidesGateRuns(const std::string& name) {
  const AgentEntry* e = FindAgent(name);
  return e != nullptr && e->provides_gate_runs;
}

bool IsKnownAgent(const std::string& name) { return FindAgent(name) != nullptr; }

std::string KnownAgentNames() { return RowNames(Agents()); }

bool DependsOnGate(const std::string& name) {
  const AgentEntry* e = FindAgent(name);
  return e == nullptr || e->reads_gate || e->needs_gate_runs;
}

std::unique_ptr<core::Agent> MakeAgent(const std::string& name, const AgentContext& context) {
  const AgentEntry* e = FindAgent(name);
  if (e == nullptr) throw std::invalid_argument("unknown agent '" + name + "', expected one of " + KnownAgentNames());
  if (context.spec == nullptr) throw std::invalid_argument("MakeAgent: no trial spec");
  if (e->needs_learning && !context.system) {
    throw std::invalid_argument("agent '" + name + "' needs a learned system (run it with `mmrl run`)");
  }
  return e->make(context);
}

}  // namespace mmrl::bench
