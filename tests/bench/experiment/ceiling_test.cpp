// The identifiability ceiling's simulator side: deterministic at any thread count, its designs
// wired as documented (decisions at state changes with a cap of one step are the per-step design;
// the heading context is the landmark's bearing sector), and its memory estimate honest.
#include "bench/experiment/ceiling.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/baseline_agents.h"
#include "sim/omni_camera.h"
#include "sim/trial.h"

namespace mmrl::bench {
namespace {

const std::string kSynthetic = std::string(MMRL_SOURCE_DIR) + "/configs/synthetic.yaml";
const std::string kSmoke = std::string(MMRL_SOURCE_DIR) + "/configs/smoke.yaml";

CeilingOptions Small(int threads) {
  CeilingOptions o;
  o.fit_episodes = 400;
  o.test_episodes = 200;
  o.learned = false;
  o.threads = threads;
  return o;
}

void ExpectSame(const core::Identifiability& a, const core::Identifiability& b) {
  ASSERT_EQ(a.kl.size(), b.kl.size());
  EXPECT_EQ(a.fit_steps, b.fit_steps);
  EXPECT_EQ(a.test_steps, b.test_steps);
  for (std::size_t i = 0; i < a.kl.size(); ++i) {
    for (std::size_t j = 0; j < a.kl.size(); ++j) {
      EXPECT_EQ(a.kl[i][j].mean, b.kl[i][j].mean);
      EXPECT_EQ(a.kl[i][j].se, b.kl[i][j].se);
    }
  }
  EXPECT_EQ(a.mutual_information.mean, b.mutual_information.mean);
  EXPECT_EQ(a.accuracy.mean, b.accuracy.mean);
  EXPECT_EQ(a.accuracy_by_age.size(), b.accuracy_by_age.size());
}

// One behaviour per episode at 0.8 m/s: at the paper's wall rule a moving opponent spends most of
// it pressed against a side wall (pinned); with opponent.at_wall: wrap only while the robot holds
// it, and a stop is never pinned by either.
TEST(Ceiling, AWrappingOpponentIsNotPinnedByTheWalls) {
  const std::vector<std::string> persistent = {"opponent.switch_period=20", "opponent.speed=0.8"};
  auto with = persistent;
  with.push_back("opponent.at_wall=wrap");
  const Ceiling stop = MeasureCeiling(LoadExperimentConfig(kSmoke, persistent), Small(2));
  const Ceiling wrap = MeasureCeiling(LoadExperimentConfig(kSmoke, with), Small(2));
  ASSERT_EQ(stop.behaviours, (std::vector<std::string>{"stop", "left", "right"}));
  for (std::size_t b : {1u, 2u}) {
    EXPECT_GT(stop.ceiling.pinned_share[b], 0.5) << stop.behaviours[b];  // 0.81 and 0.84 when written
    // 0.044 and 0.038: held by the robot (pressed against it, or standing on the re-entry spot)
    EXPECT_LT(wrap.ceiling.pinned_share[b], 0.1) << wrap.behaviours[b];
  }
  EXPECT_EQ(stop.ceiling.pinned_share[0], 0.0);
  EXPECT_EQ(wrap.ceiling.pinned_share[0], 0.0);
}

TEST(Ceiling, SameResultsAtAnyThreadCount) {
  const ExperimentConfig config = LoadExperimentConfig(kSmoke);
  const Ceiling one = MeasureCeiling(config, Small(1));
  const Ceiling two = MeasureCeiling(config, Small(2));
  ExpectSame(one.ceiling, two.ceiling);
  EXPECT_GT(one.ceiling.test_steps, 10000);
}

// The policy the ceiling scores is the run's own agent: its gate is the config's gate.* (a
// different gate identifies differently on the same trials), not the defaults.
TEST(Ceiling, ThePolicyIsScoredWithTheRunsGate) {
  CeilingOptions o = Small(2);
  o.learned = true;
  o.policy_trials = 20;
  const Ceiling eq3 = MeasureCeiling(LoadExperimentConfig(kSmoke), o);
  const Ceiling filter = MeasureCeiling(LoadExperimentConfig(kSmoke, {"gate.kind=filter"}), o);
  ASSERT_GT(eq3.gate_on_policy.steps, 0);
  ASSERT_GT(filter.gate_on_policy.steps, 0);
  EXPECT_NE(eq3.gate_on_policy.mean, filter.gate_on_policy.mean);
}

TEST(Ceiling, DecisionsCappedAtOneStepAreThePerStepDesign) {
  // Held until the state changes, at most 1 step: a fresh random action every step, one
  // transition per step, exactly the per-step design with explore.hold_steps = 1.
  const ExperimentConfig config = LoadExperimentConfig(kSmoke, {"explore.hold_steps=1"});
  CeilingOptions capped = Small(2);
  capped.decide_at_changes = 1;
  const Ceiling a = MeasureCeiling(config, capped);
  const Ceiling b = MeasureCeiling(config, Small(2));
  ExpectSame(a.ceiling, b.ceiling);
  EXPECT_EQ(a.ceiling.frames_per_step, 1.0);
}

TEST(Ceiling, DecisionsAtStateChangesLastUntilTheCellsChange) {
  const ExperimentConfig config = LoadExperimentConfig(kSmoke);
  CeilingOptions o = Small(2);
  o.decide_at_changes = 12;
  const Ceiling c = MeasureCeiling(config, o);
  EXPECT_GT(c.ceiling.frames_per_step, 1.5);  // most steps leave both cells unchanged
  EXPECT_LE(c.ceiling.frames_per_step, 12.0);
  EXPECT_LT(c.ceiling.test_steps, MeasureCeiling(config, Small(2)).ceiling.test_steps);
}

TEST(DecisionSegmenter, DropsDecisionsThatSpanARedrawAndLabelsTheRest) {
  // Behaviour redrawn every 5 steps, decisions capped at 10. Steps 0-6 keep the cells (a decision
  // over the redraw at step 5: dropped); the cells change after step 6; a decision at step 7
  // lasts until the cells change again after step 8 (age 2 of draw 1, 2 steps long); step 9 is a
  // decision of one step that reaches the terminal cell.
  DecisionSegmenter seg(1, 10, 5, 9, true);
  std::vector<core::LabelledStep> out;
  const auto emit = [&](const core::LabelledStep& s) { out.push_back(s); };
  const auto obs = [](int ball, int opp, int b) { return core::Observation{ball, opp, b}; };
  for (int t = 0; t < 6; ++t) seg.Step(obs(1, 2, 0), 4, obs(1, 2, 0), emit);
  seg.Step(obs(1, 2, 1), 4, obs(1, 3, 1), emit);  // step 6 ends the decision begun at step 0
  EXPECT_TRUE(out.empty());
  seg.Step(obs(1, 3, 1), 7, obs(1, 3, 1), emit);                                  // step 7
  EXPECT_THROW(seg.Step(obs(1, 3, 1), 6, obs(1, 4, 1), emit), std::logic_error);  // a changed action inside a decision
  DecisionSegmenter again(1, 10, 5, 9, true);
  for (int t = 0; t < 6; ++t) again.Step(obs(1, 2, 0), 4, obs(1, 2, 0), emit);
  again.Step(obs(1, 2, 1), 4, obs(1, 3, 1), emit);
  again.Step(obs(1, 3, 1), 7, obs(1, 3, 1), emit);
  again.Step(obs(1, 3, 1), 7, obs(1, 4, 1), emit);  // step 8: the cells change
  again.Step(obs(1, 4, 1), 2, obs(1, 9, 1), emit);  // step 9: collided (terminal)
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].a, 7);
  EXPECT_EQ(out[0].age, 2);
  EXPECT_EQ(out[0].draw, 1);
  EXPECT_EQ(out[0].frames, 2);
  EXPECT_EQ(out[0].cell, 3);
  EXPECT_EQ(out[0].next_cell, 4);
  EXPECT_EQ(out[0].y, 4 * (LengthBin(10) + 1) + LengthBin(2));
  EXPECT_EQ(out[1].frames, 1);
  EXPECT_EQ(out[1].age, 4);
  EXPECT_EQ(out[1].next_cell, 9);
  EXPECT_EQ(LengthBin(1), 0);
  EXPECT_EQ(LengthBin(3), 1);
  EXPECT_EQ(LengthBin(4), 2);
  EXPECT_EQ(LengthBin(30), 4);
}

