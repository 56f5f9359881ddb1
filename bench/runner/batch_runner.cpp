#include "bench/runner/batch_runner.h"

#include <algorithm>
#include <bit>
#include <cstring>
#include <stdexcept>
#include <string>

#include "bench/runner/progress.h"
#include "core/rng.h"
#include "sim/soccer_world.h"

namespace mmrl::bench {

std::uint64_t SeedPlan::Seed(std::uint64_t index) const { return core::TrialSeed(base_seed, point, learn_seed, index); }

std::vector<sim::TrialResult> RunBatch(const sim::TrialSpec& spec, const core::Agent& prototype, const SeedPlan& seeds,
                                       int count, const BatchOptions& options) {
  if (count < 0) throw std::invalid_argument("RunBatch: count must be >= 0, got " + std::to_string(count));
  if (options.first < 0)
    throw std::invalid_argument("RunBatch: first must be >= 0, got " + std::to_string(options.first));
  const int first = options.first;
  std::vector<sim::TrialResult> results(static_cast<std::size_t>(count));
  Progress progress(options.label, count, options.progress);
  const auto run_trial = [&](int i) {
    auto agent = prototype.Fresh();
    sim::TrialOptions trial_options;
    trial_options.record_trace =
        std::find(options.traced.begin(), options.traced.end(), first + i) != options.traced.end();
    trial_options.record_brief = options.brief;
    results[i] = sim::RunTrial(spec, *agent, seeds.Seed(static_cast<std::uint64_t>(first + i)), trial_options);
    progress.Add();
  };
  const auto describe = [&](int i) {
    return "trial " + std::to_string(first + i) + " (seed " +
           std::to_string(seeds.Seed(static_cast<std::uint64_t>(first + i))) + ")";
  };
  ParallelFor(count, options.threads, run_trial, describe);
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
