// The information ladder (bench/experiment/ladder.h): its declared rungs, the heading sectors it
// measures, and a small ladder on the field: every rung scores the same test episodes, and the
// reference rung (the opponent's true motion) reads far more than the heading alone.
#include "bench/experiment/ladder.h"

#include <gtest/gtest.h>

#include "common/params.h"

namespace mmrl::bench {
namespace {

const std::string kSmoke = std::string(MMRL_SOURCE_DIR) + "/configs/smoke.yaml";

TEST(Ladder, RungsGrowFromTheCellAndActionOneFactorOverTheHeading) {
  const auto& rungs = LadderRungs();
  ASSERT_GE(rungs.size(), 4u);
  EXPECT_TRUE(rungs[0].context.empty());
  EXPECT_EQ(rungs[1].context, std::vector<std::string>{"heading"});
  int references = 0;
  for (std::size_t i = 2; i < rungs.size(); ++i) {
    ASSERT_EQ(rungs[i].context.size(), 2u) << rungs[i].name;
    EXPECT_EQ(rungs[i].context[0], "heading") << rungs[i].name;
    const ContextFactorRow* factor = FindContextFactor(rungs[i].context[1]);
    ASSERT_NE(factor, nullptr) << rungs[i].name;
    references += factor->reference;
    if (factor->reference) EXPECT_EQ(i, rungs.size() - 1) << "the reference is the last rung";
  }
  EXPECT_EQ(references, 1);
  for (const auto& r : rungs) EXPECT_NO_THROW(ContextList(r.context, {.heading_sectors = 8})) << r.name;
}

TEST(Ladder, TheHeadingRungsUseTheOptionTheConfigOrEightSectors) {
  const ExperimentConfig flat = LoadExperimentConfig(kSmoke);
  const ExperimentConfig headed = LoadExperimentConfig(kSmoke, {"camera.heading_sectors=4"});
  CeilingOptions o;
  EXPECT_EQ(LadderHeadingSectors(flat, o), 8);
  EXPECT_EQ(LadderHeadingSectors(headed, o), 4);
  o.heading_sectors = 6;
  EXPECT_EQ(LadderHeadingSectors(headed, o), 6);
  for (const CeilingOptions& rung : LadderOptions(flat, {})) {
    EXPECT_EQ(rung.heading_sectors, 8);
    EXPECT_FALSE(rung.learned);
    EXPECT_TRUE(rung.context.has_value());
  }
}

TEST(Ladder, EveryRungScoresTheSameEpisodesAndTheTruthReadsMoreThanTheHeading) {
  const ExperimentConfig config = LoadExperimentConfig(kSmoke);
  CeilingOptions o;
  o.fit_episodes = 600;
  o.test_episodes = 200;
  o.threads = 2;
  int seen = 0;
  const Ladder ladder = MeasureLadder(config, o, [&](const LadderRung&, int i, int n) {
    EXPECT_EQ(i, seen++);
    EXPECT_EQ(n, static_cast<int>(LadderRungs().size()));
  });
  ASSERT_EQ(ladder.rungs.size(), LadderRungs().size());
  EXPECT_EQ(ladder.heading_sectors, 8);
  const core::Identifiability& first = ladder.rungs[0].ceiling.ceiling;
  for (const LadderRung& r : ladder.rungs) {
    EXPECT_EQ(r.ceiling.ceiling.test_steps, first.test_steps) << r.name;
    EXPECT_EQ(r.ceiling.ceiling.fit_steps, first.fit_steps) << r.name;
    EXPECT_EQ(r.ceiling.context, r.context) << r.name;
  }
  const LadderRung& heading = ladder.rungs[1];
  const LadderRung& truth = ladder.rungs.back();
  ASSERT_TRUE(truth.reference);
  EXPECT_FALSE(heading.reference);
  EXPECT_GT(truth.ceiling.ceiling.accuracy.mean, heading.ceiling.ceiling.accuracy.mean + 0.1)
      << "the opponent's true motion separates a stop from a move";
}

TEST(Ladder, RungsAreSelectedByKeyInTheDeclaredOrder) {
  EXPECT_EQ(SelectRungs({}).size(), LadderRungs().size());
  const std::vector<RungRow> two = SelectRungs({"true-motion", "heading"});  // asked in any order
  ASSERT_EQ(two.size(), 2u);
  EXPECT_EQ(std::string(two[0].key), "heading");
  EXPECT_EQ(std::string(two[1].key), "true-motion");
  for (const RungRow& row : LadderRungs()) EXPECT_EQ(SelectRungs({row.key}).front().context, row.context) << row.key;
  try {
    SelectRungs({"heading", "bogus"});
    FAIL() << "not a rung";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("--rungs: 'bogus'"), std::string::npos) << what;
    EXPECT_NE(what.find("cell-action, heading, heading-change"), std::string::npos) << "the known keys: " << what;
  }
  EXPECT_THROW(SelectRungs({"heading", "heading"}), std::invalid_argument);
  const ExperimentConfig config = LoadExperimentConfig(kSmoke);
  CeilingOptions o;
  o.fit_episodes = 100;
  o.test_episodes = 40;
  const Ladder ladder = MeasureLadder(config, o, {}, two);
  ASSERT_EQ(ladder.rungs.size(), 2u);
  EXPECT_EQ(ladder.rungs[0].name, two[0].name);
  EXPECT_TRUE(ladder.rungs[1].reference);
}

TEST(Ladder, AWorldWithoutAHeadingIsRefusedBeforeAnyWork) {
  const ExperimentConfig synthetic = LoadExperimentConfig(std::string(MMRL_SOURCE_DIR) + "/configs/synthetic.yaml");
  try {
    CheckLadder(synthetic, {});
    FAIL() << "the synthetic world has no heading";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("camera.heading_sectors"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace mmrl::bench
