#include "solver/dense_reference.h"

#include <stdexcept>

namespace mmrl::solver {

DenseMdp ToDense(const SparseMdp& mdp) {
  if (mdp.held.Active())
    throw std::invalid_argument("ToDense: held actions (decisions at state changes) are not supported");
  DenseMdp d;
  const int S = mdp.States();
  for (const auto& p : mdp.P) {
    Eigen::MatrixXd m = Eigen::MatrixXd::Zero(S, S);
    for (int s = 0; s < S; ++s) {
      for (int k = p.RowPtr()[s]; k < p.RowPtr()[s + 1]; ++k) m(s, p.Col()[k]) += p.Val()[k];
    }
    d.P.push_back(std::move(m));
  }
  d.R = mdp.R;
  d.terminal = mdp.terminal;
  return d;
}

ValueIterationResult DenseValueIteration(const DenseMdp& mdp, const ValueIterationConfig& config) {
  config.Validate();
  const int S = static_cast<int>(mdp.terminal.size());
  const int A = static_cast<int>(mdp.P.size());
  ValueIterationResult out;
  out.Q = Eigen::MatrixXd::Zero(S, A);
  out.V = Eigen::VectorXd::Zero(S);
  for (out.iterations = 1; out.iterations <= config.max_iterations; ++out.iterations) {
    for (int a = 0; a < A; ++a) out.Q.col(a) = mdp.R.col(a) + config.discount * (mdp.P[a] * out.V);
    for (int s = 0; s < S; ++s) {
      if (mdp.terminal[s]) out.Q.row(s).setZero();
    }
    const Eigen::VectorXd next = out.Q.rowwise().maxCoeff();
    out.residual = (next - out.V).cwiseAbs().maxCoeff();
    out.V = next;
    if (out.residual < config.tolerance) {
      out.converged = true;
      break;
    }
  }
  if (!out.converged) out.iterations = config.max_iterations;
  return out;
}

}  // namespace mmrl::solver
