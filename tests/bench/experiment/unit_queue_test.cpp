// Rank 0's queue: every pending unit is handed out exactly once, explorations first, a rank keeps
// the systems it holds, idle ranks take systems nobody has started and then help the largest; and
// the plan names each unit once with every point it serves (a gate-free agent serves a whole
// lambda sweep).
#include "bench/experiment/unit_queue.h"

#include <gtest/gtest.h>

#include <set>

#include "bench/experiment/experiment_config.h"

namespace mmrl::bench {
namespace {

// `systems` systems of `units` units each (its first, the learned system), after `explores` explorations.
std::vector<QueuedUnit> Units(int explores, int systems, int units) {
  std::vector<QueuedUnit> u;
  for (int e = 0; e < explores; ++e) u.push_back({true, -1});
  for (int s = 0; s < systems; ++s) {
    for (int i = 0; i < units; ++i) u.push_back({false, s});
  }
  return u;
}

TEST(UnitQueue, HandsOutEveryPendingUnitOnceExplorationsFirst) {
  const auto units = Units(3, 4, 5);
  std::vector<bool> pending(units.size(), true);
  pending[4] = pending[10] = false;  // stored already
  UnitQueue q(units, pending, 3);
  EXPECT_EQ(q.Left(), static_cast<long>(units.size()) - 2);
  std::set<int> seen;
  int handed = 0;
  for (int r = 0;; r = (r + 1) % 3) {
    const auto u = q.Next(r);
    if (!u) break;
    if (handed < 3) EXPECT_TRUE(units[static_cast<std::size_t>(*u)].explore) << "explorations go first";
    EXPECT_TRUE(pending[static_cast<std::size_t>(*u)]) << "a stored unit is not handed out";
    EXPECT_TRUE(seen.insert(*u).second) << "unit " << *u << " handed out twice";
    ++handed;
  }
  EXPECT_EQ(handed, static_cast<int>(units.size()) - 2);
  EXPECT_EQ(q.Left(), 0);
  EXPECT_FALSE(q.Next(0).has_value());
  EXPECT_THROW(q.Next(3), std::invalid_argument);
}

TEST(UnitQueue, ARankKeepsItsSystemsAndIdleRanksSpreadOverTheRest) {
  const auto units = Units(0, 3, 4);  // systems 0, 1, 2: units 0-3, 4-7, 8-11
  UnitQueue q(units, std::vector<bool>(units.size(), true), 4);
  EXPECT_EQ(*q.Next(0), 0) << "rank 0 starts system 0 with its learned system";
  EXPECT_EQ(*q.Next(1), 4) << "rank 1 starts a system nobody has";
  EXPECT_EQ(*q.Next(0), 1) << "rank 0 keeps to system 0";
  EXPECT_EQ(*q.Next(2), 8);
  EXPECT_EQ(*q.Next(3), 5) << "no fresh system left: rank 3 helps the one with most units left (1: 3 left)";
  EXPECT_EQ(*q.Next(3), 6) << "and keeps to it";
  EXPECT_EQ(*q.Next(1), 7);
  EXPECT_EQ(*q.Next(1), 9) << "its system done, rank 1 helps the one with most units left (2: 3 left, 0: 2)";
  EXPECT_EQ(*q.Next(2), 10) << "rank 2 keeps to its own";
}

TEST(UnitQueue, RefusesAUnitWithoutItsSystem) {
  EXPECT_THROW(UnitQueue({{false, -1}}, {true}, 1), std::invalid_argument);
  EXPECT_THROW(UnitQueue({{true, -1}}, {true, true}, 1), std::invalid_argument);
}

TEST(PlanUnits, NamesEachUnitOnceWithThePointsItServes) {
  const std::string smoke = std::string(MMRL_SOURCE_DIR) + "/configs/smoke.yaml";
  std::vector<SweepPointConfig> points;
  for (const int lambda : {5, 40}) {
    const std::vector<std::string> o = {"gate.lambda=" + std::to_string(lambda), "learn.seeds=2",
                                        "eval.agents=[multi-module,one-module]"};
    points.push_back({static_cast<int>(points.size()), "", o, LoadExperimentConfig(smoke, o)});
  }
  const std::vector<PlannedUnit> plan = PlanUnits(points);
  // Per learning seed: one exploration, one learned system, one-module once (it reads no gate) and
  // multi-module per point.
  ASSERT_EQ(plan.size(), 2u * (1 + 1 + 1 + 2));
  int explores = 0, one_module = 0, multi = 0;
  for (const auto& u : plan) {
    if (u.key.stage == Stage::kExplore) {
      ++explores;
      EXPECT_EQ(u.system, -1);
    } else {
      EXPECT_GE(u.system, 0);
    }
    if (u.key.agent == "one-module") {
      ++one_module;
      EXPECT_EQ(u.points, (std::vector<int>{0, 1})) << "a gate-free agent serves both lambdas";
    }
    if (u.key.agent == "multi-module") {
      ++multi;
      EXPECT_EQ(u.points.size(), 1u);
    }
    if (u.key.stage == Stage::kLearn) EXPECT_EQ(u.points, (std::vector<int>{0, 1}));
  }
  EXPECT_EQ(explores, 2);
  EXPECT_EQ(one_module, 2);
  EXPECT_EQ(multi, 4);
  EXPECT_EQ(plan.front().key.stage, Stage::kExplore) << "the walk's order: seed 0's exploration first";
  EXPECT_EQ(plan.back().key.learn_seed, 1);
}

}  // namespace
}  // namespace mmrl::bench
