// The whole configuration of a run, as plain data with defaults and one field list per struct
// (common/params.h). Only bench/config reads YAML into it; tests and benchmarks build it in code.
#pragma once

#include <cstdint>
#include <numbers>
#include <span>
#include <string>
#include <vector>

#include "bench/config/config_error.h"
#include "bench/experiment/planner_forms.h"
#include "common/params.h"
#include "core/decision_clock.h"
#include "core/learning_config.h"
#include "core/self_assignment.h"
#include "sim/sim_config.h"
#include "solver/value_iteration.h"

namespace mmrl::bench {

/// True when `name` is a registered agent (agent_registry.cpp).
bool IsKnownAgent(const std::string& name);
/// Comma-separated registered agent names.
std::string KnownAgentNames();

/// The random exploration that gathers experience (section 4.1: "the learning agent behaves
/// randomly while it gathers the data ... and builds up models").
struct ExploreConfig {
  int episodes = 6000;  ///< exploration episodes, run in parallel, >= 1
  int max_steps = 300;  ///< control steps per episode at most, >= 1
  int hold_steps = 8;   ///< a random action is held this many control steps (8: 0.26 s, the robot reaches speed), >= 1
  bool spawn_anywhere = true;  ///< robot, ball and opponent start anywhere on the field (all cells get visited)
  int heldout_episodes = 500;  ///< further episodes of the same stream, never fitted: the models' held-out log-loss
  /// rad; the robot's start heading in exploration, +y +- this, [0, pi]; -1: inherit (pi with
  /// spawn_anywhere, spawn.heading_spread without, as before the key existed)
  double heading_spread = -1.0;
  /// m; the exploring opponent's spawn.opponent_side_margin, >= 0; -1: inherit spawn.opponent_side_margin
  double opponent_side_margin = -1.0;

  template <class S, class V>
  static void Fields(S& s, V& v) {
    v("episodes", s.episodes, Spec("", "random exploration episodes, run in parallel").AtLeast(1));
    v("max_steps", s.max_steps, Spec("control steps", "length of an exploration episode at most").AtLeast(1));
    v("hold_steps", s.hold_steps,
      Spec("control steps",
           "a random action is held this long (unused with decisions.at_state_changes: then until "
           "the state changes)")
          .AtLeast(1));
    v("spawn_anywhere", s.spawn_anywhere, Spec("", "bodies start anywhere on the field, so every cell gets visited"));
    v("heldout_episodes", s.heldout_episodes,
      Spec("",
           "further exploration episodes kept out of fitting, to score every opponent model on every "
           "behaviour's data (held-out cross log-loss); 0: none")
          .AtLeast(0));
    v("heading_spread", s.heading_spread,
      Spec("rad",
           "the robot's start heading in exploration episodes is drawn in +y +- this, whatever spawn_anywhere "
           "says about positions (pi: any heading). -1: inherit, i.e. pi with spawn_anywhere and "
           "spawn.heading_spread without")
          .AtLeast(0)
          .AtMost(std::numbers::pi)
          .Or(-1, "inherit"));
    v("opponent_side_margin", s.opponent_side_margin,
      Spec("m",
           "in exploration the opponent starts at least this much further from the side walls: with "
           "explore.max_steps near the switch period, a moving opponent is seen moving rather than pinned at a "
           "wall. -1: inherit spawn.opponent_side_margin")
          .AtLeast(0)
          .Or(-1, "inherit"));
  }
};

/// Learning seeds: the unit of inference. Learning seed k explores (its own episode seeds), fits
/// and plans anew, and every agent is evaluated on seed k's trial seeds (paired within the seed).
/// Learning seed 0 is the single learned system of a one-seed run.
/// True for the module assignments ("supervised", "self").
inline bool IsKnownAssignment(const std::string& name) { return name == "supervised" || name == "self"; }
/// "supervised, self".
inline std::string KnownAssignments() { return "supervised, self"; }

struct LearnConfig {
  int seeds = 1;  ///< learned systems, >= 1
  /// supervised: the paper's modules, one per behaviour, given each behaviour's experience by its
  /// label. self: those too (the reference agents need them), and beside them modules created and
  /// assigned from unlabelled exploration (core/self_assignment.h), which agent self-assignment uses.
  std::string assignment = "supervised";
  core::SelfAssignmentConfig self;

