// Trial throughput: our whole trial loop (camera, policy, bookkeeping) against bare physics
// stepping of the same worlds for the same number of steps; and batch scaling, 1 vs 2 threads.
#include <benchmark/benchmark.h>

#include <vector>

#include "bench/micro/bare_physics.h"
#include "bench/micro/ratio_main.h"
#include "bench/runner/batch_runner.h"
#include "core/baseline_agents.h"
#include "sim/trial.h"

namespace {

using namespace mmrl;

constexpr int kTrials = 64;

std::vector<micro::Replay> ChaserReplays(const sim::TrialSpec& spec) {
  core::ChaserAgent chaser(spec.Actions());
  return micro::RecordReplays(spec, chaser, kTrials);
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
  for (auto _ : state) steps += micro::BarePhysics(spec, replays);
  state.SetItemsProcessed(steps);
}
BENCHMARK(BM_Trial_BarePhysics)->Unit(benchmark::kMillisecond);

// Our trial loop (candidate) against bare stepping of the same worlds (baseline).
void BM_Ratio_TrialLoopVsBarePhysics(benchmark::State& state) {
  const sim::TrialSpec spec;
  const auto replays = ChaserReplays(spec);
  micro::PairedRatio(
      state, [&] { return ChaserLoop(spec); }, [&] { return micro::BarePhysics(spec, replays); });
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
  micro::PairedRatio(
      state, [&] { return Batch(spec, 2); }, [&] { return Batch(spec, 1); });
}
BENCHMARK(BM_Ratio_Batch2ThreadsVs1)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

int main(int argc, char** argv) {
  return mmrl::micro::RunWithTargets(argc, argv,
                                     {{"BM_Ratio_TrialLoopVsBarePhysics", "trial loop / bare physics", 0.90},
                                      {"BM_Ratio_Batch2ThreadsVs1", "batch on 2 threads / 1 thread", 1.80}});
}