// The previous decision's action and opponent cell reach the next decision's context, a dropped
// decision (over a redraw) included: it was still the one before.
TEST(DecisionSegmenter, ThePreviousDecisionIsTheContextOfPreviousFactors) {
  const ContextDesign design{.heading_sectors = 1, .actions = 8, .cells = 10};
  DecisionSegmenter seg(1, 10, 5, 9, true, ContextList({"previous-action", "previous-cell"}, design));
  std::vector<core::LabelledStep> out;
  const auto emit = [&](const core::LabelledStep& s) { out.push_back(s); };
  const auto obs = [](int ball, int opp, int b) { return core::Observation{ball, opp, b}; };
  for (int t = 0; t < 6; ++t) seg.Step(obs(1, 2, 0), 4, obs(1, 2, 0), emit);
  seg.Step(obs(1, 2, 1), 4, obs(1, 3, 1), emit);  // dropped (spans the redraw at step 5): action 4 from cell 2
  seg.Step(obs(1, 3, 1), 7, obs(1, 4, 1), emit);  // action 7 from cell 3
  seg.Step(obs(1, 4, 1), 2, obs(1, 5, 1), emit);  // action 2 from cell 4
  ASSERT_EQ(out.size(), 2u);
  const int levels = (8 + 1) * (10 + 1);
  EXPECT_EQ(out[0].x, 3 * levels + (4 + 1) * 11 + (2 + 1)) << "after the dropped decision: action 4, cell 2";
  EXPECT_EQ(out[1].x, 4 * levels + (7 + 1) * 11 + (3 + 1));
  DecisionSegmenter first(1, 10, 5, 9, true, ContextList({"previous-action"}, design));
  first.Step(obs(1, 2, 0), 4, obs(1, 3, 0), emit);
  EXPECT_EQ(out.back().x, 2 * 9 + 0) << "an episode's first decision has none before it";
}

