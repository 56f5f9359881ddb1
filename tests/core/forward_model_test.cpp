#include "core/forward_model.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/rng.h"

namespace mmrl::core {
namespace {

const CellLayout kCells{2, 1};  // 2 seen cells + not seen + terminal = 4 cells

TEST(CategoricalModel, EstimatesFromCountsWithTheDirichletPrior) {
  TransitionCounts counts(kCells.Count(), 2);
  counts.Add(0, 1, 1, 6);
  counts.Add(0, 1, 0, 2);
  const CategoricalModel m(counts, kCells, /*prior=*/2.0);
  // (n + prior/K) / (N + prior) with K = 4, N = 8: (6 + 0.5) / 10 and (2 + 0.5) / 10, 0.5 / 10 unseen.
  EXPECT_DOUBLE_EQ(m.Prob(0, 1, 1), 0.65);
  EXPECT_DOUBLE_EQ(m.Prob(0, 1, 0), 0.25);
  EXPECT_DOUBLE_EQ(m.Prob(0, 1, 2), 0.05);
  EXPECT_DOUBLE_EQ(m.Prob(0, 1, 3), 0.05);
  // A row never experienced is uniform, and no probability is 0.
  EXPECT_DOUBLE_EQ(m.Prob(1, 0, 2), 0.25);
  // The terminal cell is absorbing.
  EXPECT_DOUBLE_EQ(m.Prob(kCells.Terminal(), 0, kCells.Terminal()), 1.0);
}

TEST(CategoricalModel, RowsSumToOne) {
  TransitionCounts counts(kCells.Count(), 3);
  Rng rng(5);
  for (int i = 0; i < 500; ++i) counts.Add(rng.Index(3), rng.Index(3), rng.Index(4));
  const CategoricalModel m(counts, kCells, 0.5);
  for (int x = 0; x < kCells.Count(); ++x) {
    for (int a = 0; a < 3; ++a) {
      double sum = 0;
      for (int x1 = 0; x1 < kCells.Count(); ++x1) {
        EXPECT_GT(m.Prob(x, a, x1) + (x == kCells.Terminal()), 0.0);
        sum += m.Prob(x, a, x1);
      }
      EXPECT_NEAR(sum, 1.0, 1e-12) << "row " << x << ", action " << a;
    }
  }
}

TEST(Experience, AssignsTransitionsToTheModuleOfTheBehaviour) {
  Experience e(kCells, 2, ModuleMap::OnePerBehaviour({"a", "b", "c"}));
  Observation from{0, 1, 2}, to{1, 0, 2};
  e.Add(from, 1, to);
  from.true_behaviour = 0;
  e.Add(from, 1, to);
  EXPECT_EQ(e.Opponent(2).At(1, 1, 0), 1u);
  EXPECT_EQ(e.Opponent(0).At(1, 1, 0), 1u);
  EXPECT_EQ(e.Opponent(1).Total(), 0u);
  EXPECT_EQ(e.Ball().At(0, 1, 1), 2u);  // shared by all modules
  EXPECT_EQ(e.PooledOpponent().At(1, 1, 0), 2u);
}

TEST(RewardModel, AveragesRewardsOnEnteringAStateAndBacksOffByEvent) {
  ModelConfig model;
  Experience e(kCells, 1, ModuleMap::OnePerBehaviour({"only"}));
  const int T = kCells.Terminal(), K = kCells.Count();
  e.Add({0, 0, 0, 0}, 0, {T, 1, 0, 0});  // caught
  e.Add({0, 0, 0, 0}, 0, {1, T, 0, 0});  // collided
  e.Add({0, 0, 0, 0}, 0, {1, 1, 0, 0});  // ordinary
  const RewardModel r(e, model);
  EXPECT_DOUBLE_EQ(r.Of(T * K + 1), model.reward_catch);
  EXPECT_DOUBLE_EQ(r.Of(1 * K + T), model.reward_collision);
  EXPECT_DOUBLE_EQ(r.Of(T * K + 0), model.reward_catch);      // unseen: the caught class
  EXPECT_DOUBLE_EQ(r.Of(0 * K + T), model.reward_collision);  // unseen: the collided class
  EXPECT_DOUBLE_EQ(r.Of(0), model.reward_step);
}

// Eq. 1: with ball and opponent moving independently, the product of the two factor models
// matches a joint estimate from the same data (up to sampling noise and the prior).
TEST(JointModel, FactorisationMatchesAJointEstimateOnIndependentData) {
  const CellLayout cells{3, 1};  // 5 cells
  const int K = cells.Count(), A = 2;
  const double pb[2][3] = {{0.7, 0.2, 0.1}, {0.1, 0.3, 0.6}};  // per action, next ball cell in {0,1,2}
  const double po[2][3] = {{0.5, 0.5, 0.0}, {0.2, 0.2, 0.6}};
  auto draw = [](Rng& rng, const double* p) {
    const double u = rng.Uniform();
    return u < p[0] ? 0 : (u < p[0] + p[1] ? 1 : 2);
  };
  Experience e(cells, A, ModuleMap::OnePerBehaviour({"only"}));
  std::vector<double> joint(static_cast<std::size_t>(A) * K * K, 0.0);
  Rng rng(2024);
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const int a = rng.Index(A);
    const int b1 = draw(rng, pb[a]), o1 = draw(rng, po[a]);
    e.Add({0, 0, 0, 0}, a, {b1, o1, 0, 0});
    joint[(static_cast<std::size_t>(a) * K + b1) * K + o1] += 1;
  }
  const CategoricalModel ball(e.Ball(), cells, 1e-6), opp(e.Opponent(0), cells, 1e-6);
  const solver::SparseMdp mdp = BuildJointMdp(ball, opp, RewardModel(e, ModelConfig{}), cells);
  for (int a = 0; a < A; ++a) {
    double row_total = 0;
    for (int s1 = 0; s1 < K * K; ++s1) row_total += joint[(static_cast<std::size_t>(a) * K) * K + s1];
    const auto& P = mdp.P[a];
    for (int k = P.RowPtr()[0]; k < P.RowPtr()[1]; ++k) {
      const int s1 = P.Col()[k];
      const double empirical = joint[(static_cast<std::size_t>(a) * K) * K + s1] / row_total;
      EXPECT_NEAR(P.Val()[k], empirical, 0.005) << "action " << a << " next state " << s1;
      const int b1 = s1 / K, o1 = s1 % K;
      const double truth = (b1 < 3 ? pb[a][b1] : 0.0) * (o1 < 3 ? po[a][o1] : 0.0);
      EXPECT_NEAR(P.Val()[k], truth, 0.005);
    }
  }
  // Terminal rows are absorbing self-loops.
  const int terminal_state = cells.Terminal() * K;
  EXPECT_TRUE(mdp.terminal[terminal_state]);
  EXPECT_EQ(mdp.P[0].RowPtr()[terminal_state + 1] - mdp.P[0].RowPtr()[terminal_state], 1);
}

}  // namespace
}  // namespace mmrl::core

