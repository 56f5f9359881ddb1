// The contrasts across learning seeds: "best:<group>" is chosen for each seed on the other seeds.
#include "reports/summary.h"

#include <gtest/gtest.h>

namespace mmrl::reports {
namespace {

AgentRecord Agent(const std::string& name, const std::string& group, int successes, int trials = 10) {
  AgentRecord a;
  a.name = name;
  a.group = group;
  for (int i = 0; i < trials; ++i) a.trials.push_back({static_cast<std::uint64_t>(i), i < successes ? "caught" : "timeout", i < successes, 10, false, 0, 0});
  return a;
}

// Three seeds; fixed-a is best on seeds 0 and 1, fixed-b on seed 2, and they tie on seed 1.
RunRecord ThreeSeeds() {
  RunRecord r;
  const int a[] = {9, 6, 2}, b[] = {5, 6, 8}, multi[] = {7, 7, 7};
  for (int k = 0; k < 3; ++k) {
    LearnSeedRecord seed;
    seed.index = k;
    seed.agents = {Agent("multi", "", multi[k]), Agent("fixed-a", "fixed", a[k]), Agent("fixed-b", "fixed", b[k])};
    r.learn_seeds.push_back(seed);
  }
  return r;
}

TEST(CompareAcrossSeeds, BestOfAGroupIsChosenOnTheOtherSeeds) {
  const RunRecord r = ThreeSeeds();
  const auto c = CompareAcrossSeeds(r, {"multi", "best:fixed", ""});
  ASSERT_TRUE(c.has_value());
  // seed 0: others are seeds 1, 2: a = (6+2)/2 = 4, b = (6+8)/2 = 7 -> b
  // seed 1: others 0, 2: a = 5.5, b = 6.5 -> b;  seed 2: others 0, 1: a = 7.5, b = 5.5 -> a
  EXPECT_EQ(c->b_used, (std::vector<std::string>{"fixed-b", "fixed-b", "fixed-a"}));
  EXPECT_NEAR(c->differences[0], 0.2, 1e-12);   // 0.7 - 0.5
  EXPECT_NEAR(c->differences[1], 0.1, 1e-12);   // 0.7 - 0.6
  EXPECT_NEAR(c->differences[2], 0.5, 1e-12);   // 0.7 - 0.2
  EXPECT_EQ(c->seeds_a_better, 3);
  EXPECT_TRUE(c->leave_one_out);
}

TEST(CompareAcrossSeeds, TiesGoToTheFirstAndOneSeedIsInSample) {
  RunRecord tie = ThreeSeeds();
  for (auto& seed : tie.learn_seeds) seed.agents[2] = seed.agents[1], seed.agents[2].name = "fixed-b";
  const auto t = CompareAcrossSeeds(tie, {"multi", "best:fixed", ""});
  EXPECT_EQ(t->b_used, (std::vector<std::string>{"fixed-a", "fixed-a", "fixed-a"})) << "equal means: the first in report order";

  RunRecord one = ThreeSeeds();
  one.learn_seeds.resize(1);
  const auto o = CompareAcrossSeeds(one, {"multi", "best:fixed", ""});
  EXPECT_EQ(o->b_used, (std::vector<std::string>{"fixed-a"}));
  EXPECT_FALSE(o->leave_one_out) << "with one seed the choice is in-sample, and says so";
  EXPECT_FALSE(o->mean.HasInterval());
  EXPECT_FALSE(CompareAcrossSeeds(one, {"multi", "best:gate", ""}).has_value()) << "no member of the group ran";
}

}  // namespace
}  // namespace mmrl::reports
