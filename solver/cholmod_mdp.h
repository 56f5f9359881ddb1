// The explicit form swept by SuiteSparse's own product, cholmod_sdmult (y = P x through the
// no-copy view of cholmod_view.h), instead of our CSR loop: a model form for the planner
// benchmark, so the faster of the two is chosen on measurements, not belief. One block (CHOLMOD
// multiplies a whole matrix at a time, on one thread).
#pragma once

#include <memory>

#include "solver/sparse_mdp.h"

namespace mmrl::solver {

/// A SparseMdp (borrowed; must outlive this) swept with cholmod_sdmult.
class CholmodMdp {
 public:
  explicit CholmodMdp(const SparseMdp& mdp);
  ~CholmodMdp();
  CholmodMdp(const CholmodMdp&) = delete;
  CholmodMdp& operator=(const CholmodMdp&) = delete;

  int States() const { return mdp_.States(); }
  int Actions() const { return mdp_.Actions(); }
  long NonZeros() const { return mdp_.NonZeros(); }
  void Validate() const { mdp_.Validate(); }
  int SweepBlocks() const { return 1; }
  /// The whole sweep (block 0), as SparseMdp::SweepBlock computes it.
  double SweepBlock(int block, double discount, const Eigen::VectorXd& V, Eigen::MatrixXd& Q,
                    Eigen::VectorXd& next) const;

 private:
  struct State;
  const SparseMdp& mdp_;
  std::unique_ptr<State> state_;
};

}  // namespace mmrl::solver
