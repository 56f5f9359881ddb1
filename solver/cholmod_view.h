// Internal to solver/: the only solver header that includes cholmod.h. Include it from solver
// .cpp files and solver tests only; headers under core/ and above see plain CSR arrays
// (SparseRows) and never SuiteSparse.
//
// A row-stochastic P held in compressed rows is, in the same memory, the compressed-column
// matrix of P^T: column j of the view is row j of P. So CHOLMOD can use P without a copy, and
// cholmod_sdmult(view, transpose = 1, ...) computes y = P x.
#pragma once

#include <cholmod.h>

#include <cstddef>

#include "solver/sparse_mdp.h"

namespace mmrl::solver {

/// A cholmod_sparse of P^T over p's arrays (no copy); valid while p lives. CHOLMOD must only
/// read it (the C API takes non-const pointers; the routines that multiply do not write).
inline cholmod_sparse CholmodView(const SparseRows& p) {
  cholmod_sparse v{};
  v.nrow = static_cast<std::size_t>(p.Size());
  v.ncol = static_cast<std::size_t>(p.Size());
  v.nzmax = static_cast<std::size_t>(p.NonZeros());
  v.p = const_cast<int*>(p.RowPtr());
  v.i = const_cast<int*>(p.Col());
  v.x = const_cast<double*>(p.Val());
  v.stype = 0;  // unsymmetric
  v.itype = CHOLMOD_INT;
  v.xtype = CHOLMOD_REAL;
  v.dtype = CHOLMOD_DOUBLE;
  v.sorted = 1;  // true: SparseRows refuses columns that do not increase strictly in a row
  v.packed = 1;
  return v;
}

}  // namespace mmrl::solver