namespace mmrl::core {
namespace {

// Defect 15: rewards are applied when fitting, so new reward values need no new exploration.
TEST(RewardModel, RewardValuesApplyAtFittingTime) {
  Experience e(kCells, 1, ModuleMap::OnePerBehaviour({"only"}));
  const int T = kCells.Terminal(), K = kCells.Count();
  e.Add({0, 0, 0, 0}, 0, {T, 1, 0, 0});  // caught
  e.Add({0, 0, 0, 0}, 0, {1, 1, 0, 0});  // ordinary; no collision ever seen
  ModelConfig a, b;
  b.reward_catch = 5.0;
  b.reward_step = -0.01;
  const RewardModel ra(e, a), rb(e, b);
  EXPECT_DOUBLE_EQ(ra.Of(T * K + 1), 1.0);
  EXPECT_DOUBLE_EQ(rb.Of(T * K + 1), 5.0);
  EXPECT_DOUBLE_EQ(rb.Of(T * K + 0), 5.0);  // not entered itself: its class's reward
  EXPECT_DOUBLE_EQ(rb.Of(0), -0.01);
  EXPECT_DOUBLE_EQ(rb.Of(1 * K + T), 0.0);  // no collision was ever experienced: no evidence
  EXPECT_EQ(e.Entered(T * K + 1), 1u);
}

TEST(ModuleMap, MapsBehavioursToModulesAndRefusesBadMaps) {
  const ModuleMap paper = ModuleMap::OnePerBehaviour({"stop", "left", "right"});
  EXPECT_EQ(paper.Modules(), 3);
  EXPECT_EQ(paper.ModuleOf(2), 2);
  const ModuleMap merged({"still", "moving"}, {0, 1, 1});
  EXPECT_EQ(merged.ModuleOf(1), 1);
  EXPECT_EQ(merged.ModuleOf(2), 1);
  EXPECT_THROW(ModuleMap({"a"}, {0, 1}), std::invalid_argument);       // module index out of range
  EXPECT_THROW(ModuleMap({"a", "b"}, {0, 0}), std::invalid_argument);  // module b learns nothing
  EXPECT_THROW(ModuleMap({}, {}), std::invalid_argument);
}

TEST(Experience, StoresOpponentCountsUnderTheMappedModule) {
  Experience e(kCells, 2, ModuleMap({"still", "moving"}, {0, 1, 1}));
  e.Add({0, 1, 2, 0.0}, 1, {1, 0, 2, 0.0});  // behaviour 2 -> module 1
  e.Add({0, 1, 1, 0.0}, 1, {1, 0, 1, 0.0});  // behaviour 1 -> module 1
  EXPECT_EQ(e.Opponent(1).At(1, 1, 0), 2u);
  EXPECT_EQ(e.Opponent(0).Total(), 0u);
}

}  // namespace
}  // namespace mmrl::core

