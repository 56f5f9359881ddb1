// The baseline of every trial-loop benchmark: bare Box2D stepping of the worlds an agent drove,
// through the same motions, without camera, policy or bookkeeping. Record() runs the agent's
// trials once with traces (wheel command and opponent behaviour per control step); Step()
// replays them. The opponent's velocity is recomputed from the bare world's own state at every
// sub-step, as the trial does, so ball-dependent behaviours ("block") replay faithfully too.
#pragma once

#include <benchmark/benchmark.h>

#include <vector>

#include "core/agent.h"
#include "core/rng.h"
#include "sim/opponent.h"
#include "sim/soccer_world.h"
#include "sim/trial.h"

namespace mmrl::micro {

/// What one trial did, per control step.
struct Replay {
  std::vector<core::WheelCommand> commands;
  std::vector<sim::BehaviourFn> behaviours;
};

/// Trials 0 .. trials-1 of `agent` on `spec`, recorded for BarePhysics.
inline std::vector<Replay> RecordReplays(const sim::TrialSpec& spec, core::Agent& agent, int trials) {
  const core::ActionSet actions = spec.Actions();
  sim::TrialOptions options;
  options.record_trace = true;
  std::vector<Replay> out;
  for (int i = 0; i < trials; ++i) {
    Replay r;
    for (const auto& step : sim::RunTrial(spec, agent, i, options).trace) {
      r.commands.push_back(actions.Command(step.action));
      r.behaviours.push_back(sim::FindBehaviour(spec.opponent.behaviours[static_cast<std::size_t>(step.behaviour)]));
    }
    out.push_back(std::move(r));
  }
  return out;
}

/// Steps the recorded trials' worlds through their motions; returns the control steps.
inline long BarePhysics(const sim::TrialSpec& spec, const std::vector<Replay>& replays) {
  const double dt = spec.episode.control_period / spec.episode.substeps;
  long steps = 0;
  for (std::size_t i = 0; i < replays.size(); ++i) {
    core::Rng rng(i);
    sim::SoccerWorld world(spec, *sim::TrySampleSpawn(spec, rng));
    const Replay& r = replays[i];
    for (std::size_t t = 0; t < r.commands.size(); ++t) {
      for (int k = 0; k < spec.episode.substeps; ++k) {
        const sim::Pose p = world.Robot();
        const sim::OpponentView view{world.Opponent(), {p.x, p.y}, world.Ball()};
        world.Step(r.commands[t], r.behaviours[t](view, spec.opponent.speed), dt);
      }
    }
    steps += static_cast<long>(r.commands.size());
    benchmark::DoNotOptimize(world.Robot().x);
  }
  return steps;
}

}  // namespace mmrl::micro
