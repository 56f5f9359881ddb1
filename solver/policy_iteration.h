// Policy iteration (Howard) with exact policy evaluation by a sparse direct solve: for the current
// policy pi, V solves (I - gamma P_pi) V = R_pi, factorised by SuiteSparse's UMFPACK (LU; the
// matrix is unsymmetric, so CHOLMOD does not apply). Terminal rows are identity rows with
// right-hand side 0, so V = 0 there. Improvement takes the greedy action of one Bellman backup,
// keeping the current action on ties (so the policy sequence terminates). It needs a handful of
// improvements where value iteration needs hundreds of sweeps, at the price of one LU per
// improvement; which wins depends on the model, and the planner benchmark says.
#pragma once

#include "solver/factored_mdp.h"
#include "solver/sparse_mdp.h"
#include "solver/value_iteration.h"

namespace mmrl::solver {

/// Policy iteration on the explicit form. `config.max_iterations` caps the improvements; the
/// result's residual is the Bellman residual of the final V and its bound as ValueIteration's.
ValueIterationResult PolicyIteration(const SparseMdp& mdp, const ValueIterationConfig& config);
/// Policy iteration on the factored form: P_pi's rows are Kronecker products of factor rows.
ValueIterationResult PolicyIteration(const FactoredMdp& mdp, const ValueIterationConfig& config);

}  // namespace mmrl::solver
