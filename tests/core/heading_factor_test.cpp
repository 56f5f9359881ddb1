// The heading factor (camera.heading_sectors > 1): the state becomes (ball cell, heading sector,
// opponent cell), the opponent model P(o'|o,h,a), the heading model P(h'|h,a) shared. These tests
// check the three-factor planner against an explicit reference, that one heading sector is the
// two-factor model bit for bit, the experience's counts and bytes, and the mirror symmetry.
#include <gtest/gtest.h>

#include <string>

#include "core/action_set.h"
#include "core/agent.h"
#include "core/experience.h"
#include "core/forward_model.h"
#include "core/rng.h"
#include "solver/value_iteration.h"
#include "tests/support/models.h"

namespace mmrl::core {
namespace {

using test::ObservationAt;

Eigen::MatrixXd Dense(const solver::SparseRows& p) {
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(p.Size(), p.Size());
  for (int s = 0; s < p.Size(); ++s) {
    for (int k = p.RowPtr()[s]; k < p.RowPtr()[s + 1]; ++k) d(s, p.Col()[k]) = p.Val()[k];
  }
  return d;
}

// Random transitions whose opponent law depends on the heading: from heading h the opponent
// tends to move h cells on (so a model blind to h would average the laws).
Experience RandomHeadedExperience(const CellLayout& cells, int actions, const ModuleMap& map, int n,
                                  std::uint64_t seed) {
  Experience e(cells, actions, map);
  Rng rng(seed);
  const int K = cells.Count(), H = cells.ContextLevels();
  for (int i = 0; i < n; ++i) {
    const int b = rng.Index(K - 1), o = rng.Index(K - 1), h = rng.Index(H), a = rng.Index(actions);
    const int b1 = rng.Uniform() < 0.05 ? cells.Terminal() : rng.Index(K - 1);
    const int o1 =
        rng.Uniform() < 0.05 ? cells.Terminal() : (rng.Uniform() < 0.7 ? (o + h) % (K - 1) : rng.Index(K - 1));
    const int h1 = rng.Uniform() < 0.6 ? (h + a) % H : rng.Index(H);
    e.Add(ObservationAt(b, h, o, rng.Index(map.Behaviours())), a, ObservationAt(b1, h1, o1));
  }
  return e;
}

TEST(HeadingFactor, ThreeFactorSweepEqualsAnExplicitReference) {
  const CellLayout cells{2, 1, HeadingContext(3)};  // 4 cells, 3 heading sectors: 48 states
  const int A = 3;
  const Experience e = RandomHeadedExperience(cells, A, ModuleMap::OnePerBehaviour({"only"}), 4000, 91);
  const ModelConfig model;
  const CategoricalModel ball(e.Ball(), cells, model.prior), opp(e.Opponent(0), cells, model.prior);
  const ContextModel heading(e, model.prior);
  const RewardModel reward(e, model);
  const solver::FactoredMdp factored = BuildFactoredMdp(ball, opp, reward, cells, &heading);
  factored.Validate();
  ASSERT_EQ(factored.States(), cells.States());
  ASSERT_EQ(factored.nc, 3);
  // The opponent's law really differs between headings (else the test would not see a mix-up).
  EXPECT_GT((Eigen::MatrixXd(factored.OpponentFactor(0, 0)) - Eigen::MatrixXd(factored.OpponentFactor(0, 1)))
                .cwiseAbs()
                .maxCoeff(),
            0.2);
  const solver::SparseMdp joint = BuildJointMdp(ball, opp, reward, cells, &heading);  // the triple loop
  EXPECT_LT((factored.R - joint.R).cwiseAbs().maxCoeff(), 1e-14);
  const solver::SparseMdp kron = solver::ToExplicit(factored);
  for (int a = 0; a < A; ++a) {
    const Eigen::MatrixXd d = Dense(joint.P[a]) - Dense(kron.P[a]);
    for (int s = 0; s < cells.States(); ++s) {
      if (!cells.IsTerminalState(s)) {
        EXPECT_LT(d.row(s).cwiseAbs().maxCoeff(), 1e-15) << "action " << a << ", state " << s;
      }
    }
  }
  // One sweep from an arbitrary V, and the solved values.
  Eigen::VectorXd V = Eigen::VectorXd::LinSpaced(cells.States(), -1.0, 2.0);
  for (int s = 0; s < cells.States(); ++s) V(s) = cells.IsTerminalState(s) ? 0.0 : V(s);
  Eigen::MatrixXd Q(cells.States(), A);
  Eigen::VectorXd next(cells.States());
  for (int b = 0; b < factored.SweepBlocks(); ++b) factored.SweepBlock(b, 0.9, V, Q, next);
  for (int a = 0; a < A; ++a) {
    const Eigen::VectorXd ref = joint.R.col(a) + 0.9 * (Dense(joint.P[a]) * V);
    for (int s = 0; s < cells.States(); ++s) {
      if (!cells.IsTerminalState(s)) EXPECT_NEAR(Q(s, a), ref(s), 1e-12) << "action " << a << ", state " << s;
    }
  }
  test::ExpectPlansAsTheJointReference(factored, joint);
}

// Large enough for several sweep blocks (the first test's model is one block): 50 cells, 8
// headings, 20,000 states in blocks of 40 and 10 ball rows; every state's backup against its
// explicit row (KroneckerRow, a sparse walk independent of the dense block products).
TEST(HeadingFactor, EveryBlockOfALargeSweepMatchesItsExplicitRows) {
  const int K = 50, H = 8, A = 2;
  Rng rng(7);
  const auto stochastic = [&](int n) {
    Eigen::MatrixXd d(n, n);
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) d(i, j) = rng.Uniform() < 0.3 ? rng.Uniform() : 0.0;
      d(i, i) += 0.1;
      d.row(i) /= d.row(i).sum();
    }
    solver::Factor f = d.sparseView();
    f.makeCompressed();
    return f;
  };
  solver::FactoredMdp m;
  m.nb = m.no = K;
  m.nc = H;
  for (int a = 0; a < A; ++a) {
    m.Pb.push_back(stochastic(K));
    m.Pc.push_back(stochastic(H));
    for (int h = 0; h < H; ++h) m.Po.push_back(stochastic(K));
  }
  m.R = Eigen::MatrixXd::Random(m.States(), A);
  m.terminal.assign(static_cast<std::size_t>(m.States()), 0);
  for (int s = 0; s < m.States(); s += 97) m.terminal[static_cast<std::size_t>(s)] = 1;
  m.Densify();
  m.Validate();
  ASSERT_GE(m.SweepBlocks(), 2);
  const Eigen::VectorXd V = Eigen::VectorXd::Random(m.States());
  Eigen::MatrixXd Q(m.States(), A);
  Eigen::VectorXd next(m.States());
  for (int b = 0; b < m.SweepBlocks(); ++b) m.SweepBlock(b, 0.9, V, Q, next);
  std::vector<std::pair<int, double>> row;
  for (int s = 0; s < m.States(); ++s) {
    for (int a = 0; a < A; ++a) {
      row.clear();
      solver::KroneckerRow(m, a, s, row);
      double ev = 0.0;
      for (const auto& [c, p] : row) ev += p * V(c);
      const double expected = m.terminal[static_cast<std::size_t>(s)] ? 0.0 : m.R(s, a) + 0.9 * ev;
      ASSERT_NEAR(Q(s, a), expected, 1e-12) << "state " << s << " (block " << s / (40 * H * K) << "), action " << a;
    }
  }
}

