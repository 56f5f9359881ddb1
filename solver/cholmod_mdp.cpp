#include "solver/cholmod_mdp.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "solver/cholmod_view.h"
#include "solver/sweep_max.h"

namespace mmrl::solver {

struct CholmodMdp::State {
  cholmod_common common{};
  std::vector<cholmod_sparse> views;
};

CholmodMdp::CholmodMdp(const SparseMdp& mdp) : mdp_(mdp), state_(std::make_unique<State>()) {
  if (mdp.held.Active())
    throw std::invalid_argument("CholmodMdp: held actions (decisions at state changes) are not supported");
  cholmod_start(&state_->common);
  for (const auto& p : mdp.P) state_->views.push_back(CholmodView(p));
}

CholmodMdp::~CholmodMdp() { cholmod_finish(&state_->common); }

double CholmodMdp::SweepBlock(int, double discount, const Eigen::VectorXd& V, Eigen::MatrixXd& Q,
                              Eigen::VectorXd& next) const {
  const int S = States();
  Eigen::VectorXd pv(S);
  cholmod_dense x{}, y{};
  x.nrow = y.nrow = static_cast<std::size_t>(S);
  x.ncol = y.ncol = 1;
  x.nzmax = y.nzmax = static_cast<std::size_t>(S);
  x.d = y.d = static_cast<std::size_t>(S);
  x.x = const_cast<double*>(V.data());
  y.x = pv.data();
  x.xtype = y.xtype = CHOLMOD_REAL;
  x.dtype = y.dtype = CHOLMOD_DOUBLE;
  double alpha[2] = {1.0, 0.0}, beta[2] = {0.0, 0.0};
  for (int a = 0; a < Actions(); ++a) {
    // The view holds P^T by columns; transpose = 1 multiplies by (P^T)^T = P.
    if (!cholmod_sdmult(&state_->views[static_cast<std::size_t>(a)], 1, alpha, beta, &x, &y, &state_->common)) {
      throw std::runtime_error("cholmod_sdmult failed");
    }
    for (int s = 0; s < S; ++s)
      Q(s, a) = mdp_.terminal[static_cast<std::size_t>(s)] ? 0.0 : mdp_.R(s, a) + discount * pv[s];
  }
  return MaxOverActions(Q, V, next, 0, S);
}

}  // namespace mmrl::solver
