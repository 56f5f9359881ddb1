#include "core/mirror_greedy.h"

#include <stdexcept>

namespace mmrl::core {

int MirrorGreedyAction(const Eigen::MatrixXd& Q, int s, const CellLayout& cells, const ActionSet& actions,
                       double tie_tolerance) {
  if (Q.cols() != actions.Size()) throw std::invalid_argument("MirrorGreedyAction: Q must have one column per action");
  if (!(tie_tolerance >= 0.0)) throw std::invalid_argument("MirrorGreedyAction: tie_tolerance must be >= 0");
  const double best = Q.row(s).maxCoeff();
  const bool canonical = s <= MirrorJointState(cells, s);
  int chosen = -1;
  for (int a = 0; a < actions.Size(); ++a) {
    if (Q(s, a) < best - tie_tolerance) continue;
    // canonical half: lowest tied index; the other half: the tied action whose mirror is lowest
    if (chosen < 0 || (canonical ? a < chosen : actions.Mirror(a) < actions.Mirror(chosen))) chosen = a;
  }
  return chosen;
}

}  // namespace mmrl::core
