#include "solver/sparse_mdp.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace mmrl::solver {

SparseRows::SparseRows(int size, std::vector<int> row_ptr, std::vector<int> col, std::vector<double> val)
    : size_(size), row_ptr_(std::move(row_ptr)), col_(std::move(col)), val_(std::move(val)) {
  if (size < 0 || static_cast<int>(row_ptr_.size()) != size + 1 || col_.size() != val_.size() ||
      row_ptr_.back() != static_cast<int>(col_.size())) {
    throw std::invalid_argument("SparseRows: row_ptr must have size+1 entries ending at nnz = col.size() = val.size()");
  }
}

long SparseMdp::NonZeros() const {
  long n = 0;
  for (const auto& p : P) n += p.NonZeros();
  return n;
}

void SparseMdp::Validate() const {
  const int S = States();
  if (P.empty()) throw std::invalid_argument("SparseMdp: at least one action is required");
  if (R.rows() != S || R.cols() != Actions()) {
    throw std::invalid_argument("SparseMdp: R must be S x A = " + std::to_string(S) + " x " + std::to_string(Actions()));
  }
  for (const auto& p : P) {
    if (p.Size() != S) throw std::invalid_argument("SparseMdp: every P[a] must be S x S");
  }
#ifndef NDEBUG
  for (const auto& p : P) {
    for (int s = 0; s < S; ++s) {
      double sum = 0;
      for (int k = p.RowPtr()[s]; k < p.RowPtr()[s + 1]; ++k) sum += p.Val()[k];
      if (!terminal[s] && std::abs(sum - 1.0) > 1e-9) {
        throw std::invalid_argument("SparseMdp: row " + std::to_string(s) + " sums to " + std::to_string(sum));
      }
    }
  }
#endif
}

RowBuilder::RowBuilder(int size, long reserve) : size_(size) {
  row_ptr_.reserve(static_cast<size_t>(size) + 1);
  col_.reserve(static_cast<size_t>(reserve));
  val_.reserve(static_cast<size_t>(reserve));
}

SparseRows RowBuilder::Finish() { return SparseRows(size_, std::move(row_ptr_), std::move(col_), std::move(val_)); }

}  // namespace mmrl::solver
