#include "sim/world.h"

#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <iterator>
#include <string>

#include "core/baseline_agents.h"
#include "sim/field_world.h"
#include "sim/synthetic_world.h"
#include "sim/trial.h"
#include "tests/support/scenarios.h"

namespace mmrl::sim {
namespace {

TrialSpec Synthetic() {
  TrialSpec spec = test::DefaultSpec();
  spec.world = "synthetic";
  spec.camera.sectors = 3;
  spec.camera.heading_sectors = 1;
  return spec;
}

std::string ParameterOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const ParameterError& e) {
    return e.Parameters().front();
  }
  return "(nothing thrown)";
}

TEST(WorldRegistry, EveryRegisteredWorldIsInTheHelpAndTheDocs) {
  std::ifstream in(std::string(MMRL_SOURCE_DIR) + "/docs/extending.md");
  ASSERT_TRUE(in) << "docs/extending.md is missing";
  const std::string page((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string help = WorldDoc();
  const auto worlds = RegisteredWorlds();
  ASSERT_GE(worlds.size(), 2u);
  for (const auto& [name, doc] : worlds) {
    EXPECT_TRUE(IsKnownWorld(name)) << name;
    EXPECT_NE(page.find("| `" + name + "` |"), std::string::npos) << "docs/extending.md has no row for world " << name;
    EXPECT_NE(help.find(name + ": " + doc), std::string::npos) << "the world key's help lacks " << name;
    EXPECT_NE(KnownWorldNames().find(name), std::string::npos) << name;
  }
  EXPECT_EQ(TrialSpec{}.world, "field") << "the paper's world is the default";
}

// RunTrial runs the world the spec names, and only that one: the same trial as the world's own
// function, bit for bit, and not the other world's.
TEST(WorldRegistry, RunTrialRunsTheWorldTheSpecNames) {
  for (const TrialSpec& spec : {test::DefaultSpec(), Synthetic()}) {
    ASSERT_NO_THROW(spec.Validate()) << spec.world;
    core::RandomAgent agent(spec.Actions().Size());
    TrialOptions options;
    options.record_brief = true;
    const TrialResult via_registry = RunTrial(spec, agent, 11, options);
    const TrialResult field = RunFieldTrial(spec, agent, 11, options);
    const TrialResult synthetic = RunSyntheticTrial(spec, agent, 11, options);
    const TrialResult& own = spec.world == "field" ? field : synthetic;
    const TrialResult& other = spec.world == "field" ? synthetic : field;
    ASSERT_EQ(via_registry.brief.size(), own.brief.size()) << spec.world;
    EXPECT_EQ(via_registry.steps, own.steps) << spec.world;
    EXPECT_EQ(via_registry.outcome, own.outcome) << spec.world;
    bool same_as_other = via_registry.brief.size() == other.brief.size();
    for (std::size_t i = 0; i < own.brief.size(); ++i) {
      EXPECT_EQ(via_registry.brief[i].opp_cell, own.brief[i].opp_cell) << spec.world << " step " << i;
      EXPECT_EQ(via_registry.brief[i].ball_cell, own.brief[i].ball_cell) << spec.world << " step " << i;
      same_as_other = same_as_other && i < other.brief.size() && other.brief[i].opp_cell == own.brief[i].opp_cell &&
                      other.brief[i].ball_cell == own.brief[i].ball_cell;
    }
    EXPECT_FALSE(same_as_other) << spec.world << ": the two worlds gave the same trial";
  }
}

TEST(WorldRegistry, AnUnknownWorldIsRefusedNamingTheKey) {
  TrialSpec spec = test::DefaultSpec();
  spec.world = "moon";
  EXPECT_EQ(ParameterOf([&] { spec.Validate(); }), "world");
  core::RandomAgent agent(spec.Actions().Size());
  EXPECT_EQ(ParameterOf([&] { RunTrial(spec, agent, 1); }), "world");
}

// A world's own validator runs with TrialSpec::Validate, for that world only.
TEST(WorldRegistry, EachWorldValidatesItsOwnRules) {
  TrialSpec spec = Synthetic();
  spec.camera.sectors = 2;  // left and right would be one law in the synthetic world
  EXPECT_EQ(ParameterOf([&] { spec.Validate(); }), "camera.sectors");
  spec.world = "field";
  EXPECT_NO_THROW(spec.Validate()) << "the field has no such rule";
}

}  // namespace
}  // namespace mmrl::sim
