#include "solver/value_iteration.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "common/check.h"

namespace mmrl::solver {
int GreedyAction(const Eigen::MatrixXd& Q, int s) {
  int best = 0;
  for (int a = 1; a < Q.cols(); ++a) {
    if (Q(s, a) > Q(s, best)) best = a;
  }
  return best;
}

}  // namespace mmrl::solver
