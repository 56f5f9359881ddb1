#include "core/forward_model.h"

#include <stdexcept>

namespace mmrl::core {

CategoricalModel::CategoricalModel(const TransitionCounts& counts, const CellLayout& cells, double prior)
    : cells_(cells.Count()), actions_(counts.Actions()), p_(static_cast<std::size_t>(cells_) * actions_ * cells_) {
  if (counts.Cells() != cells_) throw std::invalid_argument("CategoricalModel: counts do not match the cell layout");
  if (!(prior > 0.0)) throw std::invalid_argument("CategoricalModel: prior must be > 0");
  const double share = prior / cells_;
  for (int x = 0; x < cells_; ++x) {
    for (int a = 0; a < actions_; ++a) {
      double* row = &p_[Index(x, a, 0)];
      if (x == cells.Terminal()) {  // absorbing, whatever was (not) observed
        for (int x1 = 0; x1 < cells_; ++x1) row[x1] = x1 == x ? 1.0 : 0.0;
        continue;
      }
      const double total = static_cast<double>(counts.RowTotal(x, a)) + prior;
      for (int x1 = 0; x1 < cells_; ++x1) row[x1] = (counts.At(x, a, x1) + share) / total;
    }
  }
}

RewardModel::RewardModel(const Experience& e, const ModelConfig& model) {
  model.Validate();
  const CellLayout& cells = e.Cells();
  const int K = cells.Count();
  auto event_class = [&](int s1) {
    const int b = s1 / K, o = s1 % K;
    return o == cells.Terminal() ? 2 : (b == cells.Terminal() ? 1 : 0);  // collision wins, as in a trial
  };
  const double reward[3] = {model.reward_step, model.reward_catch, model.reward_collision};
  bool seen[3] = {false, false, false};
  for (int s1 = 0; s1 < K * K; ++s1) seen[event_class(s1)] = seen[event_class(s1)] || e.Entered(s1) > 0;
  r_.resize(static_cast<std::size_t>(K) * static_cast<std::size_t>(K));
  for (int s1 = 0; s1 < K * K; ++s1) {
    const int c = event_class(s1);
    r_[static_cast<std::size_t>(s1)] = seen[c] ? reward[c] : 0.0;
  }
}

namespace {

solver::Factor FactorOf(const CategoricalModel& m, int a) {
  const int K = m.Cells();
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(static_cast<std::size_t>(K) * static_cast<std::size_t>(K));
  for (int x = 0; x < K; ++x) {
    const double* row = m.Row(x, a);
    for (int x1 = 0; x1 < K; ++x1) {
      if (row[x1] != 0.0) entries.emplace_back(x, x1, row[x1]);
    }
  }
  solver::Factor f(K, K);
  f.setFromTriplets(entries.begin(), entries.end());
  return f;
}

}  // namespace

solver::FactoredMdp BuildFactoredMdp(const CategoricalModel& ball, const CategoricalModel& opponent,
                                     const RewardModel& reward, const CellLayout& cells) {
  const int K = cells.Count();
  const int S = K * K;
  const int A = ball.Actions();
  if (opponent.Actions() != A || ball.Cells() != K || opponent.Cells() != K || reward.States() != S) {
    throw std::invalid_argument("BuildFactoredMdp: models do not share one cell layout and action set");
  }
  using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  RowMatrix r(K, K);  // r(b', o') = reward of entering (b', o')
  for (int s1 = 0; s1 < S; ++s1) r(s1 / K, s1 % K) = reward.Of(s1);
  solver::FactoredMdp mdp;
  mdp.nb = mdp.no = K;
  mdp.R = Eigen::MatrixXd::Zero(S, A);
  mdp.terminal.assign(static_cast<std::size_t>(S), 0);
  for (int s = 0; s < S; ++s) mdp.terminal[s] = (s / K == cells.Terminal() || s % K == cells.Terminal()) ? 1 : 0;
  for (int a = 0; a < A; ++a) {
    mdp.Pb.push_back(FactorOf(ball, a));
    mdp.Po.push_back(FactorOf(opponent, a));
    const RowMatrix expected = (mdp.Pb[a] * r) * RowMatrix(mdp.Po[a]).transpose();  // sum p(s'|s,a) r(s')
    for (int s = 0; s < S; ++s) mdp.R(s, a) = mdp.terminal[s] ? 0.0 : expected(s / K, s % K);
  }
  mdp.Densify();  // the prior fills every factor entry
  return mdp;
}

solver::SparseMdp BuildJointMdp(const CategoricalModel& ball, const CategoricalModel& opponent, const RewardModel& reward,
                                const CellLayout& cells) {
  const int K = cells.Count();
  const int S = K * K;
  const int A = ball.Actions();
  if (opponent.Actions() != A || ball.Cells() != K || opponent.Cells() != K || reward.States() != S) {
    throw std::invalid_argument("BuildJointMdp: models do not share one cell layout and action set");
  }
  solver::SparseMdp mdp;
  mdp.R = Eigen::MatrixXd::Zero(S, A);
  mdp.terminal.assign(S, 0);
  for (int s = 0; s < S; ++s) mdp.terminal[s] = (s / K == cells.Terminal() || s % K == cells.Terminal()) ? 1 : 0;
  for (int a = 0; a < A; ++a) {
    solver::RowBuilder rows(S, static_cast<long>(S) * K);
    for (int s = 0; s < S; ++s) {
      if (mdp.terminal[s]) {
        rows.Add(s, 1.0);  // absorbing self-loop; never backed up
        rows.NextRow();
        continue;
      }
      const double* pb = ball.Row(s / K, a);
      const double* po = opponent.Row(s % K, a);
      double r = 0.0;
      for (int b1 = 0; b1 < K; ++b1) {
        for (int o1 = 0; o1 < K; ++o1) {
          const double p = pb[b1] * po[o1];  // eq. 1
          if (p == 0.0) continue;
          const int s1 = b1 * K + o1;
          rows.Add(s1, p);
          r += p * reward.Of(s1);
        }
      }
      mdp.R(s, a) = r;
      rows.NextRow();
    }
    mdp.P.push_back(rows.Finish());
  }
  return mdp;
}

}  // namespace mmrl::core
