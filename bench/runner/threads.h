// How many worker threads a run really uses.
#pragma once

namespace mmrl::bench {

/// The most worker threads a command accepts (its --threads is refused above this, naming it).
inline constexpr int kMaxThreads = 1024;

/// The thread count ParallelFor uses for `requested` (0 = all the cores the scheduler allows):
/// never more than the scheduler allows (TBB runs at most one thread per core unless told
/// otherwise), so the count printed is the count used.
int EffectiveThreads(int requested);

}  // namespace mmrl::bench
