// Plain result records: what a run stored, as the report reads it. They carry no types of the
// pipeline that made them (bench/, sim/), so a report can be drawn from trials.csv, from a results
// store, or from a run just finished alike. The pipeline (bench/experiment) makes them, the store
// (bench/store) and the MPI wire (app/) carry them, the reports read them: they live in common/ so
// that no include points up the layers. Each record that travels between ranks or is compared with
// a stored one declares its fields once (`Fields`, common/record_fields.h); RunRecord and Contrast
// do not yet.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "common/record_fields.h"

namespace mmrl::records {

/// A time to an event, or to censoring (the event was not seen by then).
struct TimeToEvent {
  int time = 0;
  bool censored = false;

  template <class V>
  static void Fields(V& v) {
    v("time", &TimeToEvent::time, Col("the time to the event, or to censoring", "steps"));
    v("censored", &TimeToEvent::censored, Col("the event was not seen by then"));
  }
};

/// One trial of one agent, at its index in the agent's trial list.
struct TrialRecord {
  std::uint64_t seed = 0;
  std::string outcome;   ///< "caught", "collided", "timeout", "invalid"
  bool success = false;  ///< the task was done (outcome "caught")
  int steps = 0;         ///< control steps
  bool collided = false;
  double final_ball_distance = 0.0;      ///< m
  double final_opponent_distance = 0.0;  ///< m

  template <class V>
  static void Fields(V& v) {
    v("seed", &TrialRecord::seed, Col("the trial's seed (from base seed, point, learning seed, trial index)"));
    v("outcome", &TrialRecord::outcome, Col("caught, collided, timeout or invalid"));
    v("success", &TrialRecord::success, Col("the task was done (outcome caught)").NotInCsv());
    v("steps", &TrialRecord::steps, Col("control steps", "steps"));
    v("collided", &TrialRecord::collided, Col("the robot touched the opponent"));
    v("final_ball_distance", &TrialRecord::final_ball_distance, Col("robot to ball at the end", "m").Csv("{:.17g}"));
    v("final_opponent_distance", &TrialRecord::final_opponent_distance,
      Col("robot to opponent at the end", "m").Csv("{:.17g}"));
  }
};

/// A success count a publication reports.
struct PublishedRate {
  long successes = 0;
  long trials = 0;

  template <class V>
  static void Fields(V& v) {
    v("successes", &PublishedRate::successes, Col("successes the paper reports"));
    v("trials", &PublishedRate::trials, Col("of trials"));
  }
};

/// What an agent with modules identified on one learned system (bench/experiment/diagnostics.h).
struct DiagnosticsRecord {
  long steps = 0, correct = 0;               ///< steps with a module in control; of them, the true behaviour's module
  std::vector<std::vector<long>> confusion;  ///< [true behaviour][module in control] steps
  std::vector<TimeToEvent> latencies;        ///< steps from a switch to the first right module (censored or not)
  double entropy_sum = 0.0;                  ///< gate entropy summed over the steps that had gates (nats)
  long entropy_steps = 0;
  long disagree = 0;        ///< steps whose state the modules' greedy actions disagree on
  long costly = 0;          ///< steps where the module in control acts unlike the true behaviour's module
  std::vector<int> pinned;  ///< [true behaviour] of the steps, those whose opponent was pinned (truth)

  template <class V>
  static void Fields(V& v) {
    v("steps", &DiagnosticsRecord::steps, Col("control steps with a module in control", "steps"));
    v("correct", &DiagnosticsRecord::correct, Col("of them, the true behaviour's module", "steps"));
    v("confusion", &DiagnosticsRecord::confusion, Col("[true behaviour][module in control] steps (JSON)"));
    v("entropy_sum", &DiagnosticsRecord::entropy_sum, Col("gate entropy summed over the steps that had gates", "nats"));
    v("entropy_steps", &DiagnosticsRecord::entropy_steps, Col("steps that had gates", "steps"));
    v("disagree", &DiagnosticsRecord::disagree, Col("steps whose state the modules' greedy actions disagree on"));
    v("costly", &DiagnosticsRecord::costly, Col("steps the module in control acts unlike the true one's"));
    v("latencies", &DiagnosticsRecord::latencies, Col("per switch: steps to the first right module (table latencies)"));
    v("pinned", &DiagnosticsRecord::pinned,
      Col("[true behaviour] of the steps, those whose opponent was pinned: driven, moving < 2 mm (JSON)", "steps"));
  }
};

/// Where a unit of work with an adaptive budget ended (bench/experiment/sequential.h): its trials
/// ran in blocks until the e-value of its paired comparison with `baseline` reached 1/alpha.
struct StopRecord {
  std::string baseline;
  double alpha = 0.05;
  int block = 0;
  int trials = 0;                          ///< trials run
  double e_value = 1.0;                    ///< at the end
  long agent_wins = 0, baseline_wins = 0;  ///< discordant pairs
  bool decided = false;                    ///< stopped because E >= 1/alpha (else it ran its whole budget)

