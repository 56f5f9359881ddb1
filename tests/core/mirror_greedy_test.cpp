#include "core/mirror_greedy.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <utility>

#include "core/rng.h"
#include "solver/value_iteration.h"

namespace mmrl::core {
namespace {

// A Q table with Q(m(s), m(a)) = Q(s, a) and many ties: each mirror orbit {(s, a), (m s, m a)}
// gets one value drawn from `levels` values.
Eigen::MatrixXd SymmetricQ(const CellLayout& cells, const ActionSet& actions, int levels, std::uint64_t seed) {
  const int states = cells.Count() * cells.Count();
  Eigen::MatrixXd raw(states, actions.Size());
  Rng rng(seed);
  for (int s = 0; s < states; ++s) {
    for (int a = 0; a < actions.Size(); ++a) raw(s, a) = rng.Index(levels);
  }
  Eigen::MatrixXd Q(states, actions.Size());
  for (int s = 0; s < states; ++s) {
    for (int a = 0; a < actions.Size(); ++a) {
      const std::pair<int, int> rep =
          std::min(std::pair{s, a}, std::pair{MirrorJointState(cells, s), actions.Mirror(a)});
      Q(s, a) = raw(rep.first, rep.second);
    }
  }
  return Q;
}

// Counts non-self-mirror states where the choice in m(s) is not the mirror of the choice in s.
template <class Greedy>
int MirrorViolations(const Eigen::MatrixXd& Q, const CellLayout& cells, const ActionSet& actions, Greedy greedy) {
  int violations = 0;
  for (int s = 0; s < Q.rows(); ++s) {
    const int ms = MirrorJointState(cells, s);
    if (ms == s) continue;
    if (greedy(ms) != actions.Mirror(greedy(s))) ++violations;
  }
  return violations;
}

TEST(MirrorGreedy, ChoiceInTheMirrorStateIsTheMirroredChoice) {
  const ActionSet actions;
  for (const CellLayout& cells : {CellLayout{8, 4}, CellLayout{5, 3}}) {
    const std::uint64_t seed = 42 + cells.sectors;
    SCOPED_TRACE("sectors " + std::to_string(cells.sectors) + ", seed " + std::to_string(seed));
    const Eigen::MatrixXd Q = SymmetricQ(cells, actions, 3, seed);
    EXPECT_EQ(MirrorViolations(Q, cells, actions, [&](int s) { return MirrorGreedyAction(Q, s, cells, actions); }), 0);
    // the lowest-index rule is not mirror-invariant on the same table
    EXPECT_GT(MirrorViolations(Q, cells, actions, [&](int s) { return solver::GreedyAction(Q, s); }), 0);
    for (int s = 0; s < Q.rows(); ++s) {
      EXPECT_EQ(Q(s, MirrorGreedyAction(Q, s, cells, actions)), Q.row(s).maxCoeff()) << "state " << s;
    }
  }
}

TEST(MirrorGreedy, AgreesWithGreedyActionWhenTheMaximumIsUnique) {
  const CellLayout cells{8, 4};
  const ActionSet actions;
  const Eigen::MatrixXd Q = SymmetricQ(cells, actions, 1 << 30, 7);  // ties are then (almost) only mirror pairs
  int unique = 0;
  for (int s = 0; s < Q.rows(); ++s) {
    const double best = Q.row(s).maxCoeff();
    if ((Q.row(s).array() == best).count() != 1) continue;
    ++unique;
    EXPECT_EQ(MirrorGreedyAction(Q, s, cells, actions), solver::GreedyAction(Q, s)) << "state " << s;
  }
  EXPECT_GT(unique, Q.rows() / 2);
}

TEST(MirrorGreedy, TolerantTiesAndBadArguments) {
  const CellLayout cells{8, 4};
  const ActionSet actions;
  const int n = cells.Count();
  Eigen::MatrixXd Q = Eigen::MatrixXd::Zero(n * n, actions.Size());
  const int s = JointState(cells.Cell(6, 1), cells.NotSeen(), n);  // ball ahead-right: not canonical
  ASSERT_GT(s, MirrorJointState(cells, s));
  Q(s, 5) = 1.0;          // (0, 1): turn left
  Q(s, 7) = 1.0 - 1e-13;  // (1, 0): turn right, the mirror of 5
  EXPECT_EQ(MirrorGreedyAction(Q, s, cells, actions), 5);
  EXPECT_EQ(MirrorGreedyAction(Q, s, cells, actions, 1e-12), 7);  // tied: the mirror of the canonical choice
  EXPECT_THROW(MirrorGreedyAction(Q, s, cells, actions, -1.0), std::invalid_argument);
  EXPECT_THROW(MirrorGreedyAction(Eigen::MatrixXd::Zero(n * n, 3), s, cells, actions), std::invalid_argument);
}

}  // namespace
}  // namespace mmrl::core
