// Runs a function over an index range on worker threads. Every index runs even when some throw:
// each index's exception is kept in its own slot, and after the loop ONE std::runtime_error names
// the lowest failing index, its message and how many indices failed. Which indices fail does not
// depend on scheduling, so the error is the same at any thread count.
//
// Executor: TBB (a task_arena of `threads`) in normal builds. Under ThreadSanitizer
// (`__SANITIZE_THREAD__`, set by g++ -fsanitize=thread) Debian's TBB, not built for TSan, gives
// false positives inside its own scheduler; there we use plain std::threads pulling indices from
// an atomic counter instead, with the same per-index slots, so TSan checks our code and Box2D's
// rather than TBB's internals. See tests/tsan.supp.
#pragma once

#include <functional>
#include <string>

#if defined(__SANITIZE_THREAD__)
#define MMRL_PARALLEL_FOR_STD_THREADS 1
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define MMRL_PARALLEL_FOR_STD_THREADS 1
#endif
#endif

namespace mmrl::bench {

/// Names index `i` in an error message, e.g. "trial 3 (seed 42)".
using IndexDescriber = std::function<std::string(int)>;

/// Runs `fn(i)` for every i in [0, n) on `threads` workers (0 = all cores); fn must be thread-safe.
/// Throws std::invalid_argument for n < 0 or threads < 0, and after the loop one
/// std::runtime_error (nesting the original) if any fn(i) threw; "index <i>" names the index.
void ParallelFor(int n, int threads, const std::function<void(int)>& fn);

/// As above, with `describe(i)` naming the failing index in the error message.
void ParallelFor(int n, int threads, const std::function<void(int)>& fn, const IndexDescriber& describe);

namespace detail {

/// The std::thread executor (used under TSan), exposed so normal builds test it too: runs
/// `body(i)` for i in [0, n) on `workers` threads pulling indices from an atomic counter.
/// `body` must not throw.
void RunOnStdThreads(int n, int workers, const std::function<void(int)>& body);

}  // namespace detail
}  // namespace mmrl::bench
