#include "solver/dense_kernel.h"

#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "solver/simd.h"

namespace mmrl::solver {
namespace {

// The plain triple loop: each sum from 0, k in order. The kernel must give these bits exactly.
std::vector<double> Plain(int M, int N, int K, const std::vector<double>& A, int lda, const std::vector<double>& B,
                          int ldb) {
  std::vector<double> C(static_cast<std::size_t>(M) * N);
  for (int i = 0; i < M; ++i) {
    for (int j = 0; j < N; ++j) {
      double acc = 0.0;
      for (int k = 0; k < K; ++k)
        acc += A[static_cast<std::size_t>(i) * lda + k] * B[static_cast<std::size_t>(k) * ldb + j];
      C[static_cast<std::size_t>(i) * N + j] = acc;
    }
  }
  return C;
}

class DenseKernel : public ::testing::TestWithParam<bool> {
 protected:
  void SetUp() override {
    AllowAvx2(GetParam());
    if (GetParam() && !UsingAvx2()) GTEST_SKIP() << "this CPU has no AVX2: the baseline case covers it";
  }
  void TearDown() override { AllowAvx2(true); }
};
INSTANTIATE_TEST_SUITE_P(Avx2AndBaseline, DenseKernel, ::testing::Values(true, false));

TEST_P(DenseKernel, EveryShapeGivesThePlainLoopsBits) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  // Every remainder of the tiles (4 rows, then 3, 2 or 1; 12 columns, then 8, 4 and single ones,
  // at offsets past whole tiles: N = 16, 28), strides wider than the
  // matrices, and K long enough that a different order of the sums would round differently.
  for (int M : {0, 1, 2, 3, 4, 5, 6, 7, 9}) {
    for (int N : {0, 1, 3, 4, 5, 8, 11, 12, 13, 16, 25, 28, 130}) {
      for (int K : {0, 1, 2, 17, 130}) {
        const int lda = K + 3, ldb = N + 2, ldc = N + 5;
        std::vector<double> A(static_cast<std::size_t>(M) * lda), B(static_cast<std::size_t>(K) * ldb);
        for (auto& x : A) x = u(rng);
        for (auto& x : B) x = u(rng);
        std::vector<double> C(static_cast<std::size_t>(M) * ldc, 99.0);
        DenseProduct(M, N, K, A.data(), lda, B.data(), ldb, C.data(), ldc);
        const std::vector<double> want = Plain(M, N, K, A, lda, B, ldb);
        for (int i = 0; i < M; ++i) {
          for (int j = 0; j < ldc; ++j) {
            const double got = C[static_cast<std::size_t>(i) * ldc + j];
            if (j < N) {
              ASSERT_EQ(got, want[static_cast<std::size_t>(i) * N + j])
                  << M << "x" << N << "x" << K << " at " << i << "," << j;
            } else {
              ASSERT_EQ(got, 99.0) << "a column past N was written";
            }
          }
        }
      }
    }
  }
}

}  // namespace
}  // namespace mmrl::solver
