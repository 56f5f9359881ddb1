// The heading factor through the whole pipeline (camera.heading_sectors > 1): exploration counts
// the heading and the opponent per (heading, cell) context, the planner's states are the triples,
// the agents and gates read the context, the results do not depend on the thread count, and the
// ceiling tool scores the learned models of that design.
#include <gtest/gtest.h>

#include <string>

#include "bench/experiment/ceiling.h"
#include "bench/experiment/experiment.h"
#include "bench/experiment/stages.h"

namespace mmrl::bench {
namespace {

ExperimentConfig Headed(int headings) {
  return LoadExperimentConfig(
      std::string(MMRL_SOURCE_DIR) + "/configs/smoke.yaml",
      {"camera.heading_sectors=" + std::to_string(headings), "explore.episodes=300", "explore.heldout_episodes=100",
       "eval.trials=60", "eval.agents=[multi-module, one-module, oracle, fixed-stop]"});
}

TEST(HeadingPipeline, ExploresFitsAndPlansTheThreeFactors) {
  const ExperimentConfig config = Headed(4);
  const core::CellLayout cells = config.spec.camera.Layout();
  ASSERT_EQ(cells.ContextLevels(), 4);
  const ExploredSeed explored = ExploreSeed(config, 0, {2, false});
  const core::Experience& e = *explored.fitted;
  EXPECT_EQ(e.Factor(0).Total(), e.Transitions());
  const int A = e.Ball().Actions();
  for (int h = 0; h < 4; ++h) {  // every heading sector seen (exploration spawns any heading)
    std::uint64_t from_h = 0;
    for (int a = 0; a < A; ++a) from_h += e.Factor(0).RowTotal(h, a);
    EXPECT_GT(from_h, 1000u) << "heading " << h;
  }
  // Standing still (both wheels 0) keeps the heading: the shared heading model knows it.
  const LearnedSeed learned = LearnSeed(explored, config, {2, false});
  const core::LearnedSystem& sys = *learned.system;
  const int still = config.spec.Actions().Nearest(0.0, 0.0);
  for (int h = 0; h < 4; ++h) EXPECT_GT(sys.context->Factor(0).Prob(h, still, h), 0.9) << "heading " << h;
  ASSERT_EQ(sys.modules[0].opponent->Contexts(), cells.Contexts());
  EXPECT_EQ(sys.modules[0].Q.rows(), cells.States());
  EXPECT_EQ(sys.pooled.Q.rows(), cells.States());
  for (const auto& plan : learned.plans) {
    EXPECT_TRUE(plan.converged) << plan.name;
    EXPECT_EQ(plan.states, cells.States()) << plan.name << ": the triples (ball, heading, opponent) were planned";
  }
}

TEST(HeadingPipeline, SameResultsAtAnyThreadCountAndTheCeilingScoresTheLearnedModels) {
  const ExperimentConfig config = Headed(3);
  const ExperimentResult one = RunExperiment(config, "smoke.yaml", {1, false});
  const ExperimentResult two = RunExperiment(config, "smoke.yaml", {2, false});
  ASSERT_EQ(one.seeds.size(), 1u);
  long caught = 0;
  for (std::size_t a = 0; a < one.seeds[0].agents.size(); ++a) {
    const auto &x = one.seeds[0].agents[a].trials, &y = two.seeds[0].agents[a].trials;
    ASSERT_EQ(x.size(), y.size());
    for (std::size_t t = 0; t < x.size(); ++t) {
      EXPECT_EQ(x[t].outcome, y[t].outcome);
      EXPECT_EQ(x[t].steps, y[t].steps);
      caught += x[t].Success();
    }
  }
  EXPECT_GT(caught, 0);  // the planned three-factor modules do catch balls
  ASSERT_TRUE(one.seeds[0].agents[0].diagnostics.has_value());
  EXPECT_GT(one.seeds[0].agents[0].diagnostics->steps, 0);

  CeilingOptions options;
  options.fit_episodes = 400;
  options.test_episodes = 100;
  options.policy_trials = 20;
  options.threads = 2;
  const Ceiling c = MeasureCeiling(config, options);
  EXPECT_EQ(c.heading_sectors, 3);  // the config's design
  EXPECT_TRUE(c.learned);
  EXPECT_FALSE(c.learned_heldout_gap.empty());
}

}  // namespace
}  // namespace mmrl::bench
