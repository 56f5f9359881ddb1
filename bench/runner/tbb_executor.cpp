#include "bench/runner/tbb_executor.h"

#include "bench/runner/threads.h"

#include "bench/runner/parallel_for.h"

#ifndef MMRL_PARALLEL_FOR_STD_THREADS
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#endif

namespace mmrl::bench {

void TbbExecutor::For(int n, const std::function<void(int)>& fn) const {
#ifdef MMRL_PARALLEL_FOR_STD_THREADS
  detail::RunOnStdThreads(n, 2, fn);  // real concurrency for ThreadSanitizer to check
#else
  tbb::parallel_for(tbb::blocked_range<int>(0, n, 1), [&](const tbb::blocked_range<int>& r) {
    for (int i = r.begin(); i != r.end(); ++i) fn(i);
  });
#endif
}

void WithThreads(int threads, const std::function<void()>& fn) {
#ifdef MMRL_PARALLEL_FOR_STD_THREADS
  (void)threads;
  fn();
#else
  tbb::task_arena arena(EffectiveThreads(threads));  // an arena beyond the cores gets no more threads
  arena.execute(fn);
#endif
}

}  // namespace mmrl::bench
