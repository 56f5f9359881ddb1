// The field's positive control (issue 29, part 3; reports/studies/field_control.md): the robot
// stands still (the zero action only), the heading in the state, 16 x 8 cells, the opponent at
// 0.8 m/s and never pinned by a wall. Its cell then changes only by its own motion, so the Box2D
// field path must read a high ceiling; a fast version of the study's run (it read 0.87 at 6000
// fit episodes) asserts the filter is far above chance, and that the paper's design on the same
// episodes is not.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "bench/experiment/ceiling.h"

namespace mmrl::bench {
namespace {

const std::string kPaper = std::string(MMRL_SOURCE_DIR) + "/configs/paper.yaml";

const std::vector<std::string> kControl = {
    "robot.wheel_levels=[0]",   "camera.sectors=16",  "camera.ring_edges=[0.3,0.4,0.5,0.6,0.7,0.75,0.8,0.9]",
    "camera.heading_sectors=8", "opponent.speed=0.8", "opponent.at_wall=wrap"};

TEST(FieldControl, AStillRobotReadsTheOpponentFarAboveChance) {
  CeilingOptions o;
  o.fit_episodes = 1500;
  o.test_episodes = 400;
  o.learned = false;
  o.threads = 2;
  const Ceiling control = MeasureCeiling(LoadExperimentConfig(kPaper, kControl), o);
  const Ceiling paper = MeasureCeiling(LoadExperimentConfig(kPaper), o);
  ASSERT_EQ(control.behaviours.size(), 3u);
  EXPECT_GT(control.ceiling.accuracy.mean, 0.7) << "chance is 1/3; the study's run read 0.87";
  EXPECT_LT(paper.ceiling.accuracy.mean, 0.5) << "the paper's design reads little (0.35 in issue 14)";
  EXPECT_LT(control.ceiling.change_rate[0], 1e-3) << "a stop opponent seen from a still robot keeps its cell";
}

}  // namespace
}  // namespace mmrl::bench
