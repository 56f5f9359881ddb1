// The solver's Executor (solver/executor.h) on TBB: sweep blocks run as tbb::parallel_for tasks in
// the arena the caller is already in, so planning several modules at once (ParallelFor over
// modules) and the blocks within each share one pool of `threads` workers, never more. Under
// ThreadSanitizer it runs on two plain std::threads instead (Debian's TBB is not built for TSan;
// see parallel_for.h), so TSan still sees the blocks run concurrently.
#pragma once

#include <functional>

#include "solver/executor.h"

namespace mmrl::bench {

/// Runs a sweep's blocks as TBB tasks in the current arena.
class TbbExecutor final : public solver::Executor {
 public:
  void For(int n, const std::function<void(int)>& fn) const override;
};

/// Runs `fn` with at most `threads` workers (0 = all cores) for any TBB work it starts.
void WithThreads(int threads, const std::function<void()>& fn);

}  // namespace mmrl::bench
