// Settings of the learning system: model estimation (prior, rewards) and the gate (eq. 3).
#pragma once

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

  /// Throws std::invalid_argument naming the field ("model.prior: ...").
  void Validate() const;
};

/// The gating signal of eq. 3: g_i = prod_{t=-T+1..0} exp(lambda p_i^t) / sum_j exp(lambda p_j^t).
struct GateConfig {
  double lambda = 20.0;  ///< scaling factor, > 0
  int window = 30;       ///< T, control steps, >= 1

  /// Throws std::invalid_argument naming the field ("gate.lambda: ...").
  void Validate() const;
};

}  // namespace mmrl::core