// With one heading sector the heading model is ignored and the two-factor path runs (the paper's
// bits: guarded by Golden.SmallLearnedRunHashIsCommitted and the paper reference's trials.csv).
TEST(HeadingFactor, OneHeadingSectorTakesTheTwoFactorPath) {
  const CellLayout cells{3, 2};  // no context factor
  const int A = 4;
  const Experience e = RandomHeadedExperience(cells, A, ModuleMap::OnePerBehaviour({"only"}), 3000, 5);
  EXPECT_EQ(e.Serialize().substr(0, 8), "MMRLEXP1");  // the stores' bytes of before
  const ModelConfig model;
  const CategoricalModel ball(e.Ball(), cells, model.prior), opp(e.Opponent(0), cells, model.prior);
  const ContextModel heading(e, model.prior);
  const RewardModel reward(e, model);
  const auto with = BuildFactoredMdp(ball, opp, reward, cells, &heading);
  const auto without = BuildFactoredMdp(ball, opp, reward, cells);
  EXPECT_EQ(with.nc, 1);
  EXPECT_TRUE(with.Pc.empty());
  const solver::ValueIterationConfig config{0.95, 1e-12, 5000};
  EXPECT_TRUE(solver::ValueIteration(with, config).Q == solver::ValueIteration(without, config).Q);
}

