#include "bench/batch_runner.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <bit>
#include <cstring>

#include "bench/progress.h"
#include "core/rng.h"
#include "sim/soccer_world.h"

namespace mmrl::bench {

std::uint64_t SeedPlan::Seed(std::uint64_t index) const {
  return core::TrialSeed(base_seed, point, learn_seed, index);
}

void ParallelFor(int n, int threads, const std::function<void(int)>& fn) {
  tbb::task_arena arena(threads > 0 ? threads : tbb::task_arena::automatic);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<int>(0, n, 1), [&](const tbb::blocked_range<int>& r) {
      for (int i = r.begin(); i != r.end(); ++i) fn(i);
    });
  });
}

std::vector<sim::TrialResult> RunBatch(const sim::TrialSpec& spec, const core::Agent& prototype, const SeedPlan& seeds,
                                       int count, const BatchOptions& options) {
  sim::WarmUpBox2D();
  std::vector<sim::TrialResult> results(static_cast<std::size_t>(std::max(count, 0)));
  Progress progress(options.label, count, options.progress);
  ParallelFor(count, options.threads, [&](int i) {
    auto agent = prototype.Fresh();
    sim::TrialOptions trial_options;
    trial_options.record_trace = std::find(options.traced.begin(), options.traced.end(), i) != options.traced.end();
    results[i] = sim::RunTrial(spec, *agent, seeds.Seed(i), trial_options);
    progress.Add();
  });
  return results;
}

std::uint64_t HashResults(std::span<const sim::TrialResult> results) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  auto mix = [&h](std::uint64_t v) {
    for (int k = 0; k < 8; ++k) {
      h ^= (v >> (8 * k)) & 0xFF;
      h *= 0x100000001b3ULL;
    }
  };
  for (std::size_t i = 0; i < results.size(); ++i) {
    const auto& r = results[i];
    mix(i);
    mix(static_cast<std::uint64_t>(r.outcome));
    mix(static_cast<std::uint64_t>(r.steps));
    mix(r.collided ? 1 : 0);
    mix(std::bit_cast<std::uint64_t>(r.final_ball_distance));
    mix(std::bit_cast<std::uint64_t>(r.final_opponent_distance));
  }
  return h;
}

}  // namespace mmrl::bench