  template <class V>
  static void Fields(V& v) {
    v("baseline", &StopRecord::baseline, Col("the agent compared with"));
    v("alpha", &StopRecord::alpha, Col("error bound of the anytime-valid test"));
    v("block", &StopRecord::block, Col("trials per block", "trials"));
    v("trials", &StopRecord::trials, Col("trials run", "trials"));
    v("e_value", &StopRecord::e_value, Col("e-value at the end"));
    v("agent_wins", &StopRecord::agent_wins, Col("discordant pairs the agent won"));
    v("baseline_wins", &StopRecord::baseline_wins, Col("discordant pairs the baseline won"));
    v("decided", &StopRecord::decided, Col("stopped because E >= 1/alpha (else it ran its whole budget)"));
  }
};

/// One agent's trials on one learned system, with what the registry says about it.
struct AgentRecord {
  std::string name;
  std::string description;
  std::string group;                   ///< "fixed", "gate" or "" (contrasts may name "best:<group>")
  bool gated = false;                  ///< chooses its module by a gate (its results depend on gate.*)
  std::optional<PublishedRate> paper;  ///< the paper's Table 1 value, if any
  std::vector<TrialRecord> trials;
  double seconds = 0.0;
  std::optional<DiagnosticsRecord> diagnostics;  ///< agents with modules only
  std::optional<StopRecord> stop;                ///< units run with an adaptive budget only

  template <class V>
  static void Fields(V& v) {
    v("name", &AgentRecord::name, Col("registered agent").Column("agent"));
    v("description", &AgentRecord::description, Col("what it is"));
    v("group", &AgentRecord::group,
      Col("fixed, gate or empty (contrasts may name best:<group>)").Column("agent_group"));
    v("paper", &AgentRecord::paper, Col("the paper's Table 1 value (paper_successes, paper_trials)").Inline());
    v("seconds", &AgentRecord::seconds, Col("evaluation time", "s").OrZero());
    v("gated", &AgentRecord::gated, Col("chooses its module by a gate (its results depend on gate.*)"));
    v("trials", &AgentRecord::trials, Col("by trial index (table trials)"));
    v("diagnostics", &AgentRecord::diagnostics, Col("agents with modules only (table diagnostics)"));
    v("stop", &AgentRecord::stop, Col("units with an adaptive budget only (table stops)"));
  }
};

/// A contrast declared before the run: rate(a) - rate(b) on the same trial seeds; "best:<group>"
/// is the group's best member, chosen on the other learning seeds.
struct Contrast {
  std::string a, b;
  std::string question;
  double margin = 0.0;  ///< eval.equivalence_margin when declared: TOST within +-margin (0: none)

  template <class V>
  static void Fields(V& v) {
    v("a", &Contrast::a, Col("the agent (or best:<group>) whose rate is tested"));
    v("b", &Contrast::b, Col("the agent (or best:<group>) it is compared with"));
    v("question", &Contrast::question, Col("what the contrast asks, in words"));
    v("margin", &Contrast::margin,
      Col("equivalence margin of its two one-sided tests, as a share (0.03: 3 points); 0: none (an older store)")
          .OrZero());
  }
};

/// How one module was planned.
struct PlanRecord {
  std::string name, form, method;
  int iterations = 0;
  int sweeps = 0;
  bool converged = false;
  double residual = 0.0;
  double error_bound = 0.0;  ///< guaranteed max |V - V*| from the residual
  long nonzeros = 0;
  double seconds = 0.0;
  long states = 0;  ///< states of the model planned (ball cells x opponent cells [x heading sectors])

