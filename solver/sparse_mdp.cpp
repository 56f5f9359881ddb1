#include "solver/sparse_mdp.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <utility>

#include "common/check.h"
#include "solver/sweep_max.h"

namespace mmrl::solver {

namespace {

// Throws the constructor's std::invalid_argument.
[[noreturn]] void Refuse(const std::string& what) { throw std::invalid_argument("SparseRows: " + what); }

// "name[k] = value", to name an offending entry.
std::string Entry(const char* name, std::size_t k, long value) {
  return std::string(name) + "[" + std::to_string(k) + "] = " + std::to_string(value);
}

// True if every non-terminal row of p sums to 1 within 1e-9; else prints the first bad row.
[[maybe_unused]] bool RowsSumToOne(const SparseRows& p, const std::vector<unsigned char>& terminal, std::size_t a) {
  for (int s = 0; s < p.Size(); ++s) {
    double sum = 0.0;
    for (int k = p.RowPtr()[s]; k < p.RowPtr()[s + 1]; ++k) sum += p.Val()[k];
    if (!terminal[static_cast<std::size_t>(s)] && std::abs(sum - 1.0) > 1e-9) {
      std::fprintf(stderr, "SparseMdp: P[%zu] row %d sums to %.17g\n", a, s, sum);
      return false;
    }
  }
  return true;
}

}  // namespace

SparseRows::SparseRows(int size, std::vector<int> row_ptr, std::vector<int> col, std::vector<double> val)
    : size_(size), row_ptr_(std::move(row_ptr)), col_(std::move(col)), val_(std::move(val)) {
  if (size < 0) Refuse("size must be >= 0, got " + std::to_string(size));
  if (row_ptr_.size() != static_cast<std::size_t>(size) + 1) {
    Refuse("row_ptr must have size + 1 = " + std::to_string(size + 1L) + " entries, got " +
           std::to_string(row_ptr_.size()));
  }
  if (val_.size() != col_.size()) {
    Refuse("val must have one entry per col entry: " + std::to_string(val_.size()) + " vs " +
           std::to_string(col_.size()));
  }
  if (row_ptr_[0] != 0) Refuse(Entry("row_ptr", 0, row_ptr_[0]) + ": row_ptr must start at 0");
  for (std::size_t s = 0; s < static_cast<std::size_t>(size); ++s) {
    if (row_ptr_[s + 1] < row_ptr_[s]) {
      Refuse(Entry("row_ptr", s + 1, row_ptr_[s + 1]) + " < " + Entry("row_ptr", s, row_ptr_[s]) +
             ": row_ptr must be non-decreasing (row " + std::to_string(s) + ")");
    }
  }
  if (static_cast<std::size_t>(row_ptr_.back()) != col_.size()) {
    Refuse(Entry("row_ptr", row_ptr_.size() - 1, row_ptr_.back()) +
           ": must equal nnz = col.size() = " + std::to_string(col_.size()));
  }
  for (std::size_t s = 0; s < static_cast<std::size_t>(size); ++s) CheckRow(static_cast<int>(s));
}

void SparseRows::CheckRow(int s) const {
  const auto row = [s] { return " (row " + std::to_string(s) + ")"; };  // built only on failure
  for (int k = row_ptr_[s]; k < row_ptr_[s + 1]; ++k) {
    const std::size_t e = static_cast<std::size_t>(k);
    if (col_[e] < 0 || col_[e] >= size_) {
      Refuse(Entry("col", e, col_[e]) + row() + " is outside [0, " + std::to_string(size_) + ")");
    }
    if (k > row_ptr_[s] && col_[e] <= col_[e - 1]) {
      Refuse(Entry("col", e, col_[e]) + " after " + Entry("col", e - 1, col_[e - 1]) + row() +
             ": columns must be strictly increasing within a row");
    }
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
    throw std::invalid_argument("SparseMdp: R must be S x A = " + std::to_string(S) + " x " +
                                std::to_string(Actions()));
  }
  for (const auto& p : P) {
    if (p.Size() != S) throw std::invalid_argument("SparseMdp: every P[a] must be S x S");
  }
  held.Check(S, Actions());
  // Costly, so only in builds with the validator (CMake option MMRL_VALIDATE=ON).
  for (std::size_t a = 0; a < P.size(); ++a) MMRL_VALIDATE(RowsSumToOne(P[a], terminal, a));
}

namespace {

// A block holds about this many stored entries over all actions (about 3 MB of the model), so a
// small model with dense rows (a learned module: 1,156 states, ~1,090 entries per row) still gives
// each thread many blocks, and a large sparse one is not cut into tiny tasks. Rows per block stay in
// [16, 1024]. Block boundaries depend on the model only, never on the thread count.
constexpr long kEntriesPerBlock = 1L << 18;
constexpr int kMinRowsPerBlock = 16, kMaxRowsPerBlock = 1024;

// Row s of P times x, with four partial sums (entries k = 0, 1, 2, 3 mod 4 of the row), added as
// (s0 + s1) + (s2 + s3): one chain of dependent additions per entry bounds the loop at the adder's
// latency; four chains let it run at the memory's rate. The order is fixed, so the bits are too.
// Kept out of line so the compiler does not assume aliasing between the row walk and the
// caller's matrices (an inlined loop over small rows measured 40% slower).
__attribute__((noinline)) double RowDot(const int* rp, const int* col, const double* val, int s, const double* x) {
  double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
  int k = rp[s];
  const int end = rp[s + 1];
  for (; k + 4 <= end; k += 4) {
    s0 += val[k] * x[col[k]];
    s1 += val[k + 1] * x[col[k + 1]];
    s2 += val[k + 2] * x[col[k + 2]];
    s3 += val[k + 3] * x[col[k + 3]];
  }
  if (k < end) s0 += val[k] * x[col[k]];
  if (k + 1 < end) s1 += val[k + 1] * x[col[k + 1]];
  if (k + 2 < end) s2 += val[k + 2] * x[col[k + 2]];
  return (s0 + s1) + (s2 + s3);
}

}  // namespace

int SparseMdp::RowsPerBlock() const {
  const long per_row = States() > 0 ? std::max(1L, NonZeros() / States()) : 1;
  return static_cast<int>(
      std::clamp(kEntriesPerBlock / per_row, static_cast<long>(kMinRowsPerBlock), static_cast<long>(kMaxRowsPerBlock)));
}

int SparseMdp::SweepBlocks() const {
  const int rows = RowsPerBlock();
  return (States() + rows - 1) / rows;
}

std::pair<int, int> SparseMdp::BlockRows(int block) const {
  const int rows = RowsPerBlock(), begin = block * rows;
  return {begin, std::min(States(), begin + rows)};
}

double SparseMdp::SweepBlock(int block, double discount, const Eigen::VectorXd& V, Eigen::MatrixXd& Q,
                             Eigen::VectorXd& next) const {
  const auto [begin, end] = BlockRows(block);
  for (int a = 0; a < Actions(); ++a) {
    const SparseRows& p = P[static_cast<std::size_t>(a)];
    for (int s = begin; s < end; ++s) {
      Q(s, a) = terminal[static_cast<std::size_t>(s)]
                    ? 0.0
                    : R(s, a) + discount * RowDot(p.RowPtr(), p.Col(), p.Val(), s, V.data());
    }
  }
  held.Apply(begin, end, discount, V, terminal.data(), Q);
  return MaxOverActions(Q, V, next, begin, end);
}

Eigen::MatrixXd SparseMdp::StayProbabilities() const {
  Eigen::MatrixXd q = Eigen::MatrixXd::Zero(States(), Actions());
  for (int a = 0; a < Actions(); ++a) {
    const SparseRows& p = P[static_cast<std::size_t>(a)];
    for (int s = 0; s < States(); ++s) {
      for (int k = p.RowPtr()[s]; k < p.RowPtr()[s + 1]; ++k) {
        if (p.Col()[k] == s) q(s, a) = p.Val()[k];
      }
    }
  }
  return q;
}

RowBuilder::RowBuilder(int size, long reserve) : size_(size) {
  row_ptr_.reserve(static_cast<size_t>(size) + 1);
  col_.reserve(static_cast<size_t>(reserve));
  val_.reserve(static_cast<size_t>(reserve));
}

SparseRows RowBuilder::Finish() { return SparseRows(size_, std::move(row_ptr_), std::move(col_), std::move(val_)); }

}  // namespace mmrl::solver
