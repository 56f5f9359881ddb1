// A finite MDP whose transition matrices are held as plain compressed rows (CSR).
// Row-stochastic P_a (S x S) is stored by rows, so a backup walks contiguous memory; the same
// arrays are the compressed-column matrix of P_a^T, which solver/cholmod_view.h (internal to
// solver/) hands to CHOLMOD without a copy. Rewards are expected rewards R(s, a) (dense, S x A).
// Terminal states are absorbing with value 0 and are never updated (as in the benchmark MDP
// format, gen_mdp.py).
#pragma once

#include <Eigen/Core>
#include <utility>
#include <vector>

#include "solver/held_actions.h"

namespace mmrl::solver {

/// One row-stochastic S x S matrix in compressed rows.
class SparseRows {
 public:
  /// Builds from compressed rows: row_ptr (S+1, from 0, non-decreasing, ending at nnz), col
  /// (nnz, in [0, S), strictly increasing within each row), val (nnz). Throws
  /// std::invalid_argument naming the parameter and the offending row or entry.
  SparseRows(int size, std::vector<int> row_ptr, std::vector<int> col, std::vector<double> val);
  /// Move-only: a matrix can be large, and a copy is never needed.
  SparseRows(SparseRows&&) noexcept = default;
  /// Move-only, as the constructor above.
  SparseRows& operator=(SparseRows&&) noexcept = default;

  /// S, the number of rows and of columns.
  int Size() const { return size_; }
  /// Stored entries.
  long NonZeros() const { return static_cast<long>(col_.size()); }
  /// S+1 offsets: row s is entries [RowPtr()[s], RowPtr()[s+1]).
  const int* RowPtr() const { return row_ptr_.data(); }
  /// Column of each entry.
  const int* Col() const { return col_.data(); }
  /// Probability of each entry.
  const double* Val() const { return val_.data(); }

 private:
  void CheckRow(int s) const;
  int size_;
  std::vector<int> row_ptr_, col_;
  std::vector<double> val_;
};

/// An MDP: one SparseRows per action, expected rewards, terminal mask.
struct SparseMdp {
  std::vector<SparseRows> P;            ///< P[a], row-stochastic
  Eigen::MatrixXd R;                    ///< S x A expected reward of taking a in s
  std::vector<unsigned char> terminal;  ///< S flags: 1 = absorbing, V = 0
  HeldActions held;                     ///< decisions at state changes (held_actions.h); inactive: per step

  /// S x A: P_a(s, s), the chance the state stays one step.
  Eigen::MatrixXd StayProbabilities() const;
  /// S, the size of the terminal mask.
  int States() const { return static_cast<int>(terminal.size()); }
  /// A, the number of transition matrices.
  int Actions() const { return static_cast<int>(P.size()); }
  /// Stored entries over all actions.
  long NonZeros() const;
  /// Throws std::invalid_argument on inconsistent sizes; with MMRL_VALIDATION also checks that
  /// non-terminal rows sum to 1 within 1e-9 (MMRL_VALIDATE: aborts with the row).
  void Validate() const;
  /// Blocks of states a sweep is split into (each written by one task).
  int SweepBlocks() const;
  /// The states [first, second) of block `block`.
  std::pair<int, int> BlockRows(int block) const;
  /// States per block (the last may hold fewer): about 2^18 stored entries over all actions, from
  /// 16 to 1024 states.
  int RowsPerBlock() const;
  /// One block of a synchronous sweep: for its states s, Q(s, a) = R(s, a) + gamma sum P V
  /// (0 at terminal states; held by `held` when active) and next(s) = max_a Q(s, a); returns
  /// max |next(s) - V(s)| over the block.
  double SweepBlock(int block, double discount, const Eigen::VectorXd& V, Eigen::MatrixXd& Q,
                    Eigen::VectorXd& next) const;
};

/// Builder for compressed rows, one row at a time, columns strictly increasing within a row.
class RowBuilder {
 public:
  /// Starts an S x S matrix; `reserve` is the expected number of entries.
  explicit RowBuilder(int size, long reserve = 0);
  /// Appends entry (current row, col) = val; call NextRow() after each row.
  void Add(int col, double val) {
    col_.push_back(col);
    val_.push_back(val);
  }
  /// Ends the current row.
  void NextRow() { row_ptr_.push_back(static_cast<int>(col_.size())); }
  /// Hands the rows over (the builder is empty afterwards); throws as SparseRows' constructor.
  SparseRows Finish();

 private:
  int size_;
  std::vector<int> row_ptr_{0}, col_;
  std::vector<double> val_;
};

}  // namespace mmrl::solver
