// How many worker threads a run really uses.
#pragma once

namespace mmrl::bench {

/// The thread count ParallelFor uses for `requested` (0 = all the cores the scheduler allows).
int EffectiveThreads(int requested);

}  // namespace mmrl::bench
