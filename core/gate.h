// The gating signal of eq. 3 (section 3.3):
//   g_i = prod_{t=-T+1..0} exp(lambda p_i^t) / sum_j exp(lambda p_j^t),
// where p_i^t is module i's probability of the transition observed at step t. The product of T
// softmax terms underflows for long windows, so the gate keeps log g_i = sum of
// (lambda p_i^t - logsumexp_j lambda p_j^t) over a ring buffer of the last T steps. The module with
// the largest g acts; ties go to the lowest module index. Before any transition, all g are equal.
#pragma once

#include <span>
#include <vector>

#include "core/learning_config.h"

namespace mmrl::core {

class Gate {
 public:
  Gate(int modules, const GateConfig& config);
  /// Forgets the history (start of an episode).
  void Reset();
  /// Adds one step's probabilities p_i (one per module, in [0, 1]).
  void Observe(std::span<const double> p);
  /// log g_i over the current window.
  std::span<const double> LogSignals() const { return log_g_; }
  /// g_i normalised to sum 1 (for display: the ranking is that of LogSignals).
  std::vector<double> Normalised() const;
  /// The same into `out` (resized), without allocating once `out` has the size.
  void NormalisedInto(std::vector<double>& out) const;
  /// Index of the largest g_i (lowest index on ties).
  int Selected() const;
  int Modules() const { return static_cast<int>(log_g_.size()); }

 private:
  GateConfig config_;
  std::vector<double> history_;  // window x modules, ring buffer of per-step log-softmax terms
  std::vector<double> log_g_;
  int filled_ = 0, head_ = 0;
};

}  // namespace mmrl::core
