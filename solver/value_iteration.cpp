#include "solver/value_iteration.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "common/check.h"

namespace mmrl::solver {
void Backup(const SparseMdp& mdp, double discount, const Eigen::VectorXd& V, Eigen::MatrixXd& Q) {
  Eigen::VectorXd next(mdp.States());
  for (int k = 0; k < mdp.SweepBlocks(); ++k) mdp.SweepBlock(k, discount, V, Q, next);
}

int GreedyAction(const Eigen::MatrixXd& Q, int s) {
  int best = 0;
  for (int a = 1; a < Q.cols(); ++a) {
    if (Q(s, a) > Q(s, best)) best = a;
  }
  return best;
}

}  // namespace mmrl::solver
