#include "solver/dense_kernel.h"

#include <cstring>

#include "solver/simd.h"

namespace mmrl::solver {
namespace {

// Four doubles, lane by lane (GCC's vector extension; -ffp-contract=off keeps a * b + c two
// roundings, as in the scalar loop).
using Lanes = double __attribute__((vector_size(32)));
inline __attribute__((always_inline)) Lanes Load(const double* p) {
  Lanes v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
inline __attribute__((always_inline)) void Store(double* p, Lanes v) { std::memcpy(p, &v, sizeof v); }
inline __attribute__((always_inline)) Lanes Splat(double x) { return Lanes{x, x, x, x}; }

// R rows x 4L columns of C: R x L accumulators stay in registers over the whole k loop (at R = 4,
// L = 3: 12 of the 16 AVX2 registers, 3 for the row of B, 1 for the broadcast; the baseline build
// holds a four-double vector in two SSE registers and spills some: slower, the same bits).
template <int R, int L>
inline __attribute__((always_inline)) void Tile(int K, const double* A, int lda, const double* B, int ldb, double* C,
                                                int ldc) {
  Lanes acc[R][L];
  for (int r = 0; r < R; ++r) {
    for (int l = 0; l < L; ++l) acc[r][l] = Splat(0.0);
  }
  for (int k = 0; k < K; ++k) {
    Lanes b[L];
    for (int l = 0; l < L; ++l) b[l] = Load(B + static_cast<long>(k) * ldb + 4 * l);
    for (int r = 0; r < R; ++r) {
      const Lanes a = Splat(A[static_cast<long>(r) * lda + k]);
      for (int l = 0; l < L; ++l) acc[r][l] += a * b[l];
    }
  }
  for (int r = 0; r < R; ++r) {
    for (int l = 0; l < L; ++l) Store(C + static_cast<long>(r) * ldc + 4 * l, acc[r][l]);
  }
}

// R rows of C, all N columns: tiles of 12, then 8 and 4 columns, then single columns.
template <int R>
inline __attribute__((always_inline)) void Rows(int N, int K, const double* A, int lda, const double* B, int ldb,
                                                double* C, int ldc) {
  int j = 0;
  for (; j + 12 <= N; j += 12) Tile<R, 3>(K, A, lda, B + j, ldb, C + j, ldc);
  if (j + 8 <= N) {
    Tile<R, 2>(K, A, lda, B + j, ldb, C + j, ldc);
    j += 8;
  }
  if (j + 4 <= N) {
    Tile<R, 1>(K, A, lda, B + j, ldb, C + j, ldc);
    j += 4;
  }
  for (; j < N; ++j) {
    for (int r = 0; r < R; ++r) {
      double acc = 0.0;
      for (int k = 0; k < K; ++k) acc += A[static_cast<long>(r) * lda + k] * B[static_cast<long>(k) * ldb + j];
      C[static_cast<long>(r) * ldc + j] = acc;
    }
  }
}

inline __attribute__((always_inline)) void ProductImpl(int M, int N, int K, const double* A, int lda, const double* B,
                                                       int ldb, double* C, int ldc) {
  int i = 0;
  for (; i + 4 <= M; i += 4)
    Rows<4>(N, K, A + static_cast<long>(i) * lda, lda, B, ldb, C + static_cast<long>(i) * ldc, ldc);
  const double* a = A + static_cast<long>(i) * lda;
  double* c = C + static_cast<long>(i) * ldc;
  switch (M - i) {
    case 3:
      Rows<3>(N, K, a, lda, B, ldb, c, ldc);
      break;
    case 2:
      Rows<2>(N, K, a, lda, B, ldb, c, ldc);
      break;
    case 1:
      Rows<1>(N, K, a, lda, B, ldb, c, ldc);
      break;
    default:
      break;
  }
}

__attribute__((target("avx2"), noinline)) void ProductAvx2(int M, int N, int K, const double* A, int lda,
                                                           const double* B, int ldb, double* C, int ldc) {
  ProductImpl(M, N, K, A, lda, B, ldb, C, ldc);
}

__attribute__((noinline)) void ProductBase(int M, int N, int K, const double* A, int lda, const double* B, int ldb,
                                           double* C, int ldc) {
  ProductImpl(M, N, K, A, lda, B, ldb, C, ldc);
}

}  // namespace

void DenseProduct(int M, int N, int K, const double* A, int lda, const double* B, int ldb, double* C, int ldc) {
  if (UsingAvx2())
    ProductAvx2(M, N, K, A, lda, B, ldb, C, ldc);
  else
    ProductBase(M, N, K, A, lda, B, ldb, C, ldc);
}

}  // namespace mmrl::solver
