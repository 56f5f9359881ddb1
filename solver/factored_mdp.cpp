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

namespace {

// T = Pb W: each row of T is a weighted sum of whole rows of W (contiguous, vectorisable).
// Then U(b, o) = sum_j Po(o, j) T(b, j): a short gather along row b of T. Out of line so the
// compiler sees no aliasing between the factor walk and the dense buffers.
__attribute__((noinline)) void KroneckerTimes(const Factor& pb, const Factor& po, const double* w, double* t, double* u,
                                              int nb, int no) {
  const int* pb_ptr = pb.outerIndexPtr();
  const int* pb_col = pb.innerIndexPtr();
  const double* pb_val = pb.valuePtr();
  for (int b = 0; b < nb; ++b) {
    double* tb = t + static_cast<std::ptrdiff_t>(b) * no;
    for (int o = 0; o < no; ++o) tb[o] = 0.0;
    for (int k = pb_ptr[b]; k < pb_ptr[b + 1]; ++k) {
      const double p = pb_val[k];
      const double* wk = w + static_cast<std::ptrdiff_t>(pb_col[k]) * no;
      for (int o = 0; o < no; ++o) tb[o] += p * wk[o];
    }
  }
  const int* po_ptr = po.outerIndexPtr();
  const int* po_col = po.innerIndexPtr();
  const double* po_val = po.valuePtr();
  for (int b = 0; b < nb; ++b) {
    const double* tb = t + static_cast<std::ptrdiff_t>(b) * no;
    double* ub = u + static_cast<std::ptrdiff_t>(b) * no;
    for (int o = 0; o < no; ++o) {
      double acc = 0.0;
      for (int k = po_ptr[o]; k < po_ptr[o + 1]; ++k) acc += po_val[k] * tb[po_col[k]];
      ub[o] = acc;
    }
  }
}

}  // namespace

void Backup(const FactoredMdp& mdp, double discount, const Eigen::VectorXd& V, Eigen::MatrixXd& Q) {
  // V(b * no + o) is W(b, o) in row-major order; T and U are nb x no row-major scratch.
  thread_local std::vector<double> t, u;
  t.resize(static_cast<std::size_t>(mdp.States()));
  u.resize(static_cast<std::size_t>(mdp.States()));
  for (int a = 0; a < mdp.Actions(); ++a) {
    if (!mdp.Pb[a].isCompressed() || !mdp.Po[a].isCompressed()) throw std::invalid_argument("FactoredMdp: factors must be compressed");
    KroneckerTimes(mdp.Pb[a], mdp.Po[a], V.data(), t.data(), u.data(), mdp.nb, mdp.no);
    double* q = Q.col(a).data();
    const double* r = mdp.R.col(a).data();
    for (int s = 0; s < mdp.States(); ++s) q[s] = mdp.terminal[s] ? 0.0 : r[s] + discount * u[s];
  }
}

}  // namespace mmrl::solver
