#include "bench/runner/parallel_for.h"

#include "bench/runner/threads.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <stdexcept>
#include <thread>
#include <vector>

#ifndef MMRL_PARALLEL_FOR_STD_THREADS
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#endif

namespace mmrl::bench {
namespace {

std::string DescribeIndex(int i) { return "index " + std::to_string(i); }

std::string MessageOf(const std::exception_ptr& error) {
  try {
    std::rethrow_exception(error);
  } catch (const std::exception& e) {
    return e.what();
  } catch (...) {
    return "unknown exception (not derived from std::exception)";
  }
}

// Throws one error for the lowest failing index, nesting its original exception.
void ThrowFirstFailure(const std::vector<std::exception_ptr>& errors, const IndexDescriber& describe) {
  const auto first = std::find_if(errors.begin(), errors.end(), [](const auto& e) { return e != nullptr; });
  if (first == errors.end()) return;
  const auto failed = std::count_if(first, errors.end(), [](const auto& e) { return e != nullptr; });
  const int index = static_cast<int>(first - errors.begin());
  const std::string message = describe(index) + " failed: " + MessageOf(*first) + " (" + std::to_string(failed) +
                              " of " + std::to_string(errors.size()) + " failed; the lowest is shown)";
  try {
    std::rethrow_exception(*first);
  } catch (...) {
    std::throw_with_nested(std::runtime_error(message));
  }
}

#ifndef MMRL_PARALLEL_FOR_STD_THREADS
void RunOnTbb(int n, int threads, const std::function<void(int)>& body) {
  tbb::task_arena arena(EffectiveThreads(threads));  // beyond the cores TBB adds no threads: the count used
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<int>(0, n, 1), [&](const tbb::blocked_range<int>& r) {
      for (int i = r.begin(); i != r.end(); ++i) body(i);
    });
  });
}
#endif

}  // namespace

namespace detail {

void RunOnStdThreads(int n, int workers, const std::function<void(int)>& body) {
  std::atomic<int> next{0};
  const auto work = [&] {
    for (int i = next.fetch_add(1, std::memory_order_relaxed); i < n; i = next.fetch_add(1, std::memory_order_relaxed))
      body(i);
  };
  {
    std::vector<std::jthread> helpers;
    const int spawned = std::clamp(workers, 1, std::max(n, 1)) - 1;
    helpers.reserve(static_cast<std::size_t>(spawned));
    for (int t = 0; t < spawned; ++t) helpers.emplace_back(work);
    work();
  }  // joins the helpers: their slot writes happen-before the caller reads them
}

}  // namespace detail

void ParallelFor(int n, int threads, const std::function<void(int)>& fn) { ParallelFor(n, threads, fn, DescribeIndex); }

void ParallelFor(int n, int threads, const std::function<void(int)>& fn, const IndexDescriber& describe) {
  if (n < 0) throw std::invalid_argument("ParallelFor: n must be >= 0, got " + std::to_string(n));
  if (threads < 0)
    throw std::invalid_argument("ParallelFor: threads must be >= 0 (0 = all cores), got " + std::to_string(threads));
  std::vector<std::exception_ptr> errors(static_cast<std::size_t>(n));
  const auto body = [&](int i) {
    try {
      fn(i);
    } catch (...) {
      errors[static_cast<std::size_t>(i)] = std::current_exception();
    }
  };
#ifdef MMRL_PARALLEL_FOR_STD_THREADS
  detail::RunOnStdThreads(n, EffectiveThreads(threads), body);  // the count used is the count reported
#else
  RunOnTbb(n, threads, body);
#endif
  ThrowFirstFailure(errors, describe);
}

}  // namespace mmrl::bench
