#include "core/forward_model.h"

#include <stdexcept>
#include <string>

namespace mmrl::core {

namespace {

const TransitionCounts& CheckedCounts(const TransitionCounts& counts, const CellLayout& cells) {
  if (counts.Cells() != cells.Count() ||
      (counts.Contexts() != cells.Count() && counts.Contexts() != cells.Contexts())) {
    throw std::invalid_argument("CategoricalModel: counts do not match the cell layout");
  }
  return counts;
}

}  // namespace

CategoricalModel::CategoricalModel(const TransitionCounts& counts, const CellLayout& cells, double prior)
    : CategoricalModel(CheckedCounts(counts, cells), prior, cells.Terminal()) {}

CategoricalModel::CategoricalModel(const TransitionCounts& counts, double prior)
    : CategoricalModel(counts, prior, -1) {}

CategoricalModel::CategoricalModel(const TransitionCounts& counts, double prior, int terminal)
    : contexts_(counts.Contexts()),
      cells_(counts.Cells()),
      actions_(counts.Actions()),
      p_(static_cast<std::size_t>(contexts_) * actions_ * cells_) {
  if (!(prior > 0.0)) throw std::invalid_argument("CategoricalModel: prior must be > 0");
  const double share = prior / cells_;
  for (int x = 0; x < contexts_; ++x) {
    for (int a = 0; a < actions_; ++a) {
      double* row = &p_[Index(x, a, 0)];
      if (terminal >= 0 && x % cells_ == terminal) {  // absorbing, whatever was (not) observed
        for (int x1 = 0; x1 < cells_; ++x1) row[x1] = x1 == terminal ? 1.0 : 0.0;
        continue;
      }
      const double total = static_cast<double>(counts.RowTotal(x, a)) + prior;
      for (int x1 = 0; x1 < cells_; ++x1) row[x1] = (counts.At(x, a, x1) + share) / total;
    }
  }
}

ContextModel::ContextModel(const Experience& experience, double prior) {
  for (int f = 0; f < static_cast<int>(experience.Cells().ContextFactors().size()); ++f) {
    factors_.emplace_back(experience.Factor(f), prior);
    levels_ *= factors_.back().Cells();
  }
}

double ContextModel::Prob(int c, int a, int c1) const {
  double p = 1.0;  // the factors in order, the first the most significant digit, as Law() multiplies
  int rest = levels_;
  for (const CategoricalModel& m : factors_) {
    rest /= m.Cells();
    p *= m.Prob((c / rest) % m.Cells(), a, (c1 / rest) % m.Cells());
  }
  return p;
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

// The K x K factor of action a over the contexts [first, first + K) (one context value's; a
// context factor's own law with first = 0).
solver::Factor FactorOf(const CategoricalModel& m, int a, int first = 0) {
  const int K = m.Cells();
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(static_cast<std::size_t>(K) * static_cast<std::size_t>(K));
  for (int x = 0; x < K; ++x) {
    const double* row = m.Row(first + x, a);
    for (int x1 = 0; x1 < K; ++x1) {
      if (row[x1] != 0.0) entries.emplace_back(x, x1, row[x1]);
    }
  }
  solver::Factor f(K, K);
  f.setFromTriplets(entries.begin(), entries.end());
  return f;
}

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

solver::FactoredMdp BuildContextMdp(const CategoricalModel& ball, const CategoricalModel& opponent,
                                    const RewardModel& reward, const CellLayout& cells, const ContextModel& context) {
  const int K = cells.Count(), C = cells.ContextLevels(), A = ball.Actions(), S = cells.States();
  RowMatrix r(K, K);  // r(b', o') = reward of entering (b', o'), whatever the context
  for (int s1 = 0; s1 < K * K; ++s1) r(s1 / K, s1 % K) = reward.Of(s1);
  solver::FactoredMdp mdp;
  mdp.nb = mdp.no = K;
  mdp.nc = C;
  mdp.R = Eigen::MatrixXd::Zero(S, A);
  mdp.terminal.assign(static_cast<std::size_t>(S), 0);
  for (int s = 0; s < S; ++s) mdp.terminal[static_cast<std::size_t>(s)] = cells.IsTerminalState(s) ? 1 : 0;
  for (int a = 0; a < A; ++a) {
    mdp.Pb.push_back(FactorOf(ball, a));
    mdp.Pc.push_back(context.Law(a));
    const RowMatrix pr = mdp.Pb.back() * r;  // sum over b'
    for (int c = 0; c < C; ++c) {
      mdp.Po.push_back(FactorOf(opponent, a, cells.Context(c, 0)));
      const RowMatrix expected = pr * RowMatrix(mdp.Po.back()).transpose();  // the context's rows sum to 1
      for (int b = 0; b < K; ++b) {
        for (int o = 0; o < K; ++o) {
          const int s = cells.State(b, c, o);
          mdp.R(s, a) = mdp.terminal[static_cast<std::size_t>(s)] ? 0.0 : expected(b, o);
        }
      }
    }
  }
  mdp.Densify();
  return mdp;
}

// The explicit reference: every joint entry Pb(b'|b,a) Pc(c'|c,a) Po(o'|o,c,a) written out.
solver::SparseMdp BuildContextJointMdp(const CategoricalModel& ball, const CategoricalModel& opponent,
                                       const RewardModel& reward, const CellLayout& cells,
                                       const ContextModel& context) {
  const int K = cells.Count(), C = cells.ContextLevels(), A = ball.Actions(), S = cells.States();
  solver::SparseMdp mdp;
  mdp.R = Eigen::MatrixXd::Zero(S, A);
  mdp.terminal.assign(static_cast<std::size_t>(S), 0);
  for (int s = 0; s < S; ++s) mdp.terminal[static_cast<std::size_t>(s)] = cells.IsTerminalState(s) ? 1 : 0;
  for (int a = 0; a < A; ++a) {
    solver::RowBuilder rows(S, static_cast<long>(S) * K * K * C);
    for (int s = 0; s < S; ++s) {
      if (mdp.terminal[static_cast<std::size_t>(s)]) {
        rows.Add(s, 1.0);
        rows.NextRow();
        continue;
      }
      const int b = s / cells.Contexts(), x = s % cells.Contexts(), c = x / K;
      double r = 0.0;
      for (int b1 = 0; b1 < K; ++b1) {
        for (int c1 = 0; c1 < C; ++c1) {
          for (int o1 = 0; o1 < K; ++o1) {
            const double p = ball.Prob(b, a, b1) * context.Prob(c, a, c1) * opponent.Prob(x, a, o1);
            if (p == 0.0) continue;
            rows.Add(cells.State(b1, c1, o1), p);
            r += p * reward.Of(b1 * K + o1);
          }
        }
      }
      mdp.R(s, a) = r;
      rows.NextRow();
    }
    mdp.P.push_back(rows.Finish());
  }
  return mdp;
}

void CheckModels(const char* who, const CategoricalModel& ball, const CategoricalModel& opponent,
                 const RewardModel& reward, const CellLayout& cells, const ContextModel* context) {
  const int K = cells.Count(), A = ball.Actions();
  const bool factored = !cells.ContextFactors().empty();
  bool context_fits = !factored || (context && context->Factors() == static_cast<int>(cells.ContextFactors().size()));
  for (int f = 0; context_fits && factored && f < context->Factors(); ++f) {
    const CategoricalModel& m = context->Factor(f);
    const int levels = cells.ContextFactors()[static_cast<std::size_t>(f)].levels;
    context_fits = m.Actions() == A && m.Cells() == levels && m.Contexts() == levels;
  }
  if (opponent.Actions() != A || ball.Cells() != K || ball.Contexts() != K || opponent.Cells() != K ||
      opponent.Contexts() != cells.Contexts() || reward.States() != K * K || !context_fits) {
    throw std::invalid_argument(std::string(who) + ": models do not share one cell layout and action set" +
                                (factored && !context ? " (context factors need the context model)" : ""));
  }
}

}  // namespace

solver::Factor ContextModel::Law(int a) const {
  if (factors_.empty()) throw std::invalid_argument("ContextModel::Law: no context factors");
  if (factors_.size() == 1) return FactorOf(factors_[0], a);
  RowMatrix law = RowMatrix::Ones(1, 1);
  for (const CategoricalModel& m : factors_) {  // kron(law, P_f,a): the new factor the least significant
    const int n = static_cast<int>(law.rows()), L = m.Cells();
    RowMatrix next(n * L, n * L);
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        for (int l = 0; l < L; ++l) {
          for (int l1 = 0; l1 < L; ++l1) next(i * L + l, j * L + l1) = law(i, j) * m.Prob(l, a, l1);
        }
      }
    }
    law = std::move(next);
  }
  solver::Factor f = law.sparseView(0.0, 0.0);  // keeps every non-zero entry
  f.makeCompressed();
  return f;
}

solver::FactoredMdp BuildFactoredMdp(const CategoricalModel& ball, const CategoricalModel& opponent,
                                     const RewardModel& reward, const CellLayout& cells, const ContextModel* context) {
  CheckModels("BuildFactoredMdp", ball, opponent, reward, cells, context);
  if (!cells.ContextFactors().empty()) return BuildContextMdp(ball, opponent, reward, cells, *context);
  const int K = cells.Count();
  const int S = K * K;
  const int A = ball.Actions();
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

solver::SparseMdp BuildJointMdp(const CategoricalModel& ball, const CategoricalModel& opponent,
                                const RewardModel& reward, const CellLayout& cells, const ContextModel* context) {
  CheckModels("BuildJointMdp", ball, opponent, reward, cells, context);
  if (!cells.ContextFactors().empty()) return BuildContextJointMdp(ball, opponent, reward, cells, *context);
  const int K = cells.Count();
  const int S = K * K;
  const int A = ball.Actions();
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
