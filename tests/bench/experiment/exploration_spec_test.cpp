// The exploration's own settings (explore.heading_spread, explore.opponent_side_margin) and the
// heading factor's key: the paper's exploration stays as it was, the settings reach the spawns,
// and settings that cannot work are refused at the key, before any work.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "bench/config/config_error.h"
#include "bench/experiment/experiment_config.h"
#include "core/rng.h"
#include "sim/spawn.h"

namespace mmrl::bench {
namespace {

const std::string kPaper = std::string(MMRL_SOURCE_DIR) + "/configs/paper.yaml";

std::string ErrorOf(const std::vector<std::string>& overrides) {
  try {
    LoadExperimentConfig(kPaper, overrides);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(ExplorationSpec, ThePapersExplorationIsUnchanged) {
  const sim::TrialSpec s = LoadExperimentConfig(kPaper).ExplorationSpec();
  EXPECT_EQ(s.spawn.heading_spread, std::numbers::pi);
  EXPECT_EQ(s.spawn.opponent_side_margin, 0.0);
  EXPECT_EQ(s.camera.heading_sectors, 1);
}

TEST(ExplorationSpec, WithoutSpawnAnywhereItInheritsTheEvaluationSpawnAsBefore) {
  const ExperimentConfig c =
      LoadExperimentConfig(kPaper, {"explore.spawn_anywhere=false", "spawn.opponent_side_margin=0.3"});
  const sim::TrialSpec s = c.ExplorationSpec();
  EXPECT_EQ(s.spawn.heading_spread, c.spec.spawn.heading_spread);
  EXPECT_EQ(s.spawn.heading_spread, 0.5);
  EXPECT_EQ(s.spawn.opponent_side_margin, 0.3);
  EXPECT_EQ(s.spawn.opponent_y_min, c.spec.spawn.opponent_y_min);
  const ExperimentConfig d = LoadExperimentConfig(kPaper, {"explore.spawn_anywhere=false", "explore.heading_spread=3"});
  EXPECT_EQ(d.ExplorationSpec().spawn.heading_spread, 3.0);  // the heading spread apart from the spawn area
  EXPECT_EQ(d.ExplorationSpec().spawn.opponent_y_max, d.spec.spawn.opponent_y_max);
}

TEST(ExplorationSpec, HeadingSpreadAndOpponentMarginReachTheSpawns) {
  const ExperimentConfig c =
      LoadExperimentConfig(kPaper, {"explore.heading_spread=0.25", "explore.opponent_side_margin=0.9"});
  const sim::TrialSpec s = c.ExplorationSpec();
  EXPECT_EQ(c.spec.spawn.opponent_side_margin, 0.0);  // evaluation trials keep theirs
  core::Rng rng(11);
  double widest = 0.0, lowest = 1e9, highest = -1e9;
  for (int i = 0; i < 2000; ++i) {
    const auto spawn = sim::TrySampleSpawn(s, rng);
    ASSERT_TRUE(spawn.has_value());
    widest = std::max(widest, std::abs(spawn->robot.theta - 0.5 * std::numbers::pi));
    lowest = std::min(lowest, spawn->opponent.x);
    highest = std::max(highest, spawn->opponent.x);
  }
  EXPECT_LE(widest, 0.25);
  EXPECT_GT(widest, 0.2);
  const double reach = c.spec.opponent.half_size * std::numbers::sqrt2 + c.spec.spawn.min_gap + 0.9;
  EXPECT_GE(lowest, reach);
  EXPECT_LE(highest, c.spec.field.width - reach);
  EXPECT_LT(lowest, reach + 0.05);  // the whole band is used
}

TEST(ExplorationSpec, SettingsThatCannotWorkAreRefusedAtTheirKeys) {
  EXPECT_NE(ErrorOf({"explore.opponent_side_margin=1.4"}).find("explore.opponent_side_margin"), std::string::npos)
      << ErrorOf({"explore.opponent_side_margin=1.4"});
  EXPECT_NE(ErrorOf({"spawn.opponent_side_margin=1.4"}).find("spawn.opponent_side_margin"), std::string::npos)
      << ErrorOf({"spawn.opponent_side_margin=1.4"});
  EXPECT_NE(ErrorOf({"explore.heading_spread=4"}).find("explore.heading_spread"), std::string::npos);
  EXPECT_NE(ErrorOf({"explore.heading_spread=-0.5"}).find("explore.heading_spread"), std::string::npos)
      << ErrorOf({"explore.heading_spread=-0.5"});
  EXPECT_NE(ErrorOf({"explore.opponent_side_margin=-2"}).find("explore.opponent_side_margin"), std::string::npos);
  EXPECT_NE(ErrorOf({"camera.heading_sectors=0"}).find("camera.heading_sectors"), std::string::npos);
  EXPECT_NE(ErrorOf({"opponent.at_wall=bounce"}).find("opponent.at_wall"), std::string::npos);
  EXPECT_NE(ErrorOf({"opponent.at_wall=wrap", "opponent.behaviours=[stop, block]"}).find("opponent.at_wall"),
            std::string::npos);
  EXPECT_EQ(ErrorOf({"opponent.at_wall=wrap"}), "");
  EXPECT_NE(ErrorOf({"camera.heading_sectors=65"}).find("camera.heading_sectors"), std::string::npos);
  EXPECT_EQ(ErrorOf({"camera.heading_sectors=8", "explore.opponent_side_margin=0.5"}), "");
}

}  // namespace
}  // namespace mmrl::bench