TEST(HeadingFactor, ExperienceCountsHeadingsAndOpponentContextsAndKeepsThemInItsBytes) {
  const CellLayout cells{3, 1, HeadingContext(4)};  // 5 cells, 4 heading sectors
  const ModuleMap map = ModuleMap::OnePerBehaviour({"stop", "left"});
  Experience e(cells, 2, map);
  e.Add(ObservationAt(0, 3, 1, 1), 1, ObservationAt(2, 2, 3));
  e.Add(ObservationAt(0, 3, 1, 1), 1, ObservationAt(2, 2, 3));
  e.Add(ObservationAt(4, 0, 1, 0), 0, ObservationAt(4, 1, 4));
  EXPECT_EQ(e.Factor(0).At(3, 1, 2), 2u);
  EXPECT_EQ(e.Factor(0).At(0, 0, 1), 1u);
  EXPECT_EQ(e.Opponent(1).Contexts(), cells.Contexts());
  EXPECT_EQ(e.Opponent(1).At(cells.Context(3, 1), 1, 3), 2u);
  EXPECT_EQ(e.Opponent(1).At(cells.Context(0, 1), 1, 3), 0u);  // another heading's context
  EXPECT_EQ(e.Opponent(0).At(cells.Context(0, 1), 0, 4), 1u);
  EXPECT_EQ(e.PooledOpponent().At(cells.Context(3, 1), 1, 3), 2u);
  const std::string bytes = e.Serialize();
  EXPECT_EQ(bytes.substr(0, 8), "MMRLEXP2");
  const Experience back = Experience::Deserialize(bytes, cells, 2, map);
  EXPECT_EQ(back.Serialize(), bytes);
  EXPECT_EQ(back.Factor(0).At(3, 1, 2), 2u);
  // The bytes of the heading format that came before context lists, laid out by hand: the magic,
  // (cells, actions, modules, headings), then the ball's, the heading's and each module's counts,
  // then the entered pairs (uint64). Stores written then must read as they did.
  std::string expected = "MMRLEXP2";
  const auto put = [&expected](const auto& v) {
    expected.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(v[0]));
  };
  put(std::vector<std::uint32_t>{5, 2, 2, 4});
  put(e.Ball().Raw());
  put(e.Factor(0).Raw());
  put(e.Opponent(0).Raw());
  put(e.Opponent(1).Raw());
  std::vector<std::uint64_t> entered;
  for (int s1 = 0; s1 < 25; ++s1) entered.push_back(e.Entered(s1));
  put(entered);
  EXPECT_EQ(bytes, expected);
  EXPECT_THROW(Experience::Deserialize(bytes, CellLayout{3, 1, HeadingContext(2)}, 2, map), std::invalid_argument);
  EXPECT_THROW(Experience::Deserialize(bytes, CellLayout{3, 1}, 2, map), std::invalid_argument);
  const CategoricalModel opp(e.Opponent(1), cells, 1.0);
  EXPECT_GT(opp.Prob(cells.Context(3, 1), 1, 3), opp.Prob(cells.Context(0, 1), 1, 3));
  EXPECT_EQ(opp.Prob(cells.Context(2, cells.Terminal()), 0, cells.Terminal()), 1.0);  // absorbing from every heading
  EXPECT_EQ(StateOf(cells, ObservationAt(4, 2, 3)), (4 * 4 + 2) * 5 + 3);
}

