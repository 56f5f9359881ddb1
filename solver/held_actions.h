// Decisions at state changes as a semi-MDP on a per-step model (Asada et al., Machine Learning
// 23, 1996: an action is a primitive repeated until the state changes).
//
// The agent holds action a from state s until the state changes or `cap` steps pass. With the
// per-step model P_a and q = P_a(s, s), the chance of staying one more step, the hold ends at step
// t (1..cap) in s' != s with probability q^(t-1) P_a(s, s'), or stays in s for all cap steps with
// probability q^cap, after which the agent decides again in s. Discounting every step by gamma,
//   Q(s, a) = sum_{t=1..cap} (gamma q)^(t-1) [ sum_{s' != s} P_a(s, s') (r + gamma V(s')) + q r_ss ]
//             + (gamma q)^cap V(s)
//           = G M(s, a) + ((gamma q)^cap - G gamma q) V(s),
// where M(s, a) = R(s, a) + gamma sum_s' P_a(s, s') V(s') is the per-step backup every model form
// already computes and G = sum_{t=0..cap-1} (gamma q)^t. So a hold changes a backup by two numbers
// per (s, a), scale = G and self = (gamma q)^cap - G gamma q: the factored planner stays factored.
// cap = 1 is the per-step MDP (scale 1, self 0). The weights on V sum to at most gamma (equal at
// cap = 1), so the backup stays a gamma-contraction and ErrorBound() still holds.
//
// Fitting: a hold of t steps is t - 1 self-transitions and one exit, which is exactly what
// counting every step records, so the per-step counts are the hold's maximum-likelihood fit
// (geometric holding time, the factored exit law of eq. 1).
#pragma once

#include <Eigen/Core>

namespace mmrl::solver {

/// The per-(s, a) coefficients of a hold-until-change backup (empty: the per-step MDP).
struct HeldActions {
  int cap = 0;            ///< steps an action is held at most; 0: off
  double discount = 0.0;  ///< the gamma the coefficients were made for
  Eigen::MatrixXd scale;  ///< S x A: G
  Eigen::MatrixXd self;   ///< S x A: (gamma q)^cap - G gamma q

  bool Active() const { return cap > 0; }
  /// Throws std::invalid_argument unless inactive or S x A.
  void Check(int states, int actions) const;
  /// When active, turns per-step backups Q(s, a) of states [s0, s1) into held ones, given the V
  /// they were made from: Q = scale Q + self V(s); terminal states keep Q = 0. Throws
  /// std::invalid_argument (before changing Q) unless Q's shape fits and `gamma` is `discount`.
  void Apply(int s0, int s1, double gamma, const Eigen::VectorXd& V, const unsigned char* terminal,
             Eigen::MatrixXd& Q) const;
};

/// The coefficients for `stay` (S x A, q = P_a(s, s) of the per-step model), `discount` in [0, 1)
/// and `cap` >= 1. Throws std::invalid_argument on bad arguments.
HeldActions MakeHeldActions(const Eigen::MatrixXd& stay, double discount, int cap);

}  // namespace mmrl::solver