#include "solver/value_iteration.h"
#include "tests/support/models.h"

namespace mmrl::core {
namespace {

// The factored form of a learned module plans exactly what the explicit joint form plans.
TEST(JointModel, FactoredAndExplicitFormsPlanTheSame) {
  const CellLayout cells{3, 2};  // 8 cells, 64 joint states
  const int A = 4;
  Experience e(cells, A, ModuleMap::OnePerBehaviour({"only"}));
  Rng rng(77);
  const int K = cells.Count();
  for (int i = 0; i < 3000; ++i) {
    const int b = rng.Index(K - 1), o = rng.Index(K - 1), a = rng.Index(A);
    const int b1 = rng.Uniform() < 0.05 ? cells.Terminal() : rng.Index(K - 1);
    const int o1 = rng.Uniform() < 0.05 ? cells.Terminal() : rng.Index(K - 1);
    e.Add({b, o, 0, 0}, a, {b1, o1, 0, 0});
  }
  const ModelConfig model;
  const CategoricalModel ball(e.Ball(), cells, model.prior), opp(e.Opponent(0), cells, model.prior);
  const RewardModel reward(e, model);
  const auto factored = BuildFactoredMdp(ball, opp, reward, cells);
  const auto joint = BuildJointMdp(ball, opp, reward, cells);
  test::ExpectPlansAsTheJointReference(factored, joint);
}

}  // namespace
// A results store keeps explored experience as bytes: they must come back count for count, and
// bytes of another shape must be refused.
TEST(Experience, SerialisesAndRefusesAnotherShape) {
  const CellLayout cells{3, 1};
  const ModuleMap map = ModuleMap::OnePerBehaviour({"stop", "left"});
  Experience e(cells, 2, map);
  e.Add({0, 1, 0, 0.0}, 1, {2, 3, 0, 0.0});
  e.Add({4, 1, 1, 0.0}, 0, {4, 4, 1, 0.0});
  e.Add({4, 1, 1, 0.0}, 0, {4, 4, 1, 0.0});
  const std::string bytes = e.Serialize();
  const Experience back = Experience::Deserialize(bytes, cells, 2, map);
  EXPECT_EQ(back.Serialize(), bytes);
  EXPECT_EQ(back.Transitions(), 3u);
  EXPECT_EQ(back.Opponent(1).At(1, 0, 4), 2u);
  EXPECT_EQ(back.Entered(JointState(4, 4, cells.Count())), 2u);
  EXPECT_THROW(Experience::Deserialize(bytes, CellLayout{4, 1}, 2, map), std::invalid_argument);
  EXPECT_THROW(Experience::Deserialize(bytes.substr(0, bytes.size() - 1), cells, 2, map), std::invalid_argument);
  EXPECT_THROW(Experience::Deserialize("not experience", cells, 2, map), std::invalid_argument);
}

}  // namespace mmrl::core
