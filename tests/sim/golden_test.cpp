// A committed hash of a small batch: any change to physics, sensing, seeding or the trial loop
// shows up in review as a change to this number (Box2D's test_determinism in spirit). Compiled
// with -ffp-contract=off (CMakeLists.txt); a deliberate change updates the constant and says why.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include "bench/runner/batch_runner.h"
#include "core/baseline_agents.h"
#include "sim/sim_config.h"

namespace mmrl::sim {
namespace {

constexpr std::uint64_t kGoldenChaserHash = 0xecb2f0bd4d4fd0d1ULL;  // 64 chaser trials, SeedPlan{5, 0, 0}

TEST(Golden, SmallChaserBatchHashIsCommitted) {
  const TrialSpec spec;
  core::ChaserAgent chaser(spec.Actions());
  for (int threads : {1, 2}) {
    bench::BatchOptions options;
    options.threads = threads;
    const auto results = bench::RunBatch(spec, chaser, {5, 0, 0}, 64, options);
    EXPECT_EQ(fmt::format("{:016x}", bench::HashResults(results)), fmt::format("{:016x}", kGoldenChaserHash))
        << "at " << threads << " threads: results changed; if on purpose, update kGoldenChaserHash and say why";
  }
}

}  // namespace
}  // namespace mmrl::sim
