// Only the public solver headers: SuiteSparse must not come with them (core/ and everything above
// include these; cholmod.h stays inside solver/, behind solver/cholmod_view.h).
#include "solver/sparse_mdp.h"

#include <gtest/gtest.h>

#include "solver/dense_reference.h"
#include "solver/value_iteration.h"

#if defined(CHOLMOD_H) || defined(SUITESPARSE_MAIN_VERSION)
#error "a public solver header includes SuiteSparse (cholmod.h); only solver/cholmod_view.h may"
#endif

namespace mmrl::solver {
namespace {

TEST(SparseRows, KeepsPlainCompressedRows) {
  const SparseRows p(2, {0, 2, 3}, {0, 1, 1}, {0.25, 0.75, 1.0});
  EXPECT_EQ(p.Size(), 2);
  EXPECT_EQ(p.NonZeros(), 3);
  EXPECT_EQ(p.RowPtr()[1], 2);
  EXPECT_EQ(p.Col()[1], 1);
  EXPECT_EQ(p.Val()[0], 0.25);
}

}  // namespace
}  // namespace mmrl::solver
