// A deliberately plain dense value iteration, the reference the sparse solver is tested against.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "solver/value_iteration.h"

namespace mmrl::solver {

/// The same MDP with dense matrices: P[a] is S x S.
struct DenseMdp {
  std::vector<Eigen::MatrixXd> P;
  Eigen::MatrixXd R;
  std::vector<unsigned char> terminal;
};

/// Converts a SparseMdp to dense form.
DenseMdp ToDense(const SparseMdp& mdp);

/// Value iteration with dense products, same stopping rule as ValueIteration().
ValueIterationResult DenseValueIteration(const DenseMdp& mdp, const ValueIterationConfig& config);

}  // namespace mmrl::solver
