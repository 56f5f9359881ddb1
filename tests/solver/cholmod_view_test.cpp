#include "solver/cholmod_view.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

namespace mmrl::solver {
namespace {

// Each test owns a started CHOLMOD workspace.
class CholmodSparseView : public ::testing::Test {
 protected:
  void SetUp() override { ASSERT_TRUE(cholmod_start(&common_)); }
  void TearDown() override { cholmod_finish(&common_); }
  cholmod_common common_{};
};

// Uniform double in [0, 1) from the top 53 raw bits (std distributions are implementation-defined).
double Unit(std::mt19937_64& g) { return static_cast<double>(g() >> 11) * 0x1.0p-53; }

// A random S x S row-stochastic matrix: columns drawn with probability 0.1 plus one fixed column
// per row (so no row is empty), visited in increasing order, positive weights normalised per row.
SparseRows RandomStochastic(int S, std::mt19937_64& g) {
  RowBuilder b(S);
  for (int s = 0; s < S; ++s) {
    std::vector<int> cols;
    std::vector<double> w;
    double total = 0.0;
    for (int c = 0; c < S; ++c) {
      if (c != (7 * s + 3) % S && Unit(g) >= 0.1) continue;
      cols.push_back(c);
      w.push_back(0.1 + Unit(g));
      total += w.back();
    }
    for (std::size_t k = 0; k < cols.size(); ++k) b.Add(cols[k], w[k] / total);
    b.NextRow();
  }
  return b.Finish();
}

// A one-column cholmod_dense over v (no copy).
cholmod_dense DenseView(std::vector<double>& v) {
  cholmod_dense d{};
  d.nrow = d.nzmax = d.d = v.size();
  d.ncol = 1;
  d.x = v.data();
  d.xtype = CHOLMOD_REAL;
  d.dtype = CHOLMOD_DOUBLE;
  return d;
}

TEST_F(CholmodSparseView, SharesTheRowsMemory) {
  RowBuilder b(2);
  b.Add(0, 0.25);
  b.Add(1, 0.75);
  b.NextRow();
  b.Add(1, 1.0);
  b.NextRow();
  const SparseRows p = b.Finish();
  const cholmod_sparse v = CholmodView(p);
  EXPECT_EQ(v.nrow, 2u);
  EXPECT_EQ(v.ncol, 2u);
  EXPECT_EQ(v.nzmax, 3u);
  EXPECT_EQ(static_cast<const int*>(v.p), p.RowPtr());
  EXPECT_EQ(static_cast<const int*>(v.i), p.Col());
  EXPECT_EQ(static_cast<const double*>(v.x), p.Val());
}

// sdmult with transpose = 1 on the view of P^T is y = P x: it must equal the plain CSR loop on a
// matrix that is not symmetric (so P x and P^T x differ), and CHOLMOD must accept the view as a
// valid matrix, sorted flag included (cholmod_check_sparse checks the order of each column).
TEST_F(CholmodSparseView, TransposedSdmultIsTheCsrProduct) {
  for (std::uint64_t seed : {11u, 12u, 13u}) {
    std::mt19937_64 g(seed);
    const int S = 40;
    const SparseRows p = RandomStochastic(S, g);
    cholmod_sparse view = CholmodView(p);
    ASSERT_TRUE(cholmod_check_sparse(&view, &common_)) << "seed " << seed;

    std::vector<double> x(S), y(S, -1.0), expected(S, 0.0);
    for (double& xi : x) xi = 2.0 * Unit(g) - 1.0;
    for (int s = 0; s < S; ++s) {
      for (int k = p.RowPtr()[s]; k < p.RowPtr()[s + 1]; ++k) expected[s] += p.Val()[k] * x[p.Col()[k]];
    }
    cholmod_dense X = DenseView(x), Y = DenseView(y);
    double alpha[2] = {1.0, 0.0}, beta[2] = {0.0, 0.0};
    ASSERT_TRUE(cholmod_sdmult(&view, 1, alpha, beta, &X, &Y, &common_)) << "seed " << seed;
    for (int s = 0; s < S; ++s) EXPECT_NEAR(y[s], expected[s], 1e-14) << "seed " << seed << ", row " << s;

    double transposed = 0.0;  // (P^T x)[0], to show the test can tell the two products apart
    for (int s = 0; s < S; ++s) {
      for (int k = p.RowPtr()[s]; k < p.RowPtr()[s + 1]; ++k) transposed += p.Col()[k] == 0 ? p.Val()[k] * x[s] : 0.0;
    }
    EXPECT_GT(std::abs(transposed - expected[0]), 1e-6) << "seed " << seed;
  }
}

}  // namespace
}  // namespace mmrl::solver
