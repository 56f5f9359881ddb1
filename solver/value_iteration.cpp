#include "solver/value_iteration.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "common/check.h"

namespace mmrl::solver {
namespace {

// y = P x on compressed rows; kept out of line so the compiler does not assume aliasing between
// the row walk and the caller's matrices (an inlined loop over small rows measured 40% slower).
__attribute__((noinline)) void RowTimes(const SparseRows& p, const double* x, double* y) {
  const int* rp = p.RowPtr();
  const int* col = p.Col();
  const double* val = p.Val();
  const int n = p.Size();
  for (int s = 0; s < n; ++s) {
    double acc = 0.0;
    for (int k = rp[s]; k < rp[s + 1]; ++k) acc += val[k] * x[col[k]];
    y[s] = acc;
  }
}

}  // namespace

void Backup(const SparseMdp& mdp, double discount, const Eigen::VectorXd& V, Eigen::MatrixXd& Q) {
  const int S = mdp.States();
  Eigen::VectorXd pv(S);
  for (int a = 0; a < mdp.Actions(); ++a) {
    RowTimes(mdp.P[a], V.data(), pv.data());
    for (int s = 0; s < S; ++s) Q(s, a) = mdp.terminal[s] ? 0.0 : mdp.R(s, a) + discount * pv[s];
  }
}

int GreedyAction(const Eigen::MatrixXd& Q, int s) {
  int best = 0;
  for (int a = 1; a < Q.cols(); ++a) {
    if (Q(s, a) > Q(s, best)) best = a;
  }
  return best;
}

}  // namespace mmrl::solver
