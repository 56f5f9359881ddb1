// Pieces shared by the gates that keep per-module log signals (eq. 3 and the likelihood gate): a
// sliding window of per-step log terms, the softmax that normalises log signals, and the argmax
// with ties to the lowest module. Working in logs is what lets a product of T probabilities (or T
// softmax terms) over long windows stay finite.
#pragma once

#include <span>
#include <vector>

namespace mmrl::core {

/// The per-module sum of log terms over the last T steps (T = window), as a ring buffer of T x M.
/// The sum is a fresh sum over the window's slots, in slot order, after every step (never a
/// running total minus the oldest term), so no rounding drift accumulates over long episodes and
/// a -inf term (p = 0) leaves the window cleanly instead of poisoning the sum with inf - inf. The
/// partial sums over slots 0 .. j are kept, so a step re-adds only the slots from the one it
/// overwrote onwards (T / 2 on average instead of T): the same additions in the same order.
class LogWindow {
 public:
  /// `modules` >= 1 and `window` >= 1 (checked by the caller's config validation).
  LogWindow(int modules, int window);
  /// Empties the window (all sums 0).
  void Reset();
  /// The M slots of the step being added; fill them, then Commit().
  std::span<double> Next() {
    return {&terms_[static_cast<std::size_t>(head_) * modules_], static_cast<std::size_t>(modules_)};
  }
  /// Adds the step filled through Next() (dropping the oldest when the window is full).
  void Commit();
  /// Per-module sums over the window.
  std::span<const double> Sums() const {
    return {&prefix_[static_cast<std::size_t>(filled_) * static_cast<std::size_t>(modules_)],
            static_cast<std::size_t>(modules_)};
  }
  int Modules() const { return modules_; }

 private:
  int modules_, window_;
  std::vector<double> terms_;   // window x modules
  std::vector<double> prefix_;  // (window + 1) x modules: row j = sum over slots 0 .. j-1; row filled_ = the sums
  int filled_ = 0, head_ = 0;
};

/// softmax(log_g) into `out` (resized): exp(log_g_i - max) / sum. All -inf (every module called
/// every observation impossible) gives the uniform distribution.
void SoftmaxOfLogsInto(std::span<const double> log_g, std::vector<double>& out);

/// Index of the largest value; ties (including all -inf) go to the lowest index.
int ArgMaxFirst(std::span<const double> v);

}  // namespace mmrl::core
