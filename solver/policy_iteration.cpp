#include "solver/policy_iteration.h"

#include <umfpack.h>

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

namespace mmrl::solver {
namespace {

// The rows of I - gamma P_pi in compressed rows (row s: the policy's action's row of P).
struct Csr {
  std::vector<int> ptr{0}, col;
  std::vector<double> val;
};

// Appends row s of I - gamma P_pi given the entries (c, p) of P_pi's row, sorted by column.
void AppendRow(Csr& m, int s, double discount, const std::vector<std::pair<int, double>>& row) {
  bool diagonal = false;
  for (const auto& [c, p] : row) {
    if (!diagonal && c > s) {
      m.col.push_back(s);
      m.val.push_back(1.0);
      diagonal = true;
    }
    const double v = (c == s ? 1.0 : 0.0) - discount * p;
    if (c == s) diagonal = true;
    m.col.push_back(c);
    m.val.push_back(v);
  }
  if (!diagonal) {
    m.col.push_back(s);
    m.val.push_back(1.0);
  }
  m.ptr.push_back(static_cast<int>(m.col.size()));
}

// Solves A x = b for A given by compressed rows (= the compressed columns of A^T).
Eigen::VectorXd Solve(const Csr& a, const Eigen::VectorXd& b) {
  const int n = static_cast<int>(b.size());
  void *symbolic = nullptr, *numeric = nullptr;
  double control[UMFPACK_CONTROL], info[UMFPACK_INFO];
  umfpack_di_defaults(control);
  int status = umfpack_di_symbolic(n, n, a.ptr.data(), a.col.data(), a.val.data(), &symbolic, control, info);
  if (status != UMFPACK_OK)
    throw std::runtime_error("UMFPACK symbolic factorisation failed: " + std::to_string(status));
  status = umfpack_di_numeric(a.ptr.data(), a.col.data(), a.val.data(), symbolic, &numeric, control, info);
  umfpack_di_free_symbolic(&symbolic);
  if (status != UMFPACK_OK) throw std::runtime_error("UMFPACK numeric factorisation failed: " + std::to_string(status));
  Eigen::VectorXd x(n);
  // The arrays are A^T in compressed columns, so solve the transposed system A^T^T x = A x = b.
  status = umfpack_di_solve(UMFPACK_At, a.ptr.data(), a.col.data(), a.val.data(), x.data(), b.data(), numeric, control,
                            info);
  umfpack_di_free_numeric(&numeric);
  if (status != UMFPACK_OK) throw std::runtime_error("UMFPACK solve failed: " + std::to_string(status));
  return x;
}

template <class Model, class RowOf>
ValueIterationResult Run(const Model& mdp, const ValueIterationConfig& config, RowOf row_of) {
  config.Validate();
  mdp.Validate();
  if (mdp.held.Active()) {
    throw std::invalid_argument(
        "PolicyIteration: held actions (decisions at state changes) are planned by value iteration only");
  }
  const int S = mdp.States(), A = mdp.Actions();
  ValueIterationResult out;
  out.Q = Eigen::MatrixXd::Zero(S, A);
  out.V = Eigen::VectorXd::Zero(S);
  std::vector<int> policy(static_cast<std::size_t>(S), 0);
  std::vector<std::pair<int, double>> row;
  for (out.iterations = 1; out.iterations <= config.max_iterations; ++out.iterations) {
    Csr m;
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(S);
    for (int s = 0; s < S; ++s) {
      row.clear();
      if (!mdp.terminal[static_cast<std::size_t>(s)]) {
        row_of(s, policy[static_cast<std::size_t>(s)], row);
        rhs[s] = mdp.R(s, policy[static_cast<std::size_t>(s)]);
      }
      AppendRow(m, s, config.discount, row);
    }
    out.V = Solve(m, rhs);
    Backup(mdp, config.discount, out.V, out.Q);
    ++out.sweeps;
    bool stable = true;
    for (int s = 0; s < S; ++s) {
      int& a = policy[static_cast<std::size_t>(s)];
      int best = a;
      for (int b = 0; b < A; ++b) {
        if (out.Q(s, b) > out.Q(s, best) + 1e-13 * (1.0 + std::abs(out.Q(s, best)))) best = b;
      }
      if (best != a) stable = false;
      a = best;
    }
    out.residual = (out.Q.rowwise().maxCoeff() - out.V).cwiseAbs().maxCoeff();
    if (stable) {
      out.converged = true;
      break;
    }
  }
  if (!out.converged) out.iterations = config.max_iterations;
  out.V = out.Q.rowwise().maxCoeff();  // T V: what the bound below is about
  out.error_bound = ErrorBound(config.discount, out.residual);
  return out;
}

}  // namespace

ValueIterationResult PolicyIteration(const SparseMdp& mdp, const ValueIterationConfig& config) {
  return Run(mdp, config, [&](int s, int a, std::vector<std::pair<int, double>>& row) {
    const SparseRows& p = mdp.P[static_cast<std::size_t>(a)];
    for (int k = p.RowPtr()[s]; k < p.RowPtr()[s + 1]; ++k) row.emplace_back(p.Col()[k], p.Val()[k]);
  });
}

ValueIterationResult PolicyIteration(const FactoredMdp& mdp, const ValueIterationConfig& config) {
  return Run(mdp, config,
             [&](int s, int a, std::vector<std::pair<int, double>>& row) { KroneckerRow(mdp, a, s, row); });
}

}  // namespace mmrl::solver