TEST(HeadingFactor, MirrorMapsTheHeadingSectorAndIsAnInvolution) {
  const CellLayout cells{8, 2, HeadingContext(8)};
  EXPECT_EQ(cells.MirrorContext(0), 0);
  EXPECT_EQ(cells.MirrorContext(1), 7);
  EXPECT_EQ(cells.MirrorContext(4), 4);
  for (int s = 0; s < cells.States(); ++s) ASSERT_EQ(MirrorJointState(cells, MirrorJointState(cells, s)), s);
  EXPECT_EQ(MirrorJointState(cells, cells.State(cells.Cell(1, 0), 3, cells.Cell(2, 1))),
            cells.State(cells.Cell(7, 0), 5, cells.Cell(6, 1)));
}

// Mirrored experience (cells, heading, action mirrored; "left" <-> "right") plans mirrored values:
// Q_left(s, a) = Q_right(m(s), m(a)) through the three-factor planner.
TEST(HeadingFactor, MirroredExperiencePlansMirroredModules) {
  const CellLayout cells{4, 1, HeadingContext(4)};  // 6 cells, 4 heading sectors: 144 states
  const ActionSet actions({-1.0, 0.0, 1.0});
  const int A = actions.Size();
  const ModuleMap map = ModuleMap::OnePerBehaviour({"left", "right"});
  Experience e(cells, A, map);
  Rng rng(2026);
  const int K = cells.Count(), H = cells.ContextLevels();
  const auto mirror = [&](const Observation& o) {
    return ObservationAt(cells.MirrorCell(o.ball_cell), cells.MirrorContext(o.heading), cells.MirrorCell(o.opp_cell),
                         1 - o.true_behaviour);
  };
  for (int i = 0; i < 3000; ++i) {
    const int behaviour = rng.Index(2), a = rng.Index(A);
    const Observation from = ObservationAt(rng.Index(K - 1), rng.Index(H), rng.Index(K - 1), behaviour);
    const int drift = behaviour == 0 ? 1 : -1;  // "left" turns sectors one way, "right" the other
    const int opp1 = rng.Uniform() < 0.1
                         ? cells.Terminal()
                         : cells.Cell((from.opp_cell % 4 + (rng.Uniform() < 0.6 ? drift : 0) + 4) % 4, 0);
    const Observation to =
        ObservationAt(rng.Uniform() < 0.1 ? cells.Terminal() : rng.Index(K - 1), (from.heading + a) % H, opp1);
    e.Add(from, a, to);
    e.Add(mirror(from), actions.Mirror(a), mirror(to));
  }
  const ModelConfig model;
  const CategoricalModel ball(e.Ball(), cells, model.prior);
  const ContextModel heading(e, model.prior);
  const RewardModel reward(e, model);
  const solver::ValueIterationConfig config{0.9, 1e-12, 5000};
  const auto q_left = solver::ValueIteration(
      BuildFactoredMdp(ball, CategoricalModel(e.Opponent(0), cells, model.prior), reward, cells, &heading), config);
  const auto q_right = solver::ValueIteration(
      BuildFactoredMdp(ball, CategoricalModel(e.Opponent(1), cells, model.prior), reward, cells, &heading), config);
  double worst = 0.0, spread = 0.0;
  for (int s = 0; s < cells.States(); ++s) {
    for (int a = 0; a < A; ++a) {
      worst = std::max(worst, std::abs(q_left.Q(s, a) - q_right.Q(MirrorJointState(cells, s), actions.Mirror(a))));
      spread = std::max(spread, std::abs(q_left.Q(s, a) - q_left.Q(MirrorJointState(cells, s), actions.Mirror(a))));
    }
  }
  EXPECT_LT(worst, 1e-9);
  EXPECT_GT(spread, 1e-3);  // the modules differ: the symmetry is between them, not within one
}

}  // namespace
}  // namespace mmrl::core