  template <class S, class V>
  static void Fields(S& s, V& v) {
    v("seeds", s.seeds,
      Spec("", "learning seeds: each explores, fits and plans anew; intervals and tests across them")
          .AtLeast(1)
          .AtMost(100000));
    v("assignment", s.assignment,
      Spec("",
           "supervised: one module per behaviour, fed by the behaviour labels (the paper's). self: also learn "
           "modules created and assigned from the unlabelled exploration stream (learn.self.*), acted on by "
           "agent self-assignment; the supervised modules are still learned for the reference agents")
          .OneOf(IsKnownAssignment, KnownAssignments, "assignment"));
    v.Section("self", s.self);
  }
};

/// Evaluation trials.
/// Adaptive budgets (sequential.h): a gated agent's unit of work (point, learning seed, agent)
/// runs its trials in blocks and stops once its paired comparison with `baseline` is decided by
/// the anytime-valid rule E >= 1/alpha; otherwise it runs all eval.trials.
struct AdaptiveConfig {
  bool enabled = false;
  std::string baseline = "one-module";  ///< an agent of eval.agents that does not read the gate
  double alpha = 0.05;
  int block = 100;  ///< trials between looks

  template <class S, class V>
  static void Fields(S& s, V& v) {
    v("enabled", s.enabled,
      Spec("",
           "stop a gated agent's trials on a learning seed once its comparison with the baseline is decided "
           "(anytime-valid, error <= alpha at any stopping time)"));
    v("baseline", s.baseline,
      Spec("", "the agent every gated agent is compared with; it runs all its trials")
          .OneOf(IsKnownAgent, KnownAgentNames, "agent"));
    v("alpha", s.alpha,
      Spec("", "level of the stopping rule: stop once the e-value reaches 1/alpha").Above(0).Below(1));
    v("block", s.block, Spec("", "trials between looks at the e-value").AtLeast(1));
  }
};

struct EvalConfig {
  int trials = 2000;  ///< trials per agent, >= 1 (the same seeds for every agent: paired design)
  std::vector<std::string> agents = {"multi-module", "one-module", "oracle", "random"};  ///< agents to evaluate
  /// Learned agents choose a new action every this many control steps and hold it between (as
  /// exploration holds its random actions explore.hold_steps); the gate still sees every step. >= 1
  int decision_steps = 1;
  /// Equivalence margin of the declared contrasts (a share of trials: 0.03 = 3 points): a
  /// contrast whose two one-sided t tests across seeds both reject (TOST p < 0.05, the 90%
  /// interval inside +-margin) reads "equivalent", the only way a report says "no difference".
  double equivalence_margin = 0.03;
  AdaptiveConfig adaptive;

  template <class S, class V>
  static void Fields(S& s, V& v) {
    v("trials", s.trials,
      Spec("", "trials per agent, the same seeds for every agent (paired design)").AtLeast(1).AtMost(100000000));
    v("agents", s.agents,
      Spec("", "agents to evaluate, in report order")
          .NonEmpty()
          .Unique()
          .OneOf(IsKnownAgent, KnownAgentNames, "agent"));
    v("decision_steps", s.decision_steps,
      Spec("control steps",
           "every learned agent (modules, gates, oracle, fixed, shuffled) chooses a new action only every this many "
           "steps and holds it between, as exploration holds its random actions (explore.hold_steps); the gates "
           "still observe every step's transition. 1: decide every step")
          .AtLeast(1)
          .AtMost(100000));
    v("equivalence_margin", s.equivalence_margin,
      Spec("",
           "equivalence margin of the declared contrasts, a share (0.03 = 3 points): a contrast reads "
           "equivalent when its two one-sided t tests across the learning seeds reject (TOST p < 0.05)")
          .Above(0)
          .AtMost(1));
    v.Section("adaptive", s.adaptive);
  }
};

/// When actions are chosen, in exploration and evaluation alike (core/decision_clock.h).
struct DecisionConfig {
  /// Hold every action (exploration's random ones and every learned agent's) until the observed
  /// state changes or max_hold steps pass; the planner discounts by the steps held (a semi-MDP,
  /// solver/held_actions.h) and the gates score whole holds. false: the paper's every-step decisions.
  bool at_state_changes = false;
  int max_hold = 30;  ///< control steps a decision is held at most (30: 1 s at 33 ms), in [1, 250]

