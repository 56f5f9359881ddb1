// Internal to solver/: the end of one block of a synchronous sweep, shared by every model form.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

namespace mmrl::solver {

/// For states [begin, end): next(s) = max_a Q(s, a); returns max |next(s) - V(s)| (the block's
/// Bellman residual). Terminal rows of Q are 0, so their next value is 0.
inline double MaxOverActions(const Eigen::MatrixXd& Q, const Eigen::VectorXd& V, Eigen::VectorXd& next, int begin,
                             int end) {
  double residual = 0.0;
  for (int s = begin; s < end; ++s) {
    double best = Q(s, 0);
    for (Eigen::Index a = 1; a < Q.cols(); ++a) best = std::max(best, Q(s, a));
    next[s] = best;
    residual = std::max(residual, std::abs(best - V[s]));
  }
  return residual;
}

}  // namespace mmrl::solver