// The hold's age: decisions in a row before this one with its action, 0 when the action changes.
TEST(DecisionSegmenter, TheHoldAgeCountsTheDecisionsOfOneAction) {
  const ContextDesign design{.heading_sectors = 1, .actions = 8, .cells = 10};
  DecisionSegmenter seg(1, 1, 1000, 9, false, ContextList({"hold-age"}, design));  // every step a decision
  std::vector<int> ages;
  const auto emit = [&](const core::LabelledStep& s) { ages.push_back(s.x % 8); };
  const core::Observation o{1, 2, 0};
  for (int a : {3, 3, 3, 5, 5, 3}) seg.Step(o, a, o, emit);
  EXPECT_EQ(ages, (std::vector<int>{0, 1, 2, 0, 1, 0}));
}

TEST(DecisionSegmenter, ADecisionEndsWhenTheHeadingSectorChanges) {
  // 4 heading sectors (90 degrees wide, sector 0 centred on 0): the landmark drifts from 0.1 rad to
  // 1.0 rad (sector 1 from pi/4 = 0.785) while the cells stay, so the decision ends at the 4th step,
  // as the agents' DecisionClock ends it. With one sector nothing changes: it runs on to the cap.
  const auto obs = [](double bearing) {
    core::Observation o{1, 2, 0};
    o.landmark_bearing = core::Direction::FromRadians(bearing);
    return o;
  };
  const double bearings[] = {0.1, 0.3, 0.5, 0.7, 1.0, 1.0};
  for (const int sectors : {4, 1}) {
    DecisionSegmenter seg(sectors, 5, INT_MAX, 9, true);
    std::vector<core::LabelledStep> out;
    const auto emit = [&](const core::LabelledStep& s) { out.push_back(s); };
    for (int t = 0; t < 4; ++t) seg.Step(obs(bearings[t]), 3, obs(bearings[t + 1]), emit);
    if (sectors == 4) {
      ASSERT_EQ(out.size(), 1u);
      EXPECT_EQ(out[0].frames, 4);
      EXPECT_EQ(out[0].x, 2 * 4 + 0);  // context: opponent cell 2 x the start's sector 0
    } else {
      EXPECT_TRUE(out.empty());
      seg.Step(obs(bearings[4]), 3, obs(bearings[5]), emit);  // the 5th step: the cap
      ASSERT_EQ(out.size(), 1u);
      EXPECT_EQ(out[0].frames, 5);
    }
  }
}

TEST(RandomAgent, AtStateChangesHoldsUntilTheCellsChangeOrTheCap) {
  core::RandomAgent agent(9, core::DecisionRule{.every = 1, .max_hold = 3});
  core::Rng rng(5);
  core::Observation o{1, 2, 0};
  agent.Reset(o);
  const int first = agent.Act(o, rng);
  EXPECT_EQ(agent.Act(o, rng), first);  // same cells, held
  EXPECT_EQ(agent.Act(o, rng), first);
  int changes = 0;  // the cap (3) passed: a fresh draw (it may repeat the action); count fresh draws by rng use
  core::Rng probe = rng;
  agent.Act(o, rng);
  changes += rng.Next() != probe.Next();
  EXPECT_EQ(changes, 1) << "a fourth step under the cap of 3 draws again";
  core::Rng before = rng;
  o.opp_cell = 3;  // the opponent's cell changed: a fresh draw at once
  agent.Act(o, rng);
  EXPECT_NE(rng.Next(), before.Next());
}

