// Only the public solver headers: SuiteSparse must not come with them (core/ and everything above
// include these; cholmod.h stays inside solver/, behind solver/cholmod_view.h).
#include "solver/sparse_mdp.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "common/check.h"
#include "solver/dense_reference.h"
#include "solver/value_iteration.h"

#if defined(CHOLMOD_H) || defined(SUITESPARSE_MAIN_VERSION)
#error "a public solver header includes SuiteSparse (cholmod.h); only solver/cholmod_view.h may"
#endif

namespace mmrl::solver {
namespace {

// The message of the std::invalid_argument SparseRows throws, or "no error".
std::string ErrorOf(int size, std::vector<int> row_ptr, std::vector<int> col, std::vector<double> val) {
  try {
    SparseRows p(size, std::move(row_ptr), std::move(col), std::move(val));
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no error";
}

// True if `text` contains every one of `parts`; failures print the whole message.
::testing::AssertionResult Mentions(const std::string& text, std::initializer_list<const char*> parts) {
  for (const char* part : parts) {
    if (text.find(part) == std::string::npos) {
      return ::testing::AssertionFailure() << "'" << text << "' does not mention '" << part << "'";
    }
  }
  return ::testing::AssertionSuccess();
}

TEST(SparseRows, KeepsPlainCompressedRows) {
  const SparseRows p(2, {0, 2, 3}, {0, 1, 1}, {0.25, 0.75, 1.0});
  EXPECT_EQ(p.Size(), 2);
  EXPECT_EQ(p.NonZeros(), 3);
  EXPECT_EQ(p.RowPtr()[1], 2);
  EXPECT_EQ(p.Col()[1], 1);
  EXPECT_EQ(p.Val()[0], 0.25);
}

TEST(SparseRows, AcceptsEmptyRows) {
  const SparseRows p(3, {0, 1, 1, 2}, {2, 0}, {1.0, 1.0});
  EXPECT_EQ(p.NonZeros(), 2);
}

TEST(SparseRows, RefusesInconsistentLengths) {
  EXPECT_TRUE(Mentions(ErrorOf(2, {0, 1}, {0}, {1.0}), {"row_ptr", "size + 1"}));
  EXPECT_TRUE(Mentions(ErrorOf(1, {0, 1}, {0}, {1.0, 0.5}), {"val", "col"}));
  EXPECT_TRUE(Mentions(ErrorOf(1, {0, 2}, {0}, {1.0}), {"row_ptr[1]", "nnz"}));
  EXPECT_TRUE(Mentions(ErrorOf(-1, {}, {}, {}), {"size"}));
}

TEST(SparseRows, RefusesARowPtrNotStartingAtZero) {
  EXPECT_TRUE(Mentions(ErrorOf(2, {1, 1, 2}, {0, 1}, {1.0, 1.0}), {"row_ptr[0]", "0", "1"}));
}

TEST(SparseRows, RefusesADecreasingRowPtr) {
  // Row 1 would be entries [2, 1).
  EXPECT_TRUE(Mentions(ErrorOf(3, {0, 2, 1, 3}, {0, 1, 2}, {0.5, 0.5, 1.0}), {"row_ptr", "non-decreasing", "row 1"}));
}

TEST(SparseRows, RefusesColumnsOutsideTheMatrix) {
  EXPECT_TRUE(Mentions(ErrorOf(2, {0, 1, 2}, {0, 2}, {1.0, 1.0}), {"col[1] = 2", "row 1", "[0, 2)"}));
  EXPECT_TRUE(Mentions(ErrorOf(2, {0, 1, 2}, {-1, 1}, {1.0, 1.0}), {"col[0] = -1", "row 0", "[0, 2)"}));
}

// The CHOLMOD view says its columns are sorted, so that has to be true: SparseRows refuses a row
// whose columns do not increase strictly (a repeat is refused too: CHOLMOD forbids duplicates).
TEST(SparseRows, RefusesColumnsNotIncreasingWithinARow) {
  EXPECT_TRUE(Mentions(ErrorOf(3, {0, 1, 3, 4}, {0, 2, 1, 2}, {1.0, 0.5, 0.5, 1.0}),
                       {"col", "strictly increasing", "row 1", "col[2] = 1"}));
  EXPECT_TRUE(
      Mentions(ErrorOf(2, {0, 2, 3}, {1, 1, 1}, {0.5, 0.5, 1.0}), {"strictly increasing", "row 0", "col[1] = 1"}));
}

TEST(RowBuilder, RefusesUnsortedRowsOnFinish) {
  RowBuilder b(2);
  b.Add(1, 0.5);
  b.Add(0, 0.5);
  b.NextRow();
  b.Add(1, 1.0);
  b.NextRow();
  EXPECT_THROW(b.Finish(), std::invalid_argument);
}

// A two-state MDP whose state-0 row sums to `row0_sum`; state 1 is terminal.
SparseMdp TwoStates(double row0_sum) {
  SparseMdp mdp;
  mdp.P.emplace_back(2, std::vector<int>{0, 2, 3}, std::vector<int>{0, 1, 1},
                     std::vector<double>{0.5, row0_sum - 0.5, 1.0});
  mdp.R = Eigen::MatrixXd::Zero(2, 1);
  mdp.terminal = {0, 1};
  return mdp;
}

TEST(SparseMdp, RefusesInconsistentSizesInEveryBuild) {
  SparseMdp mdp = TwoStates(1.0);
  EXPECT_NO_THROW(mdp.Validate());
  mdp.R.resize(2, 2);
  EXPECT_THROW(mdp.Validate(), std::invalid_argument);
  mdp = TwoStates(1.0);
  mdp.terminal = {0, 0, 1};
  EXPECT_THROW(mdp.Validate(), std::invalid_argument);
}

// Rows summing to 1 is a costly invariant: checked by MMRL_VALIDATE (builds with MMRL_VALIDATE=ON).
TEST(SparseMdpDeathTest, ValidatorCatchesARowNotSummingToOne) {
  if (!kMmrlValidation) GTEST_SKIP() << "built without MMRL_VALIDATION";
  TwoStates(1.0 + 1e-12).Validate();  // within 1e-9 of 1: accepted
  EXPECT_DEATH(TwoStates(1.5).Validate(), "P\\[0\\] row 0 sums to 1.5\n.*invariant violated");
  EXPECT_DEATH(TwoStates(1.0 + 1e-6).Validate(), "row 0 sums to 1.0000009");
}

// A terminal row is never backed up, so it may sum to anything.
TEST(SparseMdp, IgnoresTerminalRowSums) {
  SparseMdp mdp = TwoStates(1.0);
  mdp.terminal = {1, 1};
  mdp.P[0] = SparseRows(2, {0, 1, 2}, {0, 1}, {0.3, 1.0});
  EXPECT_NO_THROW(mdp.Validate());
}

// A sweep's backup sums each row in four partial sums: every row length (0 to 11, so every
// remainder of 4) gives R + gamma P V to rounding, against the same sum taken entry by entry.
TEST(SparseMdp, BacksUpRowsOfEveryLengthToRounding) {
  const int S = 12;
  RowBuilder b(S);
  std::vector<std::vector<std::pair<int, double>>> rows(S);
  for (int s = 0; s < S; ++s) {  // row s holds s entries (row 0 none: a terminal state)
    for (int j = 0; j < s; ++j) rows[s].emplace_back(j, 1.0 / s);
    for (const auto& [c, p] : rows[s]) b.Add(c, p);
    b.NextRow();
  }
  SparseMdp mdp;
  mdp.P.push_back(b.Finish());
  mdp.R = Eigen::VectorXd::LinSpaced(S, -1.0, 1.0);
  mdp.terminal.assign(S, 0);
  mdp.terminal[0] = 1;
  mdp.Validate();
  Eigen::VectorXd V = Eigen::VectorXd::LinSpaced(S, 0.5, 7.25), next(S);
  Eigen::MatrixXd Q(S, 1);
  ASSERT_EQ(mdp.SweepBlocks(), 1);
  mdp.SweepBlock(0, 0.9, V, Q, next);
  EXPECT_EQ(Q(0, 0), 0.0);
  for (int s = 1; s < S; ++s) {
    double sum = 0.0;
    for (const auto& [c, p] : rows[s]) sum += p * V[c];
    EXPECT_NEAR(Q(s, 0), mdp.R(s, 0) + 0.9 * sum, 1e-14) << "row of " << s << " entries";
  }
}

// Blocks are sized by stored entries: a small model with dense rows still gives several blocks,
// a sparse one blocks of at most 1024 states; they tile the states in order.
TEST(SparseMdp, SizesSweepBlocksByStoredEntries) {
  const auto model = [](int S, int per_row) {
    SparseMdp mdp;
    for (int a = 0; a < 9; ++a) {
      RowBuilder b(S, static_cast<long>(S) * per_row);
      for (int s = 0; s < S; ++s) {
        for (int j = 0; j < per_row; ++j) b.Add(j, 1.0 / per_row);
        b.NextRow();
      }
      mdp.P.push_back(b.Finish());
    }
    mdp.R = Eigen::MatrixXd::Zero(S, 9);
    mdp.terminal.assign(static_cast<std::size_t>(S), 0);
    return mdp;
  };
  const SparseMdp dense = model(1156, 1090), sparse = model(4000, 49);
  EXPECT_EQ(dense.RowsPerBlock(), 26);  // a learned module: 2^18 / (9 x 1090) states per block
  EXPECT_EQ(dense.SweepBlocks(), 45);
  EXPECT_EQ(sparse.RowsPerBlock(), 594);          // the benchmark's rows: 2^18 / (9 x 49)
  EXPECT_EQ(model(300, 5).RowsPerBlock(), 1024);  // very sparse rows: at most 1024 states
  for (const SparseMdp* m : {&dense, &sparse}) {
    int expected_begin = 0;
    for (int k = 0; k < m->SweepBlocks(); ++k) {
      const auto [begin, end] = m->BlockRows(k);
      EXPECT_EQ(begin, expected_begin);
      EXPECT_GT(end, begin);
      EXPECT_LE(end - begin, 1024);
      expected_begin = end;
    }
    EXPECT_EQ(expected_begin, m->States());
  }
}

}  // namespace
}  // namespace mmrl::solver
