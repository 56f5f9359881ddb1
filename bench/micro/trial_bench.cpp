// Trial throughput: our whole trial loop (camera, policy, bookkeeping) against bare physics
// stepping of the same worlds for the same number of steps; and batch scaling, 1 vs 2 threads.
#include <benchmark/benchmark.h>

#include <vector>

#include "bench/runner/batch_runner.h"
#include "bench/micro/ratio_main.h"
#include "core/baseline_agents.h"
#include "core/rng.h"
#include "sim/opponent.h"
#include "sim/soccer_world.h"
#include "sim/trial.h"

namespace {

using namespace mmrl;

constexpr int kTrials = 64;

// What each chaser trial did (per control step: wheel command and opponent behaviour), so the
// bare run steps the same worlds through the same motions, without camera, policy or bookkeeping.
// The opponent's velocity is recomputed from the bare world's own state at every sub-step, as the
// trial does, so ball-dependent behaviours ("block") replay faithfully too.
struct Replay {
  std::vector<core::WheelCommand> commands;
  std::vector<sim::BehaviourFn> behaviours;
};

std::vector<Replay> ChaserReplays(const sim::TrialSpec& spec) {
  std::vector<Replay> out;
  const core::ActionSet actions = spec.Actions();
  core::ChaserAgent chaser(actions);
  sim::TrialOptions options;
  options.record_trace = true;
  for (int i = 0; i < kTrials; ++i) {
    Replay r;
    for (const auto& step : sim::RunTrial(spec, chaser, i, options).trace) {
      r.commands.push_back(actions.Command(step.action));
      r.behaviours.push_back(sim::FindBehaviour(spec.opponent.behaviours[static_cast<std::size_t>(step.behaviour)]));
    }
    out.push_back(std::move(r));
  }
  return out;
}

long ChaserLoop(const sim::TrialSpec& spec) {
  core::ChaserAgent chaser(spec.Actions());
  long steps = 0;
  for (int i = 0; i < kTrials; ++i) {
    const auto r = sim::RunTrial(spec, chaser, i);
    steps += r.steps;
    benchmark::DoNotOptimize(r.final_ball_distance);
  }
  return steps;  // control steps
}

long BarePhysics(const sim::TrialSpec& spec, const std::vector<Replay>& replays) {
  const double dt = spec.episode.control_period / spec.episode.substeps;
  long steps = 0;
  for (int i = 0; i < kTrials; ++i) {
    core::Rng rng(i);
    sim::SoccerWorld world(spec, *sim::TrySampleSpawn(spec, rng));
    const Replay& r = replays[static_cast<std::size_t>(i)];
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

void BM_Trial_ChaserLoop(benchmark::State& state) {
  const sim::TrialSpec spec;
  long steps = 0;
  for (auto _ : state) steps += ChaserLoop(spec);
  state.SetItemsProcessed(steps);
}
BENCHMARK(BM_Trial_ChaserLoop)->Unit(benchmark::kMillisecond);

void BM_Trial_BarePhysics(benchmark::State& state) {
  const sim::TrialSpec spec;
  const auto replays = ChaserReplays(spec);
  long steps = 0;
  for (auto _ : state) steps += BarePhysics(spec, replays);
  state.SetItemsProcessed(steps);
}
BENCHMARK(BM_Trial_BarePhysics)->Unit(benchmark::kMillisecond);

// Our trial loop (candidate) against bare stepping of the same worlds (baseline).
void BM_Ratio_TrialLoopVsBarePhysics(benchmark::State& state) {
  const sim::TrialSpec spec;
  const auto replays = ChaserReplays(spec);
  micro::PairedRatio(state, [&] { return ChaserLoop(spec); }, [&] { return BarePhysics(spec, replays); });
}
BENCHMARK(BM_Ratio_TrialLoopVsBarePhysics)->Unit(benchmark::kMillisecond);

long Batch(const sim::TrialSpec& spec, int threads) {
  core::ChaserAgent chaser(spec.Actions());
  bench::BatchOptions options;
  options.threads = threads;
  const auto results = bench::RunBatch(spec, chaser, {1, 0, 0}, 512, options);
  benchmark::DoNotOptimize(results.data());
  return static_cast<long>(results.size());  // trials
}

// A batch on 2 threads (candidate) against the same batch on 1 thread (baseline).
void BM_Ratio_Batch2ThreadsVs1(benchmark::State& state) {
  const sim::TrialSpec spec;
  micro::PairedRatio(state, [&] { return Batch(spec, 2); }, [&] { return Batch(spec, 1); });
}
BENCHMARK(BM_Ratio_Batch2ThreadsVs1)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

int main(int argc, char** argv) {
  return mmrl::micro::RunWithTargets(
      argc, argv,
      {{"BM_Ratio_TrialLoopVsBarePhysics", "trial loop / bare physics", 0.90},
       {"BM_Ratio_Batch2ThreadsVs1", "batch on 2 threads / 1 thread", 1.80}});
}
