// Runs many independent trials concurrently with TBB: one Box2D world and one agent instance
// per trial, results stored in slots by trial index, so any thread count gives the same bytes.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "bench/runner/parallel_for.h"
#include "core/agent.h"
#include "sim/trial.h"

namespace mmrl::bench {

/// Where a batch's seeds come from: TrialSeed(base_seed, point, learn_seed, index).
struct SeedPlan {
  std::uint64_t base_seed = 1;
  std::uint64_t point = 0;       ///< sweep point
  std::uint64_t learn_seed = 0;  ///< which learned system (0: none)
  /// Seed of trial `index`.
  std::uint64_t Seed(std::uint64_t index) const;
};

/// How to run a batch.
struct BatchOptions {
  int threads = 0;        ///< worker threads; 0 = all cores
  bool progress = false;  ///< progress line on stderr
  std::string label = "trials";
  std::vector<int> traced;  ///< trial indices whose per-step trace is recorded
  bool brief = false;       ///< record every trial's per-step brief (sim::StepBrief)
  int first = 0;            ///< index of the batch's first trial (a block of a longer run)
};

/// Runs `count` trials of fresh copies of `prototype` (indices first..first+count-1, results in
/// that order: a block gives the same trials as the same indices of one longer batch). Every trial
/// runs even if some throw; then one std::runtime_error "trial <i> (seed <s>) failed: ..." names
/// the lowest.
std::vector<sim::TrialResult> RunBatch(const sim::TrialSpec& spec, const core::Agent& prototype, const SeedPlan& seeds,
                                       int count, const BatchOptions& options);

/// 64-bit FNV-1a, fed byte by byte (result and config hashes).
class Fnv1a {
 public:
  void Bytes(const void* data, std::size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < n; ++i) h_ = (h_ ^ p[i]) * 0x100000001b3ULL;
  }
  void U64(std::uint64_t v) { Bytes(&v, sizeof v); }  // little-endian on our targets
  std::uint64_t Value() const { return h_; }

 private:
  std::uint64_t h_ = 0xcbf29ce484222325ULL;
};

/// FNV-1a hash over every per-trial result in index order (outcome, steps, collision, distances).
std::uint64_t HashResults(std::span<const sim::TrialResult> results);

}  // namespace mmrl::bench