TEST(Ceiling, HeadingContextIsTheLandmarkBearing) {
  // The landmark is the far goal's centre: every observation's landmark_bearing is its egocentric
  // bearing from the robot's pose, which the trace records after each step.
  const ExperimentConfig config = LoadExperimentConfig(kSmoke);
  core::RandomAgent agent(config.spec.Actions().Size(), 8);
  std::vector<double> bearings;
  sim::TrialOptions options;
  options.record_trace = true;
  options.on_transition = [&](const core::Observation&, int, const core::Observation& to) {
    bearings.push_back(to.landmark_bearing.Radians());
  };
  const sim::TrialResult r = sim::RunTrial(config.spec, agent, 99, options);
  ASSERT_EQ(bearings.size(), r.trace.size());
  ASSERT_GT(r.trace.size(), 10u);
  for (std::size_t t = 0; t < r.trace.size(); ++t) {
    const auto& s = r.trace[t];
    double expected =
        std::atan2(config.spec.field.length - s.robot_y, 0.5 * config.spec.field.width - s.robot_x) - s.robot_theta;
    expected = std::remainder(expected, 2 * std::numbers::pi);
    EXPECT_NEAR(std::remainder(bearings[t] - expected, 2 * std::numbers::pi), 0.0, 1e-9) << "step " << t;
  }
  EXPECT_EQ(sim::BearingSector(0.0, 8), 0);
  EXPECT_EQ(sim::BearingSector(std::numbers::pi / 4, 8), 1);
  EXPECT_EQ(sim::BearingSector(-std::numbers::pi / 4, 8), 7);
  EXPECT_EQ(sim::BearingSector(std::numbers::pi, 8), 4);
  // And the ceiling uses it: on the field the heading sectors split the contexts, so the laws
  // (and the figures) change, while the steps they rest on do not.
  CeilingOptions heading = Small(2);
  heading.heading_sectors = 4;
  const Ceiling with = MeasureCeiling(config, heading), without = MeasureCeiling(config, Small(2));
  EXPECT_EQ(with.ceiling.test_steps, without.ceiling.test_steps);
  EXPECT_NE(with.ceiling.mutual_information.raw, without.ceiling.mutual_information.raw);
}

TEST(Ceiling, HeadingAddsContextsNotInformationWhereThereIsNone) {
  // In the synthetic world the landmark bearing is always 0: one heading sector of many is ever
  // seen, so the laws and every figure are those without heading.
  const ExperimentConfig config = LoadExperimentConfig(kSynthetic);
  CeilingOptions with = Small(2);
  with.heading_sectors = 4;
  ExpectSame(MeasureCeiling(config, with).ceiling, MeasureCeiling(config, Small(2)).ceiling);
}

// The laws condition on the listed context factors and nothing else: with the heading measured but
// no factor listed, a per-step design's figures are those without heading, bit for bit (the same
// episodes, the same steps); listing heading is the default; adding its change splits the laws.
TEST(Ceiling, TheLawsContextIsTheListedFactors) {
  const ExperimentConfig config = LoadExperimentConfig(kSmoke);
  CeilingOptions heading = Small(2);
  heading.heading_sectors = 4;
  heading.decide_at_changes = 0;
  CeilingOptions none = heading, listed = heading, change = heading;
  none.context.emplace();
  listed.context = std::vector<std::string>{"heading"};
  change.context = std::vector<std::string>{"heading", "heading-change"};
  CeilingOptions without = Small(2);
  without.decide_at_changes = 0;
  const Ceiling by_default = MeasureCeiling(config, heading), plain = MeasureCeiling(config, without);
  const Ceiling bare = MeasureCeiling(config, none);
  ExpectSame(bare.ceiling, plain.ceiling);
  EXPECT_EQ(bare.context_levels, 1);
  EXPECT_EQ(by_default.context, std::vector<std::string>{"heading"});
  EXPECT_EQ(by_default.context_levels, 4);
  ExpectSame(MeasureCeiling(config, listed).ceiling, by_default.ceiling);
  const Ceiling split = MeasureCeiling(config, change);
  EXPECT_EQ(split.context_levels, 16);
  EXPECT_EQ(split.ceiling.test_steps, by_default.ceiling.test_steps);
  EXPECT_NE(split.ceiling.mutual_information.raw, by_default.ceiling.mutual_information.raw);
}

TEST(Ceiling, MemoryEstimateGrowsWithTheDesign) {
  const ExperimentConfig config = LoadExperimentConfig(kSmoke);
  CeilingOptions o = Small(2);
  const std::uint64_t base = CeilingMemory(config, o);
  o.heading_sectors = 8;
  o.decide_at_changes = 30;
  EXPECT_GT(CeilingMemory(config, o), 8 * base / 2);
  EXPECT_LT(CeilingMemory(config, o), 4ULL << 30);  // the fit blocks are capped at 1 GiB of counts
  // Honest for the test steps: at least two copies of every step a test episode can hold.
  o = Small(2);
  o.test_episodes = 1000;
  EXPECT_GE(CeilingMemory(config, o),
            2ULL * 1000 * static_cast<std::uint64_t>(config.spec.episode.max_steps) * sizeof(core::LabelledStep));
}

}  // namespace
}  // namespace mmrl::bench
