// Plain result records: what a run stored, as the report reads it. They carry no types of the
// pipeline that made them (bench/, sim/), so a report can be drawn from trials.csv, from a results
// store, or from a run just finished alike. The `mmrl` tool (app/) fills them from a run.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace mmrl::reports {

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

/// One agent's trials with what the registry says about it.
struct AgentRecord {
  std::string name;
  std::string description;
  std::optional<PublishedRate> paper;  ///< the paper's Table 1 value, if any
  std::vector<TrialRecord> trials;
  double seconds = 0.0;
};

/// A contrast declared before the run: rate(a) - rate(b) on the same trial seeds.
struct Contrast {
  std::string a, b;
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
  int behaviour = 0;  ///< true opponent behaviour (index into RunRecord::behaviours)
  int module = -1;    ///< module in control (index into RunRecord::modules; -1: none)
  std::vector<double> gates;  ///< gating signals by module
};

/// A whole run.
struct RunRecord {
  // provenance
  std::string name, config_path, config_dump, revision;
  std::uint64_t config_hash = 0, seed = 0;
  int threads = 0;
  // the set-up the figures need
  double field_width = 0, field_length = 0, control_period = 0;
  std::vector<std::string> behaviours, modules;
  std::vector<int> module_of_behaviour;
  // results
  std::uint64_t explored_transitions = 0;
  std::vector<AgentRecord> agents;
  std::vector<Contrast> contrasts;
  std::vector<PlanRecord> plans;
  std::string figure_agent;
  int figure_trial = -1;
  std::vector<TraceRow> figure;
  double explore_seconds = 0, plan_seconds = 0, eval_seconds = 0, total_seconds = 0;

  /// The agent named `name`, or nullptr.
  const AgentRecord* Agent(const std::string& agent_name) const {
    for (const auto& a : agents) {
      if (a.name == agent_name) return &a;
    }
    return nullptr;
  }
};

}  // namespace mmrl::reports
