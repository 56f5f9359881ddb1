// An MDP whose transitions factor as a Kronecker product (eq. 1 of the paper): the state is a
// pair s = (b, o), flattened s = b * no + o, and for every action
//   P_a((b, o), (b', o')) = Pb_a(b, b') * Po_a(o, o').
// The backup never forms the joint matrix: with V held as an nb x no matrix,
//   Q_a = R_a + gamma * Pb_a V Po_a^T,
// which costs A (nnz(Pb) no + nnz(Po) nb) multiply-adds per sweep instead of A nnz(P) and holds
// O(A K^2) numbers instead of O(A K^4). Terminal states have V = 0 and Q = 0 (never updated), as
// in the explicit form; the factors themselves need not know about terminals.
//
// A third factor (the opponent model's context c, nc > 1 values: core/context.h; the heading
// sector is the first) joins the opponent's side: s = (b * nc + c) * no + o,
//   P_a((b, c, o), (b', c', o')) = Pb_a(b, b') * Pc_a(c, c') * Po_{a,c}(o, o'),
// the opponent's law depending on the context it is seen in. With V as nb x (nc no),
// T = Pb_a V, then per ball row T_b <- Pc_a T_b (nc x no), then per c U_c = T_c Po_{a,c}^T: still
// never the joint matrix, A nc (2 nb no^2 + nb no nc) multiply-adds per sweep (dense factors).
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <utility>
#include <vector>

#include "solver/held_actions.h"
#include "solver/sparse_mdp.h"

namespace mmrl::solver {

/// Row-major sparse factor (rows sum to 1).
using Factor = Eigen::SparseMatrix<double, Eigen::RowMajor>;
/// A factor's dense copy, row-major (the dense kernel's operand layout).
using DenseFactor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// A factored MDP: Pb[a] (nb x nb), Po[a * nc + h] (no x no), Pc[a] (nc x nc, only when nc > 1),
/// expected rewards, terminal mask.
struct FactoredMdp {
  int nb = 0, no = 0;                   ///< cells of the ball and opponent factors
  int nc = 1;                           ///< context values; 1: two factors (Pc empty)
  std::vector<Factor> Pb, Po, Pc;       ///< row-stochastic; Pb and Pc per action, Po per (action, context)
  Eigen::MatrixXd R;                    ///< S x A expected reward of taking a in s
  std::vector<unsigned char> terminal;  ///< S flags: 1 = absorbing, V = 0
  /// Dense copies of the factors (row-major; the opponent's transposed, PoT_dense[i] = Po[i]^T, the
  /// right operand of U = T Po^T), filled by Densify(): when the factors are mostly full (a
  /// Dirichlet prior makes the learned ones full), the register-blocked dense products
  /// (dense_kernel.h) beat the sparse walk's gathers. Empty: the sparse kernel runs.
  std::vector<DenseFactor> Pb_dense, PoT_dense, Pc_dense;
  /// Decisions at state changes (held_actions.h); inactive: the per-step MDP.
  HeldActions held;

  /// Fills the dense copies when at least `min_density` of the factors' entries are stored, and
  /// always with a context factor (its sweep is dense only).
  void Densify(double min_density = 0.5);

  /// The opponent factor of action a seen in context c.
  const Factor& OpponentFactor(int a, int c) const { return Po[static_cast<std::size_t>(a) * nc + c]; }
  int States() const { return nb * nc * no; }
  int Actions() const { return static_cast<int>(Pb.size()); }
  /// Entries of the factors over all actions.
  long NonZeros() const;
  /// Floating-point operations of one sweep as its kernel performs them (a multiply and an add
  /// are two): per stored entry of the factors on the sparse kernel, per entry of the dense copies
  /// on the dense one, plus R + gamma U per (state, action). What the planner benchmark divides by
  /// the machine's multiply-add rate to get the bound of a sweep.
  double FlopsPerSweep() const;
  /// Throws std::invalid_argument on inconsistent sizes; with MMRL_VALIDATION also checks that
  /// every factor row sums to 1.
  void Validate() const;
  /// S x A: P_a(s, s), the chance the state stays one step (the product of the factors' diagonals).
  Eigen::MatrixXd StayProbabilities() const;
  /// Blocks of ball cells (all their states) a sweep is split into.
  int SweepBlocks() const;
  /// One block of a synchronous sweep: for its states s, Q(s, a) = R(s, a) + gamma sum P V
  /// (0 at terminal states; held by `held` when active) and next(s) = max_a Q(s, a); returns
  /// max |next(s) - V(s)| over the block.
  double SweepBlock(int block, double discount, const Eigen::VectorXd& V, Eigen::MatrixXd& Q,
                    Eigen::VectorXd& next) const;
};

/// Appends the entries (s', p) of joint row s of action a (kron(Pb_a, Po_a), or with a context
/// factor Pb_a(b, b') Pc_a(c, c') Po_{a,c}(o, o')), columns increasing.
void KroneckerRow(const FactoredMdp& mdp, int a, int s, std::vector<std::pair<int, double>>& row);

/// The same model with every joint matrix written out (explicit form).
SparseMdp ToExplicit(const FactoredMdp& mdp);

}  // namespace mmrl::solver
