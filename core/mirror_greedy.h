// A mirror-invariant greedy action: the task is symmetric about the field's centre line, so a
// module planned on a symmetric model has Q(m(s), m(a)) = Q(s, a), with m the mirror of cells
// (CellLayout::MirrorCell) and of actions (ActionSet::Mirror). solver::GreedyAction breaks ties
// toward the lowest action index, and the index order is not mirror-invariant: of the tied pair
// (0, 1) "right wheel forward" (turn left) and (1, 0) "left wheel forward" (turn right), it always
// picks the left turn, in a state and in its mirror image alike. This rule keeps the lowest index
// in the "canonical" half of the states (s < m(s), and self-mirror states, where nothing can be
// symmetric) and takes the mirror image of that choice in the other half, so the choice in m(s)
// is m(choice in s) whenever the ties are mirrored. Deterministic; identical to GreedyAction
// when the maximum is unique. Not used by the agents (the default stays GreedyAction).
#pragma once

#include <Eigen/Core>

#include "core/action_set.h"
#include "core/cells.h"

namespace mmrl::core {

/// Greedy action of row s of Q (S x A joint states, see JointState) with mirror-invariant ties:
/// actions within `tie_tolerance` (>= 0) of the row maximum count as tied.
int MirrorGreedyAction(const Eigen::MatrixXd& Q, int s, const CellLayout& cells, const ActionSet& actions,
                       double tie_tolerance = 0.0);

}  // namespace mmrl::core
