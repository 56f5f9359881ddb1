// The switching-aware gate that does not know the period (gate.kind: hmm; issue 18): an HMM
// forward filter over modules, as MOSAIC's temporal-continuity prior. The hidden behaviour is
// assumed to switch at every observed transition with a constant hazard h = 1 / T (T =
// gate.window, the expected dwell in observed transitions), landing on module i with the task's
// prior weight (GateContext::prior; a redraw may land where it was). Per observation:
//   predict:  b_i <- (1 - h) b_i + h prior_i
//   update:   b_i <- b_i p_i / sum_j b_j p_j
// Unlike the filter gate (filter_gate.h), which resets to the prior at the task's known redraw
// times, this gate is told no switch times: the hazard is its only knowledge of the switching,
// and a T far from the true dwell costs it either memory (T short) or reaction time (T long).
#pragma once

#include <span>
#include <vector>

#include "core/gate.h"

namespace mmrl::core {

/// Belief b over modules (linear, normalised after every step), starting at the prior. An
/// observation every module calls impossible (or one that underflows for all) leaves the
/// prediction. Selected = the most probable module (ties to the lowest); NormalisedInto gives b.
/// gate.lambda is unused; gate.window is T.
class HmmGate final : public Gate {
 public:
  /// `modules` >= 1; `context.prior` empty (uniform) or one weight >= 0 per module with a positive
  /// sum; gate.window >= 1 (checked by config validation). std::invalid_argument otherwise.
  HmmGate(int modules, const GateConfig& config, const GateContext& context);
  void Reset() override;
  void Observe(std::span<const double> p) override;
  /// A hold of `frames` steps: the prediction `frames` times (b <- (1-h)^frames b + (1 - (1-h)^frames)
  /// prior), then one update with the hold's product exp(log_p_i): exact when no switch falls
  /// inside the hold, the usual approximation of a hold as one observation otherwise.
  void ObserveHeld(std::span<const double> log_p, int frames) override;
  int Selected() const override { return ArgMaxFirst(b_); }
  void NormalisedInto(std::vector<double>& out) const override { out.assign(b_.begin(), b_.end()); }
  int Modules() const override { return static_cast<int>(b_.size()); }
  /// h, the per-observation switching hazard (1 / gate.window).
  double Hazard() const { return hazard_; }
  /// b, normalised.
  std::span<const double> Belief() const { return b_; }

 private:
  void Predict(double stay);               // b <- stay b + (1 - stay) prior
  void Update(std::span<const double> w);  // b_i <- b_i w_i, renormalised (kept if the sum is not > 0)

  double hazard_;
  std::vector<double> prior_, b_, scratch_, weights_;  // weights_: a hold's scaled likelihoods
};

}  // namespace mmrl::core
