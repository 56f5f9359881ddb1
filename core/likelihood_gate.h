// The likelihood gate (gate.kind: likelihood): each module's responsibility is the likelihood of
// the last T observed transitions under its model, log g_i = sum_{t=-T+1..0} log p_i^t, as in
// MOSAIC (Wolpert & Kawato's responsibility signal with a flat prior). Unlike eq. 3 it has no free
// scale: lambda is unused, and the ratio g_i / g_j is exactly the likelihood ratio of the window.
#pragma once

#include <span>
#include <vector>

#include "core/gate.h"
#include "core/log_window.h"

namespace mmrl::core {

/// log g_i = sum of log p_i over a window of the last T = `config.window` steps; normalised gates
/// are softmax(log g); the largest acts, ties to the lowest module. A p_i of 0 makes log g_i = -inf
/// until that step leaves the window. Before any transition all g are equal.
class LikelihoodGate final : public Gate {
 public:
  /// `modules` >= 1; config validated first (ParameterError), nothing allocated before.
  LikelihoodGate(int modules, const GateConfig& config);
  void Reset() override { window_.Reset(); }
  void Observe(std::span<const double> p) override;
  /// One window slot per held transition, its log-probability as given (no round trip through exp).
  void ObserveHeld(std::span<const double> log_p, int frames) override;
  int Selected() const override { return ArgMaxFirst(window_.Sums()); }
  void NormalisedInto(std::vector<double>& out) const override { SoftmaxOfLogsInto(window_.Sums(), out); }
  int Modules() const override { return window_.Modules(); }
  /// log g_i over the current window.
  std::span<const double> LogSignals() const { return window_.Sums(); }

 private:
  LogWindow window_;
};

}  // namespace mmrl::core
