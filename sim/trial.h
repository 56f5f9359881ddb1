// One trial: a pure, single-threaded function (spec, agent, seed) -> TrialResult. Everything
// random in it (start positions, opponent behaviour draws, the agent's own draws) comes from
// one generator seeded with `seed`, so the same seed replays the same trial bit for bit.
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "core/agent.h"
#include "sim/sim_config.h"

namespace mmrl::sim {

/// How an episode ended.
enum class Outcome : std::uint8_t {
  kCaught = 0,    ///< success: ball in the catch zone, opponent never touched
  kCollided = 1,  ///< failure: the robot touched the opponent
  kTimeout = 2,   ///< failure: max_steps reached
  kInvalid = 3,   ///< failure: the physics produced a non-finite state, or no start could be drawn
};

/// Every outcome, in enum order.
inline constexpr Outcome kOutcomes[] = {Outcome::kCaught, Outcome::kCollided, Outcome::kTimeout, Outcome::kInvalid};

/// Name of an outcome ("caught", "collided", "timeout", "invalid").
const char* OutcomeName(Outcome o);

/// One control step of a recorded trial (positions after the step's action).
struct TraceStep {
  int step = 0;
  double robot_x = 0, robot_y = 0, robot_theta = 0;  ///< m, m, rad
  double ball_x = 0, ball_y = 0;                     ///< m
  double opp_x = 0, opp_y = 0;                       ///< m
  int behaviour = 0;                                 ///< opponent behaviour during the step
  int ball_cell = 0;                                 ///< observed cells before the step
  int opp_cell = 0;
  int action = 0;             ///< action taken
  int module = -1;            ///< agent's active module (-1: none)
  std::vector<double> gates;  ///< agent's gating signals (empty: none)
};

/// One control step in brief: what the gate diagnostics need, 12 bytes a step (recorded for every
/// evaluation trial, unlike the full trace).
struct StepBrief {
  std::int16_t ball_cell = 0;  ///< observed cells at the step (before its action)
  std::int16_t opp_cell = 0;
  std::int8_t behaviour = 0;   ///< opponent behaviour in force during the step
  std::int8_t module = -1;     ///< agent's active module after choosing (-1: none)
  std::int8_t heading = 0;     ///< observed heading sector at the step (0 without a heading factor)
  bool pinned = false;         ///< truth: the opponent was pinned across the step (Observation::opponent_pinned)
  float gate_entropy = -1.0f;  ///< entropy (nats) of the agent's normalised gates (-1: no gates)
};

/// What a trial returns.
struct TrialResult {
  Outcome outcome = Outcome::kTimeout;
  int steps = 0;                         ///< control steps taken
  bool collided = false;                 ///< the robot touched the opponent
  double final_ball_distance = 0.0;      ///< m, robot centre to ball centre at the end
  double final_opponent_distance = 0.0;  ///< m, robot centre to opponent centre at the end
  std::vector<TraceStep> trace;          ///< per-step record, when asked for
  std::vector<StepBrief> brief;          ///< per-step brief, when asked for

  bool Success() const { return outcome == Outcome::kCaught; }
};

/// Trials per outcome: the one place outcomes are counted.
struct OutcomeCounts {
  long caught = 0, collided = 0, timeout = 0, invalid = 0;
  /// The count of outcome `o`.
  long& Of(Outcome o);
  long Of(Outcome o) const { return const_cast<OutcomeCounts*>(this)->Of(o); }
  long Total() const { return caught + collided + timeout + invalid; }
};

/// Counts the outcomes of `results`.
OutcomeCounts CountOutcomes(std::span<const TrialResult> results);

/// Called once per control step with (observation, action, next observation); the next
/// observation's cells are the terminal cells when the step caught the ball or collided.
/// `from.true_behaviour` is the behaviour that acted during the step.
using TransitionSink = std::function<void(const core::Observation& from, int action, const core::Observation& to)>;

/// Options that do not change the result, only what is recorded.
struct TrialOptions {
  bool record_trace = false;
  bool record_brief = false;
  TransitionSink on_transition;
};

/// Where the bodies are after a step, for the trace (m, m, rad; all 0 in the synthetic world).
struct BodyPositions {
  double robot_x = 0, robot_y = 0, robot_theta = 0, ball_x = 0, ball_y = 0, opp_x = 0, opp_y = 0;
};

/// Records control step `step` (`obs` before the action) into `result`'s brief and trace, as
/// `options` ask: the one recorder of every world.
void RecordStep(const core::Agent& agent, const core::Observation& obs, int action, int step, const BodyPositions& at,
                TrialResult& result, const TrialOptions& options);

/// The end of control step `step` in every world: `next` enters the terminal cell of what ended
/// the trial (a collision before a catch), the transition is reported (options.on_transition) and
/// recorded (RecordStep), and the outcome is set. True when the trial ended.
bool EndStep(const core::Agent& agent, const core::Observation& obs, int action, int step, bool collided, bool caught,
             const core::CellLayout& cells, const BodyPositions& at, core::Observation& next, TrialResult& result,
             const TrialOptions& options);

/// Runs one episode of `agent` (reset at the start) in a fresh world: the one spec.world names
/// (sim/world.h: the Box2D field, sim/field_world.h, or the synthetic world, sim/synthetic_world.h).
TrialResult RunTrial(const TrialSpec& spec, core::Agent& agent, std::uint64_t seed, const TrialOptions& options = {});

}  // namespace mmrl::sim