  template <class V>
  static void Fields(V& v) {
    v("name", &PlanRecord::name, Col("module"));
    v("form", &PlanRecord::form, Col("model form planned in"));
    v("method", &PlanRecord::method, Col("planning method"));
    v("iterations", &PlanRecord::iterations, Col("sweeps or policy improvements"));
    v("sweeps", &PlanRecord::sweeps, Col("Bellman backups"));
    v("converged", &PlanRecord::converged, Col("reached the tolerance"));
    v("residual", &PlanRecord::residual, Col("Bellman residual of the final V"));
    v("error_bound", &PlanRecord::error_bound, Col("guaranteed max |V - V*| from the residual"));
    v("nonzeros", &PlanRecord::nonzeros, Col("stored transition entries over all actions"));
    v("seconds", &PlanRecord::seconds, Col("build and solve", "s").OrZero());
    v("states", &PlanRecord::states, Col("states of the model planned (ball x opponent [x heading] cells)"));
  }
};

/// One control step of the traced trial.
struct TraceRow {
  int step = 0;
  double robot_x = 0, robot_y = 0, robot_theta = 0, ball_x = 0, ball_y = 0, opp_x = 0, opp_y = 0;
  int behaviour = 0;          ///< true opponent behaviour (index into RunRecord::behaviours)
  int module = -1;            ///< module in control (index into RunRecord::modules; -1: none)
  std::vector<double> gates;  ///< gating signals by module

  template <class V>
  static void Fields(V& v) {
    v("step", &TraceRow::step, Col("control step"));
    v("robot_x", &TraceRow::robot_x, Col("", "m").Csv("{:.6f}"));
    v("robot_y", &TraceRow::robot_y, Col("", "m").Csv("{:.6f}"));
    v("robot_theta", &TraceRow::robot_theta, Col("heading", "rad").Csv("{:.6f}"));
    v("ball_x", &TraceRow::ball_x, Col("", "m").Csv("{:.6f}"));
    v("ball_y", &TraceRow::ball_y, Col("", "m").Csv("{:.6f}"));
    v("opp_x", &TraceRow::opp_x, Col("", "m").Csv("{:.6f}"));
    v("opp_y", &TraceRow::opp_y, Col("", "m").Csv("{:.6f}"));
    v("behaviour", &TraceRow::behaviour, Col("true opponent behaviour (index)"));
    v("module", &TraceRow::module, Col("module in control (index; -1: none)"));
    v("gates", &TraceRow::gates, Col("gating signals by module (JSON; CSV: gate_<module>)").Csv("{:.6g}"));
  }
};

/// What self module assignment found on one learning seed (learn.assignment: self; core/self_assignment.h).
/// The behaviours are the truth, used to score the assignment only.
struct SelfAssignmentRecord {
  std::string criterion;                   ///< what the scores are: heldout or posterior (learn.self.criterion)
  int modules = 0;                         ///< modules created
  int behaviours = 0;                      ///< the true number of behaviours
  std::uint64_t transitions = 0;           ///< transitions assigned
  std::vector<double> module_transitions;  ///< per module (whole numbers)
  std::vector<int> majority;             ///< per module, its most frequent behaviour (index into RunRecord::behaviours)
  std::vector<double> purity;            ///< per module, the share of its transitions from its majority behaviour
  double purity_overall = 0.0;           ///< over all transitions
  double ari = 0.0;                      ///< adjusted Rand index between modules and behaviours
  std::vector<double> score_by_modules;  ///< the criterion's best score with 1, 2, ... modules (nats)
  std::uint64_t heldout_transitions = 0;  ///< transitions of the held-out episodes
  double truth_gain = 0.0;  ///< the true labels' posterior score over one module's (nats; the labels only score it)
  double truth_evidence_gain = 0.0;  ///< its evidence part alone (without the switching prior; nats)
  double truth_heldout_gain = 0.0;   ///< the labels' held-out log-likelihood over one module's, paths summed (nats)
  double truth_heldout_labelled_gain =
      0.0;                        ///< the same with the held-out labels known: about N x the mutual information
  int proposals = 0;              ///< hard-EM proposals tried
  int iterations = 0;             ///< hard-EM passes over all of them
  std::vector<PlanRecord> plans;  ///< its modules' planning
  double seconds = 0.0;           ///< assignment and planning

