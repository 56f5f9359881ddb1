// The opponent model's context factors (bench/experiment/context_factor.h): registered with their
// help and docs, combined as a mixed-radix number, and read from the decision as documented.
#include "bench/experiment/context_factor.h"

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <numbers>

#include "sim/omni_camera.h"
#include "sim/sim_config.h"

namespace mmrl::bench {
namespace {

// An observation whose landmark lies at egocentric bearing `bearing` (rad).
core::Observation Facing(double bearing) {
  core::Observation o;
  o.landmark_bearing = core::Direction::FromRadians(bearing);
  return o;
}

TEST(ContextFactors, EveryRegisteredFactorIsInTheDocs) {
  std::ifstream in(std::string(MMRL_SOURCE_DIR) + "/docs/identifiability.md");
  ASSERT_TRUE(in) << "docs/identifiability.md is missing";
  const std::string page((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto factors = RegisteredContextFactors();
  ASSERT_GE(factors.size(), 4u);
  for (const auto& [name, doc] : factors) {
    EXPECT_NE(FindContextFactor(name), nullptr) << name;
    EXPECT_NE(page.find("| `" + name + "` |"), std::string::npos) << "docs/identifiability.md lacks " << name;
    EXPECT_FALSE(doc.empty()) << name;
  }
}

TEST(ContextFactors, TheHeadingIsTheLandmarksSectorAtTheStartAndItsChangeAtTheEnd) {
  const ContextDesign design{.heading_sectors = 8, .actions = 4, .cells = 10};
  const core::Observation from = Facing(std::numbers::pi / 4 + 0.1), to = Facing(std::numbers::pi + 0.1);
  const DecisionView d{from, to, 2, 1};
  ASSERT_EQ(sim::BearingSector(from.landmark_bearing.Radians(), 8), 1);
  ASSERT_EQ(sim::BearingSector(to.landmark_bearing.Radians(), 8), 4);
  EXPECT_EQ(ContextList({"heading"}, design).Index(d), 1);
  EXPECT_EQ(ContextList({"heading-change"}, design).Index(d), 4);
  // Mixed radix, the first factor the most significant: (h, h') = (1, 4) is 1 * 8 + 4.
  const ContextList both({"heading", "heading-change"}, design);
  EXPECT_EQ(both.Levels(), 64);
  EXPECT_EQ(both.Index(d), 12);
  EXPECT_EQ(ContextList({"heading-change", "heading"}, design).Index(d), 4 * 8 + 1);
  // Without heading sectors a heading factor has one value.
  const ContextDesign flat{.heading_sectors = 1};
  EXPECT_EQ(ContextList({"heading", "heading-change"}, flat).Levels(), 1);
  EXPECT_EQ(ContextList({"heading", "heading-change"}, flat).Index(d), 0);
}

TEST(ContextFactors, PreviousFactorsCountNoneAsTheirFirstValue) {
  const ContextDesign design{.heading_sectors = 1, .actions = 4, .cells = 10};
  const core::Observation o;
  EXPECT_EQ(ContextList({"previous-action"}, design).Levels(), 5);
  EXPECT_EQ(ContextList({"previous-cell"}, design).Levels(), 11);
  EXPECT_EQ(ContextList({"previous-action", "previous-cell"}, design).Index({o, o, 1, 1, -1, -1}), 0);
  EXPECT_EQ(ContextList({"previous-action", "previous-cell"}, design).Index({o, o, 1, 1, 3, 9}), 4 * 11 + 10);
}

TEST(ContextFactors, TheHoldAgeCountsDecisionsWithTheSameActionAndCapsAtSeven) {
  const ContextDesign design{.heading_sectors = 1, .actions = 4, .cells = 10};
  const core::Observation o;
  const ContextList age({"hold-age"}, design);
  ASSERT_EQ(age.Levels(), 8);
  for (int a : {0, 1, 6, 7}) EXPECT_EQ(age.Index({o, o, 1, 1, 1, 2, a}), a);
  EXPECT_EQ(age.Index({o, o, 1, 1, 1, 2, 30}), 7) << "7 or more is one value";
}

// The ball's move: the signs of its sector's change (the shorter way round) and its ring's change,
// 1 + 3 * (turn + 1) + (ring + 1); 0 when the ball is not seen (or caught) at either end.
TEST(ContextFactors, TheBallMoveIsTheSignOfItsSectorAndRingChange) {
  const ContextDesign design{.heading_sectors = 1, .actions = 4, .cells = 8 * 3 + 2, .sectors = 8};
  const ContextList move({"ball-move"}, design);
  ASSERT_EQ(move.Levels(), 10);
  const auto at = [&](int from_cell, int to_cell) {
    core::Observation a, b;
    a.ball_cell = from_cell;
    b.ball_cell = to_cell;
    return move.Index({a, b, 0, 1});
  };
  EXPECT_EQ(at(3, 3), 1 + 3 * 1 + 1);      // still
  EXPECT_EQ(at(3, 4), 1 + 3 * 2 + 1);      // one sector counter-clockwise
  EXPECT_EQ(at(0, 7), 1 + 3 * 0 + 1);      // across sector 0: clockwise, the shorter way
  EXPECT_EQ(at(3, 8 + 3), 1 + 3 * 1 + 2);  // a ring out
  EXPECT_EQ(at(8 + 4, 3), 1 + 3 * 0 + 0);  // a ring in and a sector clockwise
  EXPECT_EQ(at(3, 24), 0);                 // not seen at the end
  EXPECT_EQ(at(25, 3), 0);                 // caught (the terminal cell) at the start
  for (int b0 = 0; b0 < design.cells; ++b0) {
    for (int b1 = 0; b1 < design.cells; ++b1) {
      ASSERT_GE(at(b0, b1), 0);
      ASSERT_LT(at(b0, b1), 10);
    }
  }
}

// The reference rung's factor reads the simulator's truth and says so in its row.
TEST(ContextFactors, TheOpponentsTrueMotionIsAReference) {
  const ContextDesign design{.heading_sectors = 1, .actions = 4, .cells = 10};
  core::Observation from, to;
  const ContextList motion({"opponent-motion"}, design);
  ASSERT_EQ(motion.Levels(), 3);
  for (int m : {-1, 0, 1}) {
    from.opponent_motion = m;
    EXPECT_EQ(motion.Index({from, to, 0, 1}), m + 1);
  }
  EXPECT_TRUE(FindContextFactor("opponent-motion")->reference);
  for (const auto& [name, doc] : RegisteredContextFactors()) {
    if (name != "opponent-motion") EXPECT_FALSE(FindContextFactor(name)->reference) << name;
  }
}

TEST(ContextFactors, TheDefaultIsTheLearnersContext) {
  EXPECT_EQ(ContextList::Default({.heading_sectors = 4}).Names(), std::vector<std::string>{"heading"});
  EXPECT_TRUE(ContextList::Default({.heading_sectors = 1}).Names().empty());
  for (int sectors : {1, 4, 8}) {  // the learner's own list (core/context.h), factor by factor and in levels
    sim::CameraConfig camera;
    camera.heading_sectors = sectors;
    const core::CellLayout learner = camera.Layout();
    const ContextList ceiling = ContextList::Default({.heading_sectors = sectors});
    ASSERT_EQ(ceiling.Names().size(), learner.ContextFactors().size()) << sectors << " sectors";
    for (std::size_t f = 0; f < ceiling.Names().size(); ++f)
      EXPECT_EQ(ceiling.Names()[f], learner.ContextFactors()[f].row->name);
    EXPECT_EQ(ceiling.Levels(), learner.ContextLevels());
  }
  EXPECT_EQ(ContextList({}, {.heading_sectors = 4}).Levels(), 1);
}

TEST(ContextFactors, UnknownAndRepeatedFactorsAreRefusedByName) {
  const auto message = [](const std::vector<std::string>& names) {
    try {
      ContextList list(names, {.heading_sectors = 4});
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message({"moon"}).find("unknown context factor 'moon', expected one of heading"), std::string::npos);
  EXPECT_NE(message({"heading", "heading"}).find("'heading' is listed twice"), std::string::npos);
}

}  // namespace
}  // namespace mmrl::bench
