#include "solver/value_iteration.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <utility>
#include <vector>

#include "common/check.h"
#include "core/rng.h"
#include "solver/dense_reference.h"

namespace mmrl::solver {
namespace {

SparseRows Rows(int n, const std::vector<std::vector<std::pair<int, double>>>& rows) {
  RowBuilder b(n);
  for (const auto& row : rows) {
    for (auto [c, v] : row) b.Add(c, v);
    b.NextRow();
  }
  return b.Finish();
}

// A corridor 0 - 1 - 2 with state 2 terminal. Action 0 moves right surely, action 1 stays.
// Reward 1 for reaching 2 from 1, -0.1 per other step. By hand with gamma = 0.9:
//   Q(1, right) = 1, V(1) = 1;  Q(0, right) = -0.1 + 0.9 * 1 = 0.8;  Q(0, stay) = -0.1 + 0.9 * 0.8 = 0.62.
TEST(ValueIteration, SolvesAHandCheckedCorridor) {
  SparseMdp mdp;
  mdp.P.push_back(Rows(3, {{{1, 1.0}}, {{2, 1.0}}, {{2, 1.0}}}));
  mdp.P.push_back(Rows(3, {{{0, 1.0}}, {{1, 1.0}}, {{2, 1.0}}}));
  mdp.R.resize(3, 2);
  mdp.R << -0.1, -0.1, 1.0, -0.1, 0.0, 0.0;
  mdp.terminal = {0, 0, 1};
  const auto r = ValueIteration(mdp, {0.9, 1e-12, 1000});
  ASSERT_TRUE(r.converged);
  EXPECT_NEAR(r.V[1], 1.0, 1e-9);
  EXPECT_NEAR(r.V[0], 0.8, 1e-9);
  EXPECT_NEAR(r.Q(0, 1), 0.62, 1e-9);
  EXPECT_NEAR(r.Q(1, 1), -0.1 + 0.9 * 1.0, 1e-9);
  EXPECT_EQ(r.V[2], 0.0);
  EXPECT_EQ(GreedyAction(r.Q, 0), 0);
}

// A two-state loop solvable in closed form: from state 0, action 0 pays 1 and stays w.p. 0.5,
// else moves to the terminal state: V = 1 + gamma * 0.5 * V, so V = 1 / (1 - 0.5 gamma).
TEST(ValueIteration, MatchesAClosedForm) {
  SparseMdp mdp;
  mdp.P.push_back(Rows(2, {{{0, 0.5}, {1, 0.5}}, {{1, 1.0}}}));
  mdp.R.resize(2, 1);
  mdp.R << 1.0, 0.0;
  mdp.terminal = {0, 1};
  const auto r = ValueIteration(mdp, {0.8, 1e-13, 10000});
  EXPECT_NEAR(r.V[0], 1.0 / (1.0 - 0.4), 1e-10);
}

SparseMdp RandomMdp(int S, int A, int per_row, std::uint64_t seed) {
  core::Rng rng(seed);
  SparseMdp mdp;
  mdp.R.resize(S, A);
  mdp.terminal.assign(S, 0);
  for (int s = 0; s < S; s += 7) mdp.terminal[s] = 1;
  for (int a = 0; a < A; ++a) {
    RowBuilder b(S);
    for (int s = 0; s < S; ++s) {
      std::vector<double> w(per_row);
      double total = 0;
      for (double& v : w) total += v = 0.1 + rng.Uniform();
      // Columns (s + 3k + a) mod S are distinct while 3 (per_row - 1) < S, but wrap around near the
      // end of the matrix, so sort them: RowBuilder wants strictly increasing columns in a row.
      std::vector<std::pair<int, double>> row;
      for (int k = 0; k < per_row; ++k) row.emplace_back((s + k * 3 + a) % S, w[k] / total);
      std::sort(row.begin(), row.end());
      for (auto [c, v] : row) b.Add(c, v);
      b.NextRow();
      mdp.R(s, a) = mdp.terminal[s] ? 0.0 : rng.Uniform(-1.0, 1.0);
    }
    mdp.P.push_back(b.Finish());
  }
  return mdp;
}

TEST(ValueIteration, AgreesWithTheDenseReference) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const SparseMdp mdp = RandomMdp(60, 4, 5, seed);
    const ValueIterationConfig config{0.95, 1e-10, 5000};
    const auto sparse = ValueIteration(mdp, config);
    const auto dense = DenseValueIteration(ToDense(mdp), config);
    ASSERT_TRUE(sparse.converged) << "seed " << seed;
    EXPECT_EQ(sparse.iterations, dense.iterations) << "seed " << seed;
    EXPECT_LT((sparse.Q - dense.Q).cwiseAbs().maxCoeff(), 1e-9) << "seed " << seed;
    for (int s = 0; s < mdp.States(); ++s) {
      if (mdp.terminal[s]) {
        EXPECT_EQ(sparse.V[s], 0.0);
      }
    }
  }
}

TEST(ValueIteration, StopsAtTheIterationCapAndSaysSo) {
  const SparseMdp mdp = RandomMdp(30, 2, 3, 9);
  const auto r = ValueIteration(mdp, {0.99, 1e-14, 5});
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.iterations, 5);
}

TEST(ValueIteration, RefusesBadSettingsAndShapes) {
  SparseMdp mdp = RandomMdp(10, 2, 2, 4);
  EXPECT_THROW(ValueIteration(mdp, {1.0, 1e-6, 10}), std::invalid_argument);
  EXPECT_THROW(ValueIteration(mdp, {0.9, 0.0, 10}), std::invalid_argument);
  mdp.R.resize(10, 3);
  EXPECT_THROW(ValueIteration(mdp, {0.9, 1e-6, 10}), std::invalid_argument);
}

// V and Q finite after value iteration is checked by MMRL_VALIDATE (builds with MMRL_VALIDATE=ON):
// an infinite reward turns V into inf and then NaN (inf - inf in the residual).
TEST(ValueIterationDeathTest, ValidatorCatchesNonFiniteValues) {
  if (!kMmrlValidation) GTEST_SKIP() << "built without MMRL_VALIDATION";
  SparseMdp mdp = RandomMdp(10, 2, 2, 5);
  EXPECT_TRUE(ValueIteration(mdp, {0.9, 1e-6, 50}).V.allFinite());
  mdp.R(1, 0) = std::numeric_limits<double>::infinity();
  EXPECT_DEATH(ValueIteration(mdp, {0.9, 1e-6, 50}), "invariant violated: .*Finite");
}

}  // namespace
}  // namespace mmrl::solver
