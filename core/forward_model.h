// Forward models estimated from experience counts (section 3.1): a categorical next-cell
// distribution per (cell, action) with a Dirichlet prior, and the shared reward model. The joint
// transition model of a module is eq. 1, P(s'|s,a) = P_ball(b'|b,a) * P_opp(o'|o,a); it is never
// estimated jointly.
#pragma once

#include <vector>

#include "core/cells.h"
#include "core/experience.h"
#include "core/learning_config.h"
#include "solver/factored_mdp.h"
#include "solver/sparse_mdp.h"

namespace mmrl::core {

/// P(x' | x, a) for one object, dense; x is a context (a cell, or for the opponent with context
/// factors a CellLayout::Context), x' a cell. The terminal cell is absorbing.
class CategoricalModel {
 public:
  /// Posterior mean under a symmetric Dirichlet: (n(x,a,x') + prior/K) / (n(x,a) + prior). The
  /// counts' cells are the layout's cells, their contexts its cells or its opponent contexts.
  CategoricalModel(const TransitionCounts& counts, const CellLayout& cells, double prior);
  /// The same estimate for a factor without a terminal cell (a context factor's levels).
  CategoricalModel(const TransitionCounts& counts, double prior);
  double Prob(int x, int a, int x1) const { return p_[Index(x, a, x1)]; }
  /// The K probabilities of row (x, a).
  const double* Row(int x, int a) const { return &p_[Index(x, a, 0)]; }
  int Cells() const { return cells_; }
  int Contexts() const { return contexts_; }
  int Actions() const { return actions_; }

 private:
  CategoricalModel(const TransitionCounts& counts, double prior, int terminal);
  std::size_t Index(int x, int a, int x1) const { return (static_cast<std::size_t>(x) * actions_ + a) * cells_ + x1; }
  int contexts_, cells_, actions_;
  std::vector<double> p_;
};

/// The law of the opponent model's context (core/context.h): one categorical model per context
/// factor of the layout, each from the counts every module shares, and P(c' | c, a) their product.
class ContextModel {
 public:
  /// The models of `experience`'s context factors under a Dirichlet `prior` (none without factors).
  ContextModel(const Experience& experience, double prior);
  int Factors() const { return static_cast<int>(factors_.size()); }
  const CategoricalModel& Factor(int f) const { return factors_[static_cast<std::size_t>(f)]; }
  /// Values of the context (the product of the factors' levels).
  int Levels() const { return levels_; }
  /// Pc_a: the Levels() x Levels() law of action a, the Kronecker product of the factors' laws in
  /// order (a single factor's own law, entry for entry). Needs at least one factor.
  solver::Factor Law(int a) const;
  /// P(c' | c, a), the product over factors.
  double Prob(int c, int a, int c1) const;

 private:
  std::vector<CategoricalModel> factors_;
  int levels_ = 1;
};

/// Expected reward of entering joint state s'. In this task the reward depends only on the event
/// of the state entered (ball caught, opponent touched, or neither), so the model applies the
/// configured reward of that event to every state of its class, at fitting time. A class never
/// entered during exploration has no evidence for its reward and gets 0 (the planner then has
/// nothing to aim at or avoid there, as the paper's learner would not).
class RewardModel {
 public:
  RewardModel(const Experience& experience, const ModelConfig& model);
  double Of(int s1) const { return r_[s1]; }
  int States() const { return static_cast<int>(r_.size()); }

 private:
  std::vector<double> r_;
};

/// The MDP of one module in factored form: eq. 1 is exactly a Kronecker product of the ball and
/// opponent models, and a reward on the state entered factors the same way,
/// R_a = Pb_a r Po_a^T. States (b, o) with b caught or o collided are terminal. The default model
/// form of the learned modules: O(A K^2) memory, O(A K^3) work per sweep. With context factors
/// (cells.ContextFactors(), the heading sector first) `context` is their shared law P(c'|c,a), the
/// opponent model P(o'|o,c,a), and the MDP has three factors (solver/factored_mdp.h); the reward
/// does not depend on the context.
solver::FactoredMdp BuildFactoredMdp(const CategoricalModel& ball, const CategoricalModel& opponent,
                                     const RewardModel& reward, const CellLayout& cells,
                                     const ContextModel* context = nullptr);

/// The joint MDP of one module (eq. 1 for P, the shared reward model for R), every joint matrix
/// held explicitly (O(A K^4), times C^2 with C context values): the reference form, and the one
/// for models that do not factor. States with the ball caught or the opponent collided are terminal.
solver::SparseMdp BuildJointMdp(const CategoricalModel& ball, const CategoricalModel& opponent,
                                const RewardModel& reward, const CellLayout& cells,
                                const ContextModel* context = nullptr);

}  // namespace mmrl::core