  template <class V>
  static void Fields(V& v) {
    v("criterion", &SelfAssignmentRecord::criterion, Col("what the scores are: heldout or posterior"));
    v("modules", &SelfAssignmentRecord::modules, Col("modules created"));
    v("behaviours", &SelfAssignmentRecord::behaviours, Col("the true number of behaviours"));
    v("transitions", &SelfAssignmentRecord::transitions, Col("transitions assigned"));
    v("purity_overall", &SelfAssignmentRecord::purity_overall, Col("majority share over all transitions").OrZero());
    v("ari", &SelfAssignmentRecord::ari, Col("adjusted Rand index between modules and behaviours").OrZero());
    v("proposals", &SelfAssignmentRecord::proposals, Col("hard-EM proposals tried"));
    v("iterations", &SelfAssignmentRecord::iterations, Col("hard-EM passes over all of them"));
    v("truth_gain", &SelfAssignmentRecord::truth_gain,
      Col("the true labels' score over one module's", "nats").OrZero());
    v("truth_evidence_gain", &SelfAssignmentRecord::truth_evidence_gain,
      Col("its evidence part alone (without the switching prior)", "nats").OrZero());
    v("heldout_transitions", &SelfAssignmentRecord::heldout_transitions,
      Col("transitions of the held-out episodes").OrZero());
    v("truth_heldout_gain", &SelfAssignmentRecord::truth_heldout_gain,
      Col("the labels' held-out log-likelihood over one module's, paths summed", "nats").OrZero());
    v("truth_heldout_labelled_gain", &SelfAssignmentRecord::truth_heldout_labelled_gain,
      Col("the same with the held-out labels known (about N x the mutual information)", "nats").OrZero());
    v("seconds", &SelfAssignmentRecord::seconds, Col("assignment and planning", "s").OrZero());
    v("module_transitions", &SelfAssignmentRecord::module_transitions, Col("per module (JSON)"));
    v("majority", &SelfAssignmentRecord::majority, Col("per module, its most frequent behaviour (JSON)"));
    v("purity", &SelfAssignmentRecord::purity, Col("per module, its majority share (JSON)"));
    v("score_by_modules", &SelfAssignmentRecord::score_by_modules,
      Col("the criterion's best score with 1, 2, ... modules (JSON)", "nats"));
    v("plans", &SelfAssignmentRecord::plans, Col("its modules' planning (wire only)"));
  }
};

/// One learning seed: what it explored, how it planned, how every agent did.
struct LearnSeedRecord {
  int index = 0;
  std::uint64_t explored_transitions = 0, heldout_transitions = 0;
  std::vector<PlanRecord> plans;
  std::vector<AgentRecord> agents;
  std::vector<std::vector<double>> cross_logloss;       ///< [model][behaviour's module], nats per step; empty: none
  std::optional<SelfAssignmentRecord> self_assignment;  ///< learn.assignment: self only
  double explore_seconds = 0, plan_seconds = 0, eval_seconds = 0;

  /// The agent named `name`, or nullptr.
  const AgentRecord* Agent(const std::string& agent_name) const {
    for (const auto& a : agents) {
      if (a.name == agent_name) return &a;
    }
    return nullptr;
  }

  template <class V>
  static void Fields(V& v) {
    v("index", &LearnSeedRecord::index, Col("learning seed").Column("learn_seed"));
    v("explored_transitions", &LearnSeedRecord::explored_transitions, Col("explored (fitted) transitions"));
    v("heldout_transitions", &LearnSeedRecord::heldout_transitions, Col("held-out transitions (never fitted)"));
    v("cross_logloss", &LearnSeedRecord::cross_logloss, Col("[model][behaviour's module] (JSON)", "nats/step"));
    v("explore_seconds", &LearnSeedRecord::explore_seconds, Col("", "s").OrZero());
    v("plan_seconds", &LearnSeedRecord::plan_seconds, Col("", "s").OrZero());
    v("eval_seconds", &LearnSeedRecord::eval_seconds, Col("", "s").OrZero());
    v("plans", &LearnSeedRecord::plans, Col("per module, then the one-module system (table plans)"));
    v("agents", &LearnSeedRecord::agents, Col("in eval.agents order (table agents)"));
    v("self_assignment", &LearnSeedRecord::self_assignment,
      Col("learn.assignment: self only (table self_assignments)"));
  }
};

/// A whole run.
struct RunRecord {
  // provenance
  std::string name, config_path, config_dump, revision;
  std::uint64_t config_hash = 0, seed = 0;
  int threads = 0;  ///< per process (per MPI rank)
  int ranks = 1;    ///< MPI ranks the run was spread over (1: one process)
  // the set-up the figures need
  double field_width = 0, field_length = 0, control_period = 0;
  std::vector<std::string> behaviours, modules;
  std::vector<int> module_of_behaviour;
  // results
  std::vector<LearnSeedRecord> learn_seeds;
  std::vector<Contrast> contrasts;
  std::string figure_agent;
  int figure_trial = -1;
  std::vector<TraceRow> figure;
  double explore_seconds = 0, plan_seconds = 0, eval_seconds = 0, total_seconds = 0;

  /// Agent names in report order (those of learning seed 0).
  std::vector<std::string> AgentNames() const {
    std::vector<std::string> names;
    if (!learn_seeds.empty()) {
      for (const auto& a : learn_seeds.front().agents) names.push_back(a.name);
    }
    return names;
  }
};

}  // namespace mmrl::records
