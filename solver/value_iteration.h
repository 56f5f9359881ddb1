// Value iteration (eq. 2 of the paper) on a SparseMdp:
//   Q(s, a) = R(s, a) + gamma * sum_s' P_a(s, s') V(s'),   V(s) = max_a Q(s, a),
// with V = 0 and Q = 0 at terminal states. Synchronous (Jacobi) sweeps, so the result does not
// depend on the order rows are visited in (and a row-parallel sweep can give the same bytes).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <stdexcept>
#include <vector>

#include "common/check.h"
#include "common/params.h"
#include "solver/executor.h"
#include "solver/sparse_mdp.h"

namespace mmrl::solver {

/// Settings of value iteration.
struct ValueIterationConfig {
  double discount = 0.99;     ///< gamma in [0, 1)
  double tolerance = 1e-6;    ///< stop when max_s |V_k+1 - V_k| < tolerance, > 0
  int max_iterations = 5000;  ///< sweep cap, >= 1

  /// Throws ParameterError naming the field ("discount").
  void Validate() const { CheckFields(*this); }

  template <class S, class V>
  static void Fields(S& s, V& v) {
    v("discount", s.discount, Spec("", "gamma of eq. 2").AtLeast(0).Below(1));
    v("tolerance", s.tolerance, Spec("", "stop when max |V_k+1 - V_k| < tolerance").Above(0));
    v("max_iterations", s.max_iterations, Spec("", "sweep cap").AtLeast(1));
  }
};

/// What value iteration returns.
struct ValueIterationResult {
  Eigen::MatrixXd Q;         ///< S x A action values
  Eigen::VectorXd V;         ///< S state values
  int iterations = 0;        ///< sweeps (value iteration) or policy improvements (policy iteration)
  int sweeps = 0;            ///< Bellman backups over all states and actions
  double residual = 0.0;     ///< the Bellman residual max |T V - V| of the V before the last backup
  double error_bound = 0.0;  ///< guaranteed max |V - V*| (ErrorBound of the residual)
  bool converged = false;
};

/// What a Bellman residual guarantees: if max |T V - V| = r, then max |T V - V*| <= gamma r / (1 - gamma).
/// Value iteration returns T V, so this bounds its error.
inline double ErrorBound(double discount, double residual) { return discount * residual / (1.0 - discount); }

/// One synchronous backup of any model form: Q = R + gamma * P V (terminal rows 0).
template <class Model>
void Backup(const Model& mdp, double discount, const Eigen::VectorXd& V, Eigen::MatrixXd& Q) {
  Eigen::VectorXd next(mdp.States());
  for (int k = 0; k < mdp.SweepBlocks(); ++k) mdp.SweepBlock(k, discount, V, Q, next);
}

/// Value iteration from V = V0 (zero when empty) on any model form (AI-Toolbox style: one loop
/// over a model concept). A model provides Validate(), States(), Actions(), SweepBlocks() and
/// SweepBlock() (one block of a synchronous sweep with the max over actions fused in):
/// SparseMdp (explicit joint matrices) and FactoredMdp (Kronecker factors, factored_mdp.h) do.
/// Blocks run on `executor` and write disjoint states; the residual is a max over blocks (exact,
/// order-free), so the result is the same bits at any thread count.
template <class Model>
ValueIterationResult ValueIteration(const Model& mdp, const ValueIterationConfig& config,
                                    const Executor& executor = Serial(), const Eigen::VectorXd& V0 = {}) {
  config.Validate();
  mdp.Validate();
  const int S = mdp.States();
  ValueIterationResult out;
  out.Q = Eigen::MatrixXd::Zero(S, mdp.Actions());
  out.V = Eigen::VectorXd::Zero(S);
  if (V0.size() != 0) {  // warm start (a nearby model's values)
    if (V0.size() != S) throw std::invalid_argument("ValueIteration: V0 must have one value per state or be empty");
    out.V = V0;
  }
  Eigen::VectorXd next(S);
  std::vector<double> block_residual(static_cast<std::size_t>(mdp.SweepBlocks()), 0.0);
  for (out.iterations = 1; out.iterations <= config.max_iterations; ++out.iterations) {
    executor.For(mdp.SweepBlocks(), [&](int k) {
      block_residual[static_cast<std::size_t>(k)] = mdp.SweepBlock(k, config.discount, out.V, out.Q, next);
    });
    out.residual = 0.0;
    for (double r : block_residual) out.residual = std::max(out.residual, r);
    out.V.swap(next);
    if (out.residual < config.tolerance) {
      out.converged = true;
      break;
    }
  }
  if (!out.converged) out.iterations = config.max_iterations;
  out.sweeps = out.iterations;
  out.error_bound = ErrorBound(config.discount, out.residual);
  MMRL_VALIDATE(out.V.allFinite() && out.Q.allFinite());
  return out;
}

/// Greedy action of row s of Q (ties -> the lowest action index).
int GreedyAction(const Eigen::MatrixXd& Q, int s);

}  // namespace mmrl::solver
