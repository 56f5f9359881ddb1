// Plain result records: what a run stored, as the report reads it. They carry no types of the
// pipeline that made them (bench/, sim/), so a report can be drawn from trials.csv, from a results
// store, or from a run just finished alike. The `mmrl` tool (app/) fills them from a run. They are
// named in the reports namespace, the reader they are shaped for, and live in common/ so that the
// results store (bench/store) can write and read them without an include pointing up the layers.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace mmrl::reports {

/// A time to an event, or to censoring (the event was not seen by then).
struct TimeToEvent {
  int time = 0;
  bool censored = false;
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
};

/// A success count a publication reports.
struct PublishedRate {
  long successes = 0;
  long trials = 0;
};

/// What an agent with modules identified on one learned system (bench/experiment/diagnostics.h).
struct DiagnosticsRecord {
  long steps = 0, correct = 0;               ///< steps with a module in control; of them, the true behaviour's module
  std::vector<std::vector<long>> confusion;  ///< [true behaviour][module in control] steps
  std::vector<TimeToEvent> latencies;        ///< steps from a switch to the first right module (censored or not)
  double entropy_sum = 0.0;                  ///< gate entropy summed over the steps that had gates (nats)
  long entropy_steps = 0;
  long disagree = 0;  ///< steps whose state the modules' greedy actions disagree on
  long costly = 0;    ///< steps where the module in control acts unlike the true behaviour's module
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
};

/// A contrast declared before the run: rate(a) - rate(b) on the same trial seeds; "best:<group>"
/// is the group's best member, chosen on the other learning seeds.
struct Contrast {
  std::string a, b;
  std::string question;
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
};

/// One control step of the traced trial.
struct TraceRow {
  int step = 0;
  double robot_x = 0, robot_y = 0, robot_theta = 0, ball_x = 0, ball_y = 0, opp_x = 0, opp_y = 0;
  int behaviour = 0;          ///< true opponent behaviour (index into RunRecord::behaviours)
  int module = -1;            ///< module in control (index into RunRecord::modules; -1: none)
  std::vector<double> gates;  ///< gating signals by module
};

/// What self module assignment found on one learning seed (learn.assignment: self; core/self_assignment.h).
/// The behaviours are the truth, used to score the assignment only.
struct SelfAssignmentRecord {
  int modules = 0;                         ///< modules created
  int behaviours = 0;                      ///< the true number of behaviours
  std::uint64_t transitions = 0;           ///< transitions assigned
  std::vector<double> module_transitions;  ///< per module (whole numbers)
  std::vector<int> majority;             ///< per module, its most frequent behaviour (index into RunRecord::behaviours)
  std::vector<double> purity;            ///< per module, the share of its transitions from its majority behaviour
  double purity_overall = 0.0;           ///< over all transitions
  double ari = 0.0;                      ///< adjusted Rand index between modules and behaviours
  std::vector<double> score_by_modules;  ///< best log posterior reached with 1, 2, ... modules (nats)
  double truth_gain = 0.0;               ///< the true labels' score over one module's (nats; the labels only score it)
  double truth_evidence_gain = 0.0;      ///< its evidence part alone (without the switching prior; nats)
  int proposals = 0;                     ///< hard-EM proposals tried
  int iterations = 0;                    ///< hard-EM passes over all of them
  std::vector<PlanRecord> plans;         ///< its modules' planning
  double seconds = 0.0;                  ///< assignment and planning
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

}  // namespace mmrl::reports