  template <class S, class V>
  static void Fields(S& s, V& v) {
    v("at_state_changes", s.at_state_changes,
      Spec("",
           "hold every action, exploration's and every learned agent's, until the state (ball cell, heading "
           "sector, opponent cell) changes or decisions.max_hold steps pass (Asada et al. 1996); the planner "
           "discounts by the steps held (a semi-MDP) and the gates score whole holds. Replaces "
           "explore.hold_steps and needs eval.decision_steps 1 and planner.method value-iteration"));
    v("max_hold", s.max_hold,
      Spec("control steps", "with decisions.at_state_changes, a decision is held at most this long")
          .AtLeast(1)
          .AtMost(250));
  }
};

/// How the learned modules are planned (eq. 2).
struct PlannerConfig {
  /// value-iteration: Jacobi sweeps until the Bellman residual < tolerance; policy-iteration:
  /// exact evaluation by a sparse LU (UMFPACK) until the policy is stable.
  std::string method = "value-iteration";
  /// factored: Kronecker factors (eq. 1), never the joint matrix; explicit: every joint matrix
  /// held in compressed rows (the reference form; memory grows as K^4).
  std::string form = "factored";
  /// Value iteration of each module starts from the pooled model's values (planned first), not 0.
  bool warm_start = false;
  solver::ValueIterationConfig vi;

  template <class S, class V>
  static void Fields(S& s, V& v) {
    v("method", s.method,
      Spec("", "planning method (both report the bound gamma/(1-gamma) x residual on |V - V*|)")
          .OneOf(IsKnownPlanMethod, KnownPlanMethods, "method"));
    v("form", s.form,
      Spec("", "model form the modules are planned in (factored: never the joint matrix)")
          .OneOf(IsKnownModelForm, KnownModelForms, "model form"));
    v("warm_start", s.warm_start,
      Spec("",
           "value iteration: each module starts from the pooled model's values (planned first, on every "
           "thread), not from 0: fewer sweeps; V within the tolerance's bound of a cold start, not its bits"));
    solver::ValueIterationConfig::Fields(s.vi, v);
  }
};

/// Everything one run needs.
struct ExperimentConfig {
  std::string name = "experiment";  ///< names the run and its default output folder; a safe file name
  std::uint64_t seed = 1;           ///< base seed of every trial seed
  sim::TrialSpec spec;
  ExploreConfig explore;
  LearnConfig learn;
  core::ModelConfig model;
  PlannerConfig planner;
  core::GateConfig gate;
  EvalConfig eval;
  DecisionConfig decisions;

  /// The agents' decision rule (core/decision_clock.h): every eval.decision_steps, or at state
  /// changes.
  /// How the agents act in evaluation: gate.* and eval.decision_steps.
  core::ActingSettings Acting() const { return {gate, eval.decision_steps}; }
  core::DecisionRule Decisions() const {
    return {eval.decision_steps, decisions.at_state_changes ? decisions.max_hold : 0};
  }
  /// The spec exploration episodes run in (spawn anywhere, exploration episode length).
  sim::TrialSpec ExplorationSpec() const;
  /// Throws ParameterError naming the offending dotted key(s).
  void Validate() const;

  /// Settings mmrl once had (refused with their replacement named; read as it in stored runs).
  static std::span<const RetiredSetting> Retired();

  template <class S, class V>
  static void Fields(S& s, V& v) {
    v("name", s.name, Spec("", "name of the run and of its default output folder out/<name>").FileName());
    v("seed", s.seed, Spec("", "base seed: trial seeds = mix(seed, sweep point, learning seed, trial)"));
    sim::TrialSpec::Fields(s.spec, v);  // the simulator's sections sit at the top level
    v.Section("explore", s.explore);
    v.Section("learn", s.learn);
    v.Section("model", s.model);
    v.Section("planner", s.planner);
    v.Section("gate", s.gate);
    v.Section("eval", s.eval);
    v.Section("decisions", s.decisions);
  }
};

/// Parses YAML text (`file` names it in errors), applies overrides, validates (ConfigError naming
/// file, line, column and key).
ExperimentConfig ParseExperimentConfig(const std::string& yaml_text, const std::string& file,
                                       const std::vector<std::string>& overrides = {});

/// Loads and validates the config file at `path` as ParseExperimentConfig does.
ExperimentConfig LoadExperimentConfig(const std::string& path, const std::vector<std::string>& overrides = {});

/// The ConfigError for a ParameterError raised after loading (e.g. by a resource check), placed
/// at the key in the config file at `path` or on the command line.
ConfigError LocateError(const std::string& path, const std::vector<std::string>& overrides,
                        const ParameterError& error);

/// Every setting as canonical "key: value" lines, sorted by key (what the config hash covers).
std::string CanonicalDump(const ExperimentConfig& config);

/// For each key, where it got its value ("file:line:col", "command line" or "default"), in key
/// order, with the canonical value: what `mmrl check` prints.
struct SettingSource {
  std::string key, value, source;
};
std::vector<SettingSource> SettingSources(const std::string& path, const std::vector<std::string>& overrides);

}  // namespace mmrl::bench
