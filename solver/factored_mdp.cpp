#include "solver/factored_mdp.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "common/check.h"

namespace mmrl::solver {
namespace {

void CheckFactor(const Factor& f, int n, const char* name, int a) {
  if (f.rows() != n || f.cols() != n) {
    throw std::invalid_argument(std::string("FactoredMdp: ") + name + "[" + std::to_string(a) + "] must be " +
                                std::to_string(n) + " x " + std::to_string(n));
  }
  if constexpr (kMmrlValidation) {
    for (int r = 0; r < n; ++r) MMRL_VALIDATE(std::abs(f.row(r).sum() - 1.0) <= 1e-9);
  }
}

}  // namespace

long FactoredMdp::NonZeros() const {
  long n = 0;
  for (std::size_t a = 0; a < Pb.size(); ++a) n += Pb[a].nonZeros() + Po[a].nonZeros();
  return n;
}

void FactoredMdp::Validate() const {
  if (nb < 1 || no < 1) throw std::invalid_argument("FactoredMdp: nb and no must be >= 1");
  if (Pb.empty() || Po.size() != Pb.size()) {
    throw std::invalid_argument("FactoredMdp: one Pb and one Po per action, at least one action");
  }
  if (R.rows() != States() || R.cols() != Actions()) {
    throw std::invalid_argument("FactoredMdp: R must be S x A = " + std::to_string(States()) + " x " +
                                std::to_string(Actions()));
  }
  if (static_cast<int>(terminal.size()) != States()) throw std::invalid_argument("FactoredMdp: terminal must have S flags");
  for (int a = 0; a < Actions(); ++a) {
    CheckFactor(Pb[a], nb, "Pb", a);
    CheckFactor(Po[a], no, "Po", a);
  }
}

void Backup(const FactoredMdp& mdp, double discount, const Eigen::VectorXd& V, Eigen::MatrixXd& Q) {
  using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  const Eigen::Map<const RowMatrix> W(V.data(), mdp.nb, mdp.no);  // W(b, o) = V(b * no + o)
  RowMatrix T(mdp.nb, mdp.no), U(mdp.nb, mdp.no);
  for (int a = 0; a < mdp.Actions(); ++a) {
    T.noalias() = mdp.Pb[a] * W;                          // sum_b' Pb(b, b') V(b', o')
    U.noalias() = (mdp.Po[a] * T.transpose()).transpose();  // sum_o' Po(o, o') T(b, o')
    const double* u = U.data();
    for (int s = 0; s < mdp.States(); ++s) Q(s, a) = mdp.terminal[s] ? 0.0 : mdp.R(s, a) + discount * u[s];
  }
}

}  // namespace mmrl::solver
