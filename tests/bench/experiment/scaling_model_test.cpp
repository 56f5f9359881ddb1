// The scaling model against cases whose answer is known: one rank does all the work in sequence;
// many ranks cannot beat one learning seed's chain (exploration, learning, its longest unit);
// a slow server bounds everything; and the units are shared, never run twice.
#include "bench/experiment/scaling_model.h"

#include <gtest/gtest.h>

namespace mmrl::bench {
namespace {

// `seeds` learning seeds, each: explore 2 s, learn 0.5 s, then `evals` units of 1 s over `points`
// points (a multi-module unit per point and one shared baseline).
std::vector<ModelUnit> Units(int seeds, int points) {
  std::vector<ModelUnit> u;
  for (int k = 0; k < seeds; ++k) {
    u.push_back({Stage::kExplore, k, 0, "", "", false, 2.0, 0});
    u.push_back({Stage::kLearn, k, 0, "", "L", false, 0.5, 0});
    u.push_back({Stage::kEvaluate, k, 0, "one-module", "L", false, 1.0, 100});
    for (int p = 0; p < points; ++p) u.push_back({Stage::kEvaluate, k, p, "multi-module", "L", false, 1.0, 100});
  }
  return u;
}

SweepShape Shape(int seeds, int points) { return {points, seeds, {"one-module", "multi-module"}, ""}; }

TEST(ScalingModel, OneRankIsTheWorkAndManyRanksTheCriticalPath) {
  const auto units = Units(4, 8);  // 4 x (2 + 0.5 + 9) = 46 s of work
  ServerCosts c;                   // a free server and network
  const auto p = PredictScaling(units, Shape(4, 8), c, {1, 2, 4, 1000});
  EXPECT_NEAR(p[0].wall, 46.0, 1e-6);
  EXPECT_DOUBLE_EQ(p[0].efficiency, 1.0);
  EXPECT_NEAR(p[0].critical_path, 3.5, 1e-9) << "explore + learn + the longest unit of one seed";
  EXPECT_LT(p[1].wall, 0.6 * p[0].wall) << "two ranks share the units";
  EXPECT_GE(p[1].wall, 23.0 - 1e-9) << "but cannot beat work / ranks";
  EXPECT_GE(p[3].wall, p[3].critical_path - 1e-9);
  EXPECT_LT(p[3].wall, p[3].critical_path + 0.5) << "1000 ranks: one seed's chain, plus learning where a unit lands";
  EXPECT_EQ(p[3].limit, "critical path");
  EXPECT_GT(p[3].learned, 4) << "ranks that run a seed's units learn its system themselves";
  EXPECT_EQ(p[0].learned, 4);
}

TEST(ScalingModel, ASlowServerBoundsTheWall) {
  const auto units = Units(2, 4);
  ServerCosts c;
  c.write_unit = 0.5;  // every stored unit holds rank 0 for half a second
  const auto p = PredictScaling(units, Shape(2, 4), c, {1, 64});
  EXPECT_EQ(p[1].limit, "server");
  EXPECT_GT(p[1].server_busy, 0.8) << "the server is the bottleneck, busy nearly all the time";
  // Every write but the explorations' blobs (2 per seed, free here) holds the server 0.5 s, one after another.
  const double serial = 0.5 * static_cast<double>(p[1].writes - 2 * 2);
  EXPECT_GE(p[1].wall, serial - 1e-9);
  EXPECT_LT(p[1].wall, serial + 4.0) << "and not much more: the first exploration and learning before any write";
  // Stored rows: per seed, the learned system's record at 4 points, one-module at 4, multi-module at 4 (each once).
  EXPECT_GE(p[1].writes, 2 * (4 + 4 + 4));
}

TEST(ScalingModel, RequestsGrowWithTheUnitsNotWithRanksTimesUnits) {
  const auto units = Units(8, 16);  // 8 x (3 + 16) = 152 units
  ServerCosts c;
  const auto p = PredictScaling(units, Shape(8, 16), c, {4, 64, 1024});
  for (const auto& r : p) {
    // A hand-out per unit, its writes and the explorations fetched where a system is learned, plus
    // each rank's last ask and its counts.
    EXPECT_LT(r.requests, 6 * static_cast<long>(units.size()) + 2 * r.ranks + 3 * r.learned) << r.ranks << " ranks";
  }
  EXPECT_LT(p[2].requests - p[1].requests, 3 * (1024 - 64) + 3 * (p[2].learned - p[1].learned))
      << "960 more ranks cost a few requests each, not one per unit each";
}

TEST(ScalingModel, GroupCommitSyncsOncePerBatch) {
  const auto units = Units(4, 8);
  ServerCosts each, grouped;
  each.batch_units = 1;
  each.commit = grouped.commit = 0.01;
  grouped.batch_units = 64;
  grouped.batch_seconds = 1e9;
  const auto e = PredictScaling(units, Shape(4, 8), each, {8});
  const auto g = PredictScaling(units, Shape(4, 8), grouped, {8});
  EXPECT_EQ(e[0].commits, e[0].writes) << "a commit per write";
  EXPECT_EQ(g[0].commits, (g[0].writes + 63) / 64) << "a commit per 64 writes";
  EXPECT_LT(g[0].server_busy, e[0].server_busy);
}

TEST(ScalingModel, LatencyCostsEveryRemoteRequest) {
  const auto units = Units(2, 4);  // 2 x 7 units over 4 ranks: each remote rank asks for a few
  ServerCosts fast, slow;
  slow.latency = 0.1;  // 0.2 s a hand-out's round trip (a write waits for none)
  const auto f = PredictScaling(units, Shape(2, 4), fast, {4});
  const auto s = PredictScaling(units, Shape(2, 4), slow, {4});
  EXPECT_GT(s[0].wall, f[0].wall + 0.4) << "at least two round trips on the slowest rank";
  EXPECT_EQ(s[0].writes - s[0].learned, f[0].writes - f[0].learned) << "the same rows, and a unit row per system learned";
  EXPECT_THROW(PredictScaling(units, Shape(2, 4), fast, {0}), std::invalid_argument);
}

}  // namespace
}  // namespace mmrl::bench
