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
