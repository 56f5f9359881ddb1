#include "bench/runner/threads.h"

#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include <algorithm>

namespace mmrl::bench {

int EffectiveThreads(int requested) {
  // global_control caps every arena; max_concurrency() alone would still report the machine.
  const int cap = static_cast<int>(tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism));
  const int available = std::min(tbb::this_task_arena::max_concurrency(), cap);
  return std::max(1, requested > 0 ? std::min(requested, available) : available);
}

}  // namespace mmrl::bench
