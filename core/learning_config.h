// Settings of the learning system: model estimation (prior, rewards) and the gate (eq. 3).
#pragma once

#include <string>

#include "common/params.h"

namespace mmrl::core {

/// How experience becomes forward and reward models.
struct ModelConfig {
  /// Dirichlet pseudo-count per (cell, action) row, spread evenly over every next cell: the
  /// estimate is (n(x, a, x') + prior / K) / (n(x, a) + prior). A row never experienced is
  /// uniform; no transition has probability 0 (the gate multiplies probabilities). > 0.
  double prior = 0.5;
  double reward_catch = 1.0;       ///< reward on catching the ball
  double reward_collision = -1.0;  ///< reward on touching the opponent
  double reward_step = 0.0;        ///< reward of any other step

  /// Throws ParameterError naming the field ("prior").
  void Validate() const { CheckFields(*this); }

  template <class S, class V>
  static void Fields(S& s, V& v) {
    v("prior", s.prior, Spec("", "Dirichlet pseudo-count per (cell, action) row, spread over all next cells").Above(0));
    v("reward_catch", s.reward_catch, Spec("", "reward on catching the ball"));
    v("reward_collision", s.reward_collision, Spec("", "reward on touching the opponent"));
    v("reward_step", s.reward_step, Spec("", "reward of any other step"));
  }
};

/// True when `name` is a registered gate (core/gate_registry.cpp).
bool IsKnownGate(const std::string& name);
/// Comma-separated registered gate names.
std::string KnownGateNames();

/// The gating signal: which rule (eq. 3 by default) and its parameters.
struct GateConfig {
  std::string kind = "softmax-product";  ///< registered gate; "softmax-product" is eq. 3
  double lambda = 20.0;  ///< scaling factor, > 0
  int window = 30;       ///< T, control steps, >= 1

  /// Throws ParameterError naming the field ("lambda").
  void Validate() const { CheckFields(*this); }

  template <class S, class V>
  static void Fields(S& s, V& v) {
    v("kind", s.kind, Spec("", "gating rule (softmax-product: eq. 3)").OneOf(IsKnownGate, KnownGateNames, "gate"));
    v("lambda", s.lambda, Spec("", "lambda of eq. 3: scale of the softmax over the modules' probabilities").Above(0));
    v("window", s.window, Spec("control steps", "T of eq. 3: the product runs over the last T steps").AtLeast(1).AtMost(100000));
  }
};

}  // namespace mmrl::core
