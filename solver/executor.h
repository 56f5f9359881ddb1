// How the solver runs independent pieces of work in parallel without knowing any thread library:
// the caller passes an Executor (bench/runner adapts TBB to it; tests and single-threaded use take
// Serial()). A sweep is split into blocks of states that write disjoint outputs and are reduced in
// block order, so the result is the same bits whichever executor runs it.
#pragma once

#include <functional>

namespace mmrl::solver {

/// Runs fn(i) for every i in [0, n), possibly concurrently; returns when all are done.
class Executor {
 public:
  virtual ~Executor() = default;
  /// Calls fn(0), ..., fn(n-1) in any order, any of them at the same time.
  virtual void For(int n, const std::function<void(int)>& fn) const = 0;
};

/// Everything on the calling thread, in index order.
class SerialExecutor final : public Executor {
 public:
  void For(int n, const std::function<void(int)>& fn) const override {
    for (int i = 0; i < n; ++i) fn(i);
  }
};

/// The shared serial executor.
inline const Executor& Serial() {
  static const SerialExecutor serial;
  return serial;
}

}  // namespace mmrl::solver
