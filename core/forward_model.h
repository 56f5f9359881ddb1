// Forward models estimated from experience counts (section 3.1): a categorical next-cell
// distribution per (cell, action) with a Dirichlet prior, and the shared reward model. The joint
// transition model of a module is eq. 1, P(s'|s,a) = P_ball(b'|b,a) * P_opp(o'|o,a); it is never
// estimated jointly.
#pragma once

#include <vector>

#include "core/cells.h"
#include "core/experience.h"
#include "solver/sparse_mdp.h"

namespace mmrl::core {

/// P(x' | x, a) for one object, dense. The terminal cell is absorbing.
class CategoricalModel {
 public:
  /// Posterior mean under a symmetric Dirichlet: (n(x,a,x') + prior/K) / (n(x,a) + prior).
  CategoricalModel(const TransitionCounts& counts, const CellLayout& cells, double prior);
  double Prob(int x, int a, int x1) const { return p_[Index(x, a, x1)]; }
  /// The K probabilities of row (x, a).
  const double* Row(int x, int a) const { return &p_[Index(x, a, 0)]; }
  int Cells() const { return cells_; }
  int Actions() const { return actions_; }

 private:
  std::size_t Index(int x, int a, int x1) const { return (static_cast<std::size_t>(x) * actions_ + a) * cells_ + x1; }
  int cells_, actions_;
  std::vector<double> p_;
};

/// Expected reward of entering joint state s' (in this task the reward depends only on the state
/// entered: catching, colliding, or neither). A joint state never entered during exploration
/// backs off to the mean reward of its event class (caught / collided / ordinary), then to 0.
class RewardModel {
 public:
  explicit RewardModel(const Experience& experience);
  double Of(int s1) const { return r_[s1]; }
  int States() const { return static_cast<int>(r_.size()); }

 private:
  std::vector<double> r_;
};

/// The joint MDP of one module (eq. 1 for P, the shared reward model for R). States (b, o) with
/// b caught or o collided are terminal.
solver::SparseMdp BuildJointMdp(const CategoricalModel& ball, const CategoricalModel& opponent, const RewardModel& reward,
                                const CellLayout& cells);

}  // namespace mmrl::core
