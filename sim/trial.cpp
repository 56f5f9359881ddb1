#include "sim/trial.h"

#include <cmath>

#include <fmt/format.h>

#include "sim/world.h"

namespace mmrl::sim {

const char* OutcomeName(Outcome o) {
  switch (o) {
    case Outcome::kCaught:
      return "caught";
    case Outcome::kCollided:
      return "collided";
    case Outcome::kTimeout:
      return "timeout";
    case Outcome::kInvalid:
      return "invalid";
  }
  return "unknown";
}

long& OutcomeCounts::Of(Outcome o) {
  switch (o) {
    case Outcome::kCaught:
      return caught;
    case Outcome::kCollided:
      return collided;
    case Outcome::kTimeout:
      return timeout;
    case Outcome::kInvalid:
      return invalid;
  }
  return invalid;
}

OutcomeCounts CountOutcomes(std::span<const TrialResult> results) {
  OutcomeCounts c;
  for (const auto& r : results) ++c.Of(r.outcome);
  return c;
}

void RecordStep(const core::Agent& agent, const core::Observation& obs, int action, int step, const BodyPositions& at,
                TrialResult& result, const TrialOptions& options) {
  if (options.record_brief) {
    double entropy = -1.0;
    const auto gates = agent.Gates();
    if (!gates.empty()) {
      entropy = 0.0;
      for (double g : gates) entropy -= g > 0.0 ? g * std::log(g) : 0.0;
    }
    result.brief.push_back({static_cast<std::int16_t>(obs.ball_cell), static_cast<std::int16_t>(obs.opp_cell),
                            static_cast<std::int8_t>(obs.true_behaviour),
                            static_cast<std::int8_t>(agent.ActiveModule()), static_cast<std::int8_t>(obs.heading),
                            obs.opponent_pinned, static_cast<float>(entropy)});
  }
  if (options.record_trace) {
    const auto gates = agent.Gates();
    result.trace.push_back({step,
                            at.robot_x,
                            at.robot_y,
                            at.robot_theta,
                            at.ball_x,
                            at.ball_y,
                            at.opp_x,
                            at.opp_y,
                            obs.true_behaviour,
                            obs.ball_cell,
                            obs.opp_cell,
                            action,
                            agent.ActiveModule(),
                            {gates.begin(), gates.end()}});
  }
}

bool EndStep(const core::Agent& agent, const core::Observation& obs, int action, int step, bool collided, bool caught,
             const core::CellLayout& cells, const BodyPositions& at, core::Observation& next, TrialResult& result,
             const TrialOptions& options) {
  if (collided)
    next.opp_cell = cells.Terminal();
  else if (caught)
    next.ball_cell = cells.Terminal();
  if (options.on_transition) options.on_transition(obs, action, next);
  if (options.record_brief || options.record_trace) RecordStep(agent, obs, action, step, at, result, options);
  if (collided)
    result.outcome = Outcome::kCollided;
  else if (caught)
    result.outcome = Outcome::kCaught;
  return collided || caught;
}

TrialResult RunTrial(const TrialSpec& spec, core::Agent& agent, std::uint64_t seed, const TrialOptions& options) {
  const WorldRow* world = FindWorld(spec.world);
  if (world == nullptr) {  // Validate() refuses it first; a spec built in code may still get here
    throw ParameterError("world", fmt::format("unknown world '{}', expected one of {}", spec.world, KnownWorldNames()));
  }
  return world->run(spec, agent, seed, options);
}

}  // namespace mmrl::sim
