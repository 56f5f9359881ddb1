#include "bench/runner/batch_runner.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <bit>
#include <cstring>

#include "bench/runner/progress.h"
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
  Fnv1a h;
  for (std::size_t i = 0; i < results.size(); ++i) {
    const auto& r = results[i];
    h.U64(i);
    h.U64(static_cast<std::uint64_t>(r.outcome));
    h.U64(static_cast<std::uint64_t>(r.steps));
    h.U64(r.collided ? 1 : 0);
    h.U64(std::bit_cast<std::uint64_t>(r.final_ball_distance));
    h.U64(std::bit_cast<std::uint64_t>(r.final_opponent_distance));
  }
  return h.Value();
}

}  // namespace mmrl::bench
