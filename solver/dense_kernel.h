// The planner's dense matrix product, C = A B (row-major, any strides), register-blocked in the
// style of the sparse Kronecker kernel (factored_mdp.cpp): AVX2 lanes picked at run time, never a
// fused multiply-add. Every entry C(i, j) is one sum that starts at 0 and adds A(i, k) B(k, j) for
// k = 0, 1, ..., K - 1 in that order, whatever the tile it falls in and whichever instruction set
// runs, so its bits are those of the plain triple loop (tested) and do not depend on the CPU, the
// block a state falls in or the thread count. Eigen's product runs about a tenth of the core's
// rate here (SSE2 packets only, as our bits must not depend on -march) and sums in its own order.
#pragma once

namespace mmrl::solver {

/// C (M x N, row stride ldc) = A (M x K, row stride lda) B (K x N, row stride ldb); C must not
/// overlap A or B. M, N or K may be 0 (K = 0: C = 0).
void DenseProduct(int M, int N, int K, const double* A, int lda, const double* B, int ldb, double* C, int ldc);

}  // namespace mmrl::solver
