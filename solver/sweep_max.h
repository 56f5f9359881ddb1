// Internal to solver/: the end of one block of a synchronous sweep, shared by every model form.
// Both loops run down the columns of Q (column-major, S x A), so they are unit-stride and
// vectorise; each state's operations are the same, in the same order, as a loop along its row.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <vector>

namespace mmrl::solver {

/// The offsets i in [0, n) of the terminal states of a block (terminal[i] != 0), into `out`.
inline void TerminalOffsets(const unsigned char* terminal, int n, std::vector<int>& out) {
  out.clear();
  for (int i = 0; i < n; ++i) {
    if (terminal[i]) out.push_back(i);
  }
}

/// q[i] = terminal ? 0 : r[i] + discount * pv[i] for i in [0, n), the terminal offsets listed
/// in `terminal` (TerminalOffsets): one action's column of a block of Q from its rewards and its
/// backed-up values (P V). Terminal states are few, so the column is computed whole (a loop of
/// one type, which the compiler vectorises) and they are zeroed after; their stored value is the
/// same 0. The list is made once per block, not per action: scanning the flags per action was
/// 12% of a sweep on the medium benchmark MDP.
inline void BackupColumn(double* __restrict q, const double* __restrict r, const double* __restrict pv,
                         const std::vector<int>& terminal, int n, double discount) {
  for (int i = 0; i < n; ++i) q[i] = r[i] + discount * pv[i];
  for (const int i : terminal) q[i] = 0.0;
}

/// For states [begin, end): next(s) = max_a Q(s, a); returns max |next(s) - V(s)| (the block's
/// Bellman residual). Terminal rows of Q are 0, so their next value is 0.
inline double MaxOverActions(const Eigen::MatrixXd& Q, const Eigen::VectorXd& V, Eigen::VectorXd& next, int begin,
                             int end) {
  const int n = end - begin;
  double* __restrict best = next.data() + begin;
  const double* q0 = Q.data() + begin;
  for (int i = 0; i < n; ++i) best[i] = q0[i];
  for (Eigen::Index a = 1; a < Q.cols(); ++a) {
    const double* __restrict qa = Q.data() + a * Q.rows() + begin;
    for (int i = 0; i < n; ++i) best[i] = std::max(best[i], qa[i]);
  }
  const double* v = V.data() + begin;
  double residual = 0.0;
  for (int i = 0; i < n; ++i) residual = std::max(residual, std::abs(best[i] - v[i]));
  return residual;
}

}  // namespace mmrl::solver
