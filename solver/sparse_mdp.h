// A finite MDP whose transition matrices are held in SuiteSparse (CHOLMOD) compressed form.
// Row-stochastic P_a (S x S) is stored as the compressed-column matrix of P_a^T, which is the
// same memory as P_a in compressed rows: column j of the CHOLMOD matrix is row j of P_a, so a
// backup walks contiguous memory. Rewards are expected rewards R(s, a) (dense, S x A).
// Terminal states are absorbing with value 0 and are never updated (as tools/gen_mdp.py).
#pragma once

#include <cholmod.h>

#include <Eigen/Core>
#include <memory>
#include <vector>

namespace mmrl::solver {

/// One row-stochastic S x S matrix in CHOLMOD form (P^T compressed by columns = P by rows).
class SparseRows {
 public:
  /// Builds from compressed rows: row_ptr (S+1), col (nnz), val (nnz); columns sorted per row.
  SparseRows(int size, std::vector<int> row_ptr, std::vector<int> col, std::vector<double> val);
  SparseRows(SparseRows&&) noexcept = default;
  SparseRows& operator=(SparseRows&&) noexcept = default;

  int Size() const { return size_; }
  long NonZeros() const { return static_cast<long>(col_.size()); }
  const int* RowPtr() const { return row_ptr_.data(); }
  const int* Col() const { return col_.data(); }
  const double* Val() const { return val_.data(); }
  /// The CHOLMOD view of this matrix (of P^T; no copy). Valid while this object lives.
  const cholmod_sparse* Cholmod() const { return &view_; }

 private:
  void BindView();
  int size_;
  std::vector<int> row_ptr_, col_;
  std::vector<double> val_;
  cholmod_sparse view_{};
};

/// An MDP: one SparseRows per action, expected rewards, terminal mask.
struct SparseMdp {
  std::vector<SparseRows> P;      ///< P[a], row-stochastic
  Eigen::MatrixXd R;              ///< S x A expected reward of taking a in s
  std::vector<unsigned char> terminal;  ///< S flags: 1 = absorbing, V = 0

  int States() const { return static_cast<int>(terminal.size()); }
  int Actions() const { return static_cast<int>(P.size()); }
  long NonZeros() const;
  /// Throws std::invalid_argument on inconsistent sizes; in debug builds also checks rows sum to 1.
  void Validate() const;
};

/// Builder for compressed rows, one row at a time in increasing order.
class RowBuilder {
 public:
  explicit RowBuilder(int size, long reserve = 0);
  /// Appends entry (current row, col) = val; call NextRow() after each row.
  void Add(int col, double val) {
    col_.push_back(col);
    val_.push_back(val);
  }
  void NextRow() { row_ptr_.push_back(static_cast<int>(col_.size())); }
  SparseRows Finish();

 private:
  int size_;
  std::vector<int> row_ptr_{0}, col_;
  std::vector<double> val_;
};

}  // namespace mmrl::solver
