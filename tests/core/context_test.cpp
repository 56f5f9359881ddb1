// The opponent model's context as a list of state factors (core/context.h): the registry's rows,
// the layout's mixed-radix value and mirror, the experience's per-factor counts and bytes, and a
// two-factor context planned without the joint matrix against an explicit reference. The second
// factor is a fixture of this file (the ball cell's parity), so the list's arithmetic is checked
// with more than the one registered factor.
#include <gtest/gtest.h>

#include <string>

#include "core/agent.h"
#include "core/context.h"
#include "core/experience.h"
#include "core/forward_model.h"
#include "core/rng.h"
#include "tests/support/models.h"

namespace mmrl::core {
namespace {

int ParityValue(const Observation& o, int levels) { return o.ball_cell % levels; }
int ParityMirror(int level, int /*levels*/) { return level; }
constexpr StateFactorRow kParity{.name = "parity", .doc = "test fixture", .value = ParityValue, .mirror = ParityMirror};

using test::ObservationAt;

// heading (3 sectors) then parity (2): context value c = h * 2 + (ball % 2).
CellLayout TwoFactors() { return CellLayout(2, 1, {{FindStateFactor("heading"), 3}, {&kParity, 2}}); }

TEST(StateFactors, EveryRegisteredRowReadsAndMirrorsWithinItsLevels) {
  ASSERT_FALSE(RegisteredStateFactors().empty());
  EXPECT_EQ(RegisteredStateFactors().front().first, "heading");  // the first, as before the list
  for (const auto& [name, doc] : RegisteredStateFactors()) {
    const StateFactorRow* row = FindStateFactor(name);
    ASSERT_NE(row, nullptr) << name;
    EXPECT_FALSE(doc.empty()) << name;
    for (int levels = 2; levels <= 12; ++levels) {
      for (int l = 0; l < levels; ++l) {
        const int m = row->mirror(l, levels);
        ASSERT_GE(m, 0) << name;
        ASSERT_LT(m, levels) << name;
        ASSERT_EQ(row->mirror(m, levels), l) << name << ": the mirror is an involution";
      }
    }
  }
  EXPECT_EQ(FindStateFactor("nope"), nullptr);
  EXPECT_NE(KnownStateFactorNames().find("heading"), std::string::npos);
}

TEST(StateFactors, TheHeadingFactorReadsTheObservedSectorAndMirrorsItsBearing) {
  const StateFactorRow& heading = *FindStateFactor("heading");
  EXPECT_EQ(heading.value(ObservationAt(0, 5, 0), 8), 5);
  EXPECT_EQ(heading.mirror(1, 8), 7);
  EXPECT_EQ(heading.mirror(0, 8), 0);      // straight ahead stays ahead
  EXPECT_EQ(heading.mirror(4, 8), 4);      // and behind, behind
  EXPECT_TRUE(HeadingContext(1).empty());  // one sector: the paper's state
  ASSERT_EQ(HeadingContext(8).size(), 1u);
  EXPECT_EQ(HeadingContext(8)[0].row, &heading);
  EXPECT_EQ(HeadingContext(8)[0].levels, 8);
}

TEST(StateFactors, ALayoutsContextIsTheMixedRadixNumberOfItsFactors) {
  const CellLayout cells = TwoFactors();
  ASSERT_EQ(cells.ContextLevels(), 6);
  EXPECT_EQ(cells.Contexts(), 6 * cells.Count());
  EXPECT_EQ(cells.ContextValue(ObservationAt(3, 2, 0)), 2 * 2 + 1);
  EXPECT_EQ(cells.FactorLevel(5, 0), 2);
  EXPECT_EQ(cells.FactorLevel(5, 1), 1);
  EXPECT_EQ(cells.MirrorContext(cells.ContextValue(ObservationAt(3, 1, 0))),
            cells.ContextValue(ObservationAt(3, 2, 0)));
  EXPECT_EQ(StateOf(cells, ObservationAt(3, 2, 1)), cells.State(3, 5, 1));
  for (int s = 0; s < cells.States(); ++s) ASSERT_EQ(MirrorJointState(cells, MirrorJointState(cells, s)), s);
  EXPECT_NO_THROW(cells.Validate());
  EXPECT_THROW(CellLayout(2, 1, {{&kParity, 1}}).Validate(), std::invalid_argument);  // one level is no factor
  EXPECT_THROW(CellLayout(2, 1, {{nullptr, 2}}).Validate(), std::invalid_argument);
  EXPECT_EQ(CellLayout(2, 1).ContextValue(ObservationAt(3, 2, 1)), 0);  // no factors: the paper's state
}

// Random transitions whose opponent law depends on both factors.
Experience RandomExperience(const CellLayout& cells, int actions, int n, std::uint64_t seed) {
  Experience e(cells, actions, ModuleMap::OnePerBehaviour({"only"}));
  Rng rng(seed);
  const int K = cells.Count();
  for (int i = 0; i < n; ++i) {
    const int b = rng.Index(K - 1), o = rng.Index(K - 1), h = rng.Index(3), a = rng.Index(actions);
    const int b1 = rng.Uniform() < 0.05 ? cells.Terminal() : rng.Index(K - 1);
    const int step = h + 2 * (b % 2);
    const int o1 =
        rng.Uniform() < 0.05 ? cells.Terminal() : (rng.Uniform() < 0.7 ? (o + step) % (K - 1) : rng.Index(K - 1));
    e.Add(ObservationAt(b, h, o), a, ObservationAt(b1, rng.Uniform() < 0.6 ? (h + a) % 3 : rng.Index(3), o1));
  }
  return e;
}

TEST(StateFactors, ExperienceCountsEachFactorAndKeepsTheirLevelsInItsBytes) {
  const CellLayout cells = TwoFactors();
  const ModuleMap map = ModuleMap::OnePerBehaviour({"only"});
  Experience e(cells, 2, map);
  e.Add(ObservationAt(1, 2, 0), 1, ObservationAt(2, 0, 3));
  EXPECT_EQ(e.Factor(0).At(2, 1, 0), 1u);  // heading 2 -> 0
  EXPECT_EQ(e.Factor(1).At(1, 1, 0), 1u);  // parity 1 -> 0
  EXPECT_EQ(e.Opponent(0).At(cells.Context(2 * 2 + 1, 0), 1, 3), 1u);
  const std::string bytes = e.Serialize();
  EXPECT_EQ(bytes.substr(0, 8), "MMRLEXP2");
  EXPECT_EQ(Experience::Deserialize(bytes, cells, 2, map).Serialize(), bytes);
  EXPECT_THROW(Experience::Deserialize(bytes, CellLayout(2, 1, HeadingContext(3)), 2, map), std::invalid_argument);
  EXPECT_THROW(
      Experience::Deserialize(bytes, CellLayout(2, 1, {{FindStateFactor("heading"), 3}, {&kParity, 3}}), 2, map),
      std::invalid_argument);
  Experience other(CellLayout(2, 1, HeadingContext(3)), 2, map);
  EXPECT_THROW(e.Merge(other), std::invalid_argument);
}

TEST(StateFactors, TheContextLawIsTheProductOfTheFactorsLaws) {
  const CellLayout cells = TwoFactors();
  const Experience e = RandomExperience(cells, 3, 3000, 11);
  const ContextModel context(e, 0.5);
  ASSERT_EQ(context.Factors(), 2);
  ASSERT_EQ(context.Levels(), 6);
  for (int a = 0; a < 3; ++a) {
    const Eigen::MatrixXd law(context.Law(a));
    for (int c = 0; c < 6; ++c) {
      EXPECT_NEAR(law.row(c).sum(), 1.0, 1e-14);
      for (int c1 = 0; c1 < 6; ++c1) {
        ASSERT_EQ(law(c, c1), context.Prob(c, a, c1));
        ASSERT_EQ(law(c, c1), context.Factor(0).Prob(c / 2, a, c1 / 2) * context.Factor(1).Prob(c % 2, a, c1 % 2));
      }
    }
  }
  // One factor: its own law, entry for entry (the heading-only planner of before).
  const CellLayout headed(2, 1, HeadingContext(3));
  const ContextModel one(RandomExperience(headed, 3, 2000, 12), 0.5);
  const Eigen::MatrixXd law(one.Law(1));
  for (int c = 0; c < 3; ++c) {
    for (int c1 = 0; c1 < 3; ++c1) ASSERT_EQ(law(c, c1), one.Factor(0).Prob(c, 1, c1));
  }
}

TEST(StateFactors, ATwoFactorContextIsPlannedWithoutTheJointMatrixAsTheExplicitReference) {
  const CellLayout cells = TwoFactors();  // 4 cells, 6 context values: 96 states
  const int A = 3;
  const Experience e = RandomExperience(cells, A, 6000, 13);
  const ModelConfig model;
  const CategoricalModel ball(e.Ball(), cells, model.prior), opp(e.Opponent(0), cells, model.prior);
  const ContextModel context(e, model.prior);
  const RewardModel reward(e, model);
  const solver::FactoredMdp factored = BuildFactoredMdp(ball, opp, reward, cells, &context);
  factored.Validate();
  ASSERT_EQ(factored.nc, 6);
  ASSERT_EQ(factored.States(), cells.States());
  EXPECT_THROW(BuildFactoredMdp(ball, opp, reward, cells), std::invalid_argument);  // factors need their law
  const solver::SparseMdp joint = BuildJointMdp(ball, opp, reward, cells, &context);
  test::ExpectPlansAsTheJointReference(factored, joint);
  // The parity factor matters: the opponent's law differs between its levels.
  EXPECT_GT((Eigen::MatrixXd(factored.OpponentFactor(0, 0)) - Eigen::MatrixXd(factored.OpponentFactor(0, 1)))
                .cwiseAbs()
                .maxCoeff(),
            0.2);
}

}  // namespace
}  // namespace mmrl::core
