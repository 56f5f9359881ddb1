// The filter gate (gate.kind: filter): the exact Bayesian posterior over which module's behaviour
// is in force, using the task's switching structure (GateContext) instead of a window.
//
// The task draws the opponent's behaviour uniformly before step 0 and redraws it, independently
// of everything before (the same behaviour may come again), before every step t with t % S == 0.
// At Act for step n >= 1 the agent observes its n-th transition (step n-1 -> n), made under the
// behaviour of step n-1. Within a block of S steps the behaviour is fixed, so the posterior over
// the module acting in step n is the prior times the product of p_i over the block's transitions
// seen so far, renormalised. When n % S == 0, step n begins a new block: its behaviour is a fresh
// draw independent of every past observation, so the posterior equals the prior exactly, and
// resetting b to the prior discards no information about the coming step. With one module per
// behaviour this is the exact filter of the switching process, as far as the modules' models are
// the true transition probabilities; a module standing for several behaviours is scored by its
// pooled model, which treats the behaviours' steps as exchangeable (an approximation).
#pragma once

#include <span>
#include <vector>

#include "core/gate.h"

namespace mmrl::core {

/// Belief b over modules: starts at the prior; each Observe multiplies b_i by p_i and renormalises
/// (in logs, so long blocks do not underflow); after the n-th Observe with n % S == 0, b is reset
/// to the prior. An observation every module calls impossible leaves b as it was. Selected = the
/// most probable module (ties to the lowest); NormalisedInto gives b. gate.window and
/// gate.lambda are unused.
class FilterGate final : public Gate {
 public:
  /// `modules` >= 1; `context.prior` empty (uniform) or one weight >= 0 per module with a positive
  /// sum (normalised here); `context.switch_steps` >= 0 (0: no resets). std::invalid_argument.
  FilterGate(int modules, const GateConfig& config, const GateContext& context);
  void Reset() override;
  void Observe(std::span<const double> p) override;
  /// A hold of `frames` steps: b_i *= exp(log_p_i), then the steps count `frames` towards the
  /// redraws. A hold that runs over a redraw resets b to the prior at its end, so the evidence of
  /// its steps after the redraw is lost (the product cannot be split; exact when a hold ends on one).
  void ObserveHeld(std::span<const double> log_p, int frames) override;
  int Selected() const override { return ArgMaxFirst(log_b_); }
  void NormalisedInto(std::vector<double>& out) const override { SoftmaxOfLogsInto(log_b_, out); }
  int Modules() const override { return static_cast<int>(log_b_.size()); }
  /// log b_i, normalised (logsumexp 0).
  std::span<const double> LogBelief() const { return log_b_; }

 private:
  int switch_steps_;
  std::vector<double> log_prior_, log_b_, scratch_;
  long observed_ = 0;  // n: steps observed since Reset

  void Update(std::span<const double> log_p);  // b_i *= exp(log_p_i), renormalised
};

}  // namespace mmrl::core
