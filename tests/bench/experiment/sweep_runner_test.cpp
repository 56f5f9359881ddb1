// The sweep runner: stages cached by the settings they read, results equal to running each point
// alone, and a resumed sweep that reads finished units back instead of running them.
#include "bench/experiment/sweep_runner.h"

#include <gtest/gtest.h>

#include <map>
#include <tuple>

#include "bench/experiment/agent_registry.h"
#include "bench/runner/batch_runner.h"

namespace mmrl::bench {
namespace {

ExperimentConfig Small(const std::vector<std::string>& more = {}) {
  std::vector<std::string> o = {"explore.episodes=120", "explore.heldout_episodes=20", "eval.trials=40",
                                "learn.seeds=2", "eval.agents=[multi-module,one-module,fixed-stop,shuffled-gate]"};
  o.insert(o.end(), more.begin(), more.end());
  return LoadExperimentConfig(std::string(MMRL_SOURCE_DIR) + "/configs/smoke.yaml", o);
}

std::vector<SweepPointConfig> GatePoints() {
  std::vector<SweepPointConfig> points;
  int index = 0;
  for (const char* lambda : {"5", "40"}) {
    for (const char* window : {"4", "20"}) {
      const std::vector<std::string> o = {std::string("gate.lambda=") + lambda, std::string("gate.window=") + window};
      points.push_back({index++, o[0] + "," + o[1], o, Small(o)});
    }
  }
  return points;
}

// A store in memory: what the SQLite store does, minus the file.
class MemoryStore : public SweepStore {
 public:
  std::optional<AgentRun> LoadRun(int point, int seed, const std::string& agent) override {
    const auto it = runs.find({point, seed, agent});
    if (it == runs.end()) return std::nullopt;
    return it->second;
  }
  void SaveRun(int point, int seed, const AgentRun& run, const SeedPlan&) override {
    ++saves;
    runs[{point, seed, run.name}] = run;
  }
  std::optional<LearnSeedResult> LoadSeed(int point, int seed) override {
    const auto it = seeds.find({point, seed});
    if (it == seeds.end()) return std::nullopt;
    return it->second;
  }
  void SaveSeed(int point, const LearnSeedResult& seed) override { seeds[{point, seed.index}] = seed; }
  std::optional<std::string> LoadBlob(int seed, const std::string& key) override {
    const auto it = blobs.find({seed, key});
    if (it == blobs.end()) return std::nullopt;
    return it->second;
  }
  void SaveBlob(int seed, const std::string& key, const std::string& bytes) override { blobs[{seed, key}] = bytes; }
  void SaveTrace(int point, int seed, const std::string& agent, int trial, const sim::TrialResult& traced) override {
    traces[{point, seed, agent + "#" + std::to_string(trial)}] = traced;
  }

  std::map<std::tuple<int, int, std::string>, sim::TrialResult> traces;
  std::map<std::pair<int, std::string>, std::string> blobs;
  std::map<std::tuple<int, int, std::string>, AgentRun> runs;
  std::map<std::pair<int, int>, LearnSeedResult> seeds;
  int saves = 0;
};

TEST(SweepRunner, StageKeysFollowTheSettingsEachStageReads) {
  const ExperimentConfig a = Small(), gate = Small({"gate.lambda=5"}), model = Small({"model.prior=2"}),
                         speed = Small({"opponent.speed=0.5"}), named = Small({"name=other"});
  EXPECT_EQ(StageKey(a, Stage::kExplore), StageKey(gate, Stage::kExplore));
  EXPECT_EQ(StageKey(a, Stage::kLearn), StageKey(gate, Stage::kLearn));
  EXPECT_NE(StageKey(a, Stage::kEvaluate, true), StageKey(gate, Stage::kEvaluate, true));
  EXPECT_EQ(StageKey(a, Stage::kEvaluate, false), StageKey(gate, Stage::kEvaluate, false));
  EXPECT_EQ(StageKey(a, Stage::kExplore), StageKey(model, Stage::kExplore));
  EXPECT_NE(StageKey(a, Stage::kLearn), StageKey(model, Stage::kLearn));
  EXPECT_NE(StageKey(a, Stage::kExplore), StageKey(speed, Stage::kExplore));
  EXPECT_EQ(StageKey(a, Stage::kEvaluate), StageKey(named, Stage::kEvaluate)) << "the name changes no result";
}

TEST(SweepRunner, LearnsOncePerSeedAndMatchesEachPointRunAlone) {
  const auto points = GatePoints();
  MemoryStore store;
  const SweepResult sweep = RunSweep(points, "smoke.yaml", {2, false}, &store);
  EXPECT_EQ(sweep.counts.explored, 2);  // one exploration per learning seed for all four points
  EXPECT_EQ(sweep.counts.explore_reused, 2 * 3);
  EXPECT_EQ(sweep.counts.learned, 2);
  // Per seed: multi-module and shuffled-gate at each of 4 points, one-module and fixed-stop once.
  EXPECT_EQ(sweep.counts.evaluated, 2 * (4 * 2 + 2));
  EXPECT_EQ(sweep.counts.eval_reused, 2 * 3 * 2);
  EXPECT_EQ(store.saves, 4 * 2 * 4);
  // Every point's results are those of running that point alone.
  for (const int p : {0, 3}) {
    const ExperimentResult alone = RunExperiment(points[p].config, "smoke.yaml", {2, false});
    for (int k = 0; k < 2; ++k) {
      for (std::size_t a = 0; a < alone.seeds[k].agents.size(); ++a) {
        EXPECT_EQ(HashResults(sweep.points[p].seeds[k].agents[a].trials), HashResults(alone.seeds[k].agents[a].trials))
            << "point " << p << " seed " << k << " " << alone.seeds[k].agents[a].name;
      }
      EXPECT_EQ(sweep.points[p].seeds[k].explored_transitions, alone.seeds[k].explored_transitions);
    }
  }
  // Evaluation settings of a point apply although its learned system is shared.
  std::vector<SweepPointConfig> held = {points[0], points[0]};
  held[1].index = 1;
  held[1].overrides.push_back("eval.decision_steps=4");
  held[1].config = Small({"gate.lambda=5", "gate.window=4", "eval.decision_steps=4"});
  const SweepResult h = RunSweep(held, "smoke.yaml", {2, false});
  EXPECT_EQ(h.counts.learned, 2);
  EXPECT_NE(HashResults(h.points[0].seeds[0].agents[1].trials), HashResults(h.points[1].seeds[0].agents[1].trials))
      << "decision_steps is read at evaluation";
  // Gate settings matter to the gated agent.
  EXPECT_NE(HashResults(sweep.points[0].seeds[0].agents[0].trials),
            HashResults(sweep.points[3].seeds[0].agents[0].trials));
}

TEST(SweepRunner, TracesTheFirstTrialsOfEveryGatedUnit) {
  const auto points = GatePoints();
  MemoryStore store;
  const SweepResult sweep = RunSweep(points, "smoke.yaml", {2, false}, &store, 3);
  EXPECT_EQ(sweep.counts.traces, 4 * 2 * 3) << "multi-module only: 4 points x 2 seeds x 3 trials";
  EXPECT_EQ(store.traces.size(), 4u * 2 * 3);
  for (const auto& [key, traced] : store.traces) {
    const int trial = std::stoi(std::get<2>(key).substr(std::get<2>(key).find('#') + 1));
    const sim::TrialResult& ran = sweep.points[std::get<0>(key)].seeds[std::get<1>(key)].agents[0].trials[trial];
    EXPECT_EQ(traced.steps, ran.steps) << "the traced trial is the trial that ran";
    EXPECT_EQ(traced.outcome, ran.outcome);
    ASSERT_EQ(static_cast<int>(traced.trace.size()), traced.steps);
    EXPECT_EQ(traced.trace.back().gates.size(), 3u) << "the gates of every module";
  }
  EXPECT_EQ(RunSweep(points, "smoke.yaml", {2, false}, nullptr, 3).counts.traces, 0) << "nowhere to store them";
}

TEST(SweepRunner, ResumeReadsFinishedUnitsBackAndGivesTheSameResults) {
  const auto points = GatePoints();
  MemoryStore full;
  const SweepResult first = RunSweep(points, "smoke.yaml", {2, false}, &full);
  // An interrupted sweep: everything of seed 0 stored, of seed 1 only point 0's gated agent.
  MemoryStore partial;
  for (const auto& [key, run] : full.runs) {
    if (std::get<1>(key) == 0 || (std::get<0>(key) == 0 && std::get<2>(key) == "multi-module")) partial.runs[key] = run;
  }
  for (const auto& [key, seed] : full.seeds) {
    if (key.second == 0) partial.seeds[key] = seed;
  }
  const SweepResult resumed = RunSweep(points, "smoke.yaml", {1, false}, &partial);
  EXPECT_EQ(resumed.counts.eval_resumed, 4 * 4 + 1);
  EXPECT_EQ(resumed.counts.explored, 1) << "seed 0 is complete: nothing of it is explored again";
  EXPECT_EQ(full.blobs.size(), 2u * 2) << "each learning seed's fitted and held-out experience";
  // With the explored experience stored, a resumed seed is not explored again, and gives the same.
  MemoryStore with_blobs = partial;
  with_blobs.runs.clear();
  with_blobs.seeds.clear();
  with_blobs.blobs = full.blobs;
  const SweepResult from_blobs = RunSweep(points, "smoke.yaml", {2, false}, &with_blobs);
  EXPECT_EQ(from_blobs.counts.explored, 0);
  EXPECT_EQ(from_blobs.counts.explore_resumed, 2);
  EXPECT_EQ(HashResults(from_blobs.points[3].seeds[1].agents[0].trials),
            HashResults(first.points[3].seeds[1].agents[0].trials));
  for (std::size_t p = 0; p < points.size(); ++p) {
    for (int k = 0; k < 2; ++k) {
      for (std::size_t a = 0; a < first.points[p].seeds[k].agents.size(); ++a) {
        EXPECT_EQ(HashResults(resumed.points[p].seeds[k].agents[a].trials),
                  HashResults(first.points[p].seeds[k].agents[a].trials))
            << p << " " << k << " " << a;
      }
    }
  }
  EXPECT_EQ(partial.runs.size(), full.runs.size()) << "the resumed sweep stored every missing unit";
}

// Adaptive budgets: the gated agents stop a learning seed's trials at the first block whose
// e-value against the baseline reaches 1/alpha; the trials they ran are the first trials of the
// full run, unchanged; the other agents run everything; a single run stops at the same trials.
std::vector<SweepPointConfig> AdaptivePoints(
    bool adaptive, const std::string& baseline = "random", const std::string& alpha = "0.05",
    const std::string& agents = "[multi-module,random,one-module,likelihood-gate]") {
  std::vector<SweepPointConfig> points;
  int index = 0;
  for (const char* window : {"4", "20"}) {
    std::vector<std::string> o = {std::string("gate.window=") + window,
                                  "eval.trials=60",
                                  "eval.agents=" + agents,
                                  std::string("eval.adaptive.enabled=") + (adaptive ? "true" : "false"),
                                  "eval.adaptive.baseline=" + baseline,
                                  "eval.adaptive.block=10",
                                  "eval.adaptive.alpha=" + alpha};
    points.push_back({index++, o[0], o, Small(o)});
  }
  return points;
}

// Checks every gated unit of `sweep` against the rule, recomputed from its trials and those of
// the baseline (agent index `b`) at the same trial indices; counts the stops.
struct StopCounts {
  int early = 0, ran_out = 0, baseline_won_pairs = 0;
};
StopCounts CheckStops(const SweepResult& sweep, std::size_t b) {
  StopCounts n;
  for (const auto& point : sweep.points) {
    for (const auto& seed : point.seeds) {
      const AgentRun& baseline = seed.agents[b];
      EXPECT_EQ(baseline.trials.size(), 60u);
      EXPECT_FALSE(baseline.stop.has_value()) << "the baseline runs in full";
      for (const auto& run : seed.agents) {
        if (!DependsOnGate(run.name)) {
          EXPECT_FALSE(run.stop.has_value()) << run.name << " does not read the gate";
          EXPECT_EQ(run.trials.size(), 60u);
          continue;
        }
        EXPECT_TRUE(run.stop.has_value()) << run.name;
        if (!run.stop) continue;
        const SequentialStop& stop = *run.stop;
        EXPECT_EQ(static_cast<int>(run.trials.size()), stop.trials);
        EXPECT_EQ(stop.baseline, baseline.name);
        // Not decided at any earlier block; decided at the last one unless the budget ran out.
        PairedEProcess e;
        for (int t = 0; t < stop.trials; ++t) {
          e.Add(run.trials[t].Success(), baseline.trials[t].Success());
          if ((t + 1) % 10 == 0 && t + 1 < stop.trials) EXPECT_FALSE(e.Decided(0.05)) << run.name << " at " << t + 1;
        }
        EXPECT_EQ(e.AgentWins(), stop.agent_wins) << "paired with the baseline's trial of the same index";
        EXPECT_EQ(e.BaselineWins(), stop.baseline_wins);
        EXPECT_DOUBLE_EQ(e.E(), stop.e_value);
        EXPECT_EQ(e.Decided(0.05), stop.decided);
        EXPECT_TRUE(stop.decided || stop.trials == 60);
        n.early += stop.decided && stop.trials < 60;
        n.ran_out += !stop.decided;
        n.baseline_won_pairs += static_cast<int>(stop.baseline_wins);
      }
    }
  }
  return n;
}

TEST(SweepRunner, AdaptiveUnitsStopAtTheFirstDecidedBlockOnTheFullRunsTrials) {
  MemoryStore store;
  const SweepResult adaptive = RunSweep(AdaptivePoints(true), "smoke.yaml", {2, false}, &store);
  const SweepResult full = RunSweep(AdaptivePoints(false), "smoke.yaml", {2, false});
  const StopCounts n = CheckStops(adaptive, 1);
  EXPECT_GT(n.early, 0) << "some gated unit beats random decisively within 60 trials";
  EXPECT_LT(adaptive.counts.trials_run, full.counts.trials_run);
  for (std::size_t p = 0; p < 2; ++p) {
    for (int k = 0; k < 2; ++k) {
      for (const std::size_t a : {0u, 2u, 3u}) {  // stopped or not, the first trials of the full run
        const std::vector<sim::TrialResult>& ran = adaptive.points[p].seeds[k].agents[a].trials;
        const std::vector<sim::TrialResult>& whole = full.points[p].seeds[k].agents[a].trials;
        const std::vector<sim::TrialResult> prefix(whole.begin(), whole.begin() + static_cast<long>(ran.size()));
        EXPECT_EQ(HashResults(ran), HashResults(prefix)) << p << " " << k << " " << a;
      }
    }
  }
  // One point alone (mmrl run), on one thread instead of two, stops at the same trials.
  const ExperimentResult alone = RunExperiment(AdaptivePoints(true)[1].config, "smoke.yaml", {1, false});
  for (int k = 0; k < 2; ++k) {
    for (std::size_t a = 0; a < 4; ++a) {
      EXPECT_EQ(HashResults(alone.seeds[k].agents[a].trials), HashResults(adaptive.points[1].seeds[k].agents[a].trials))
          << a;
    }
  }
  // A rule that can never be met (1/alpha beyond any e-value 60 trials can reach) runs everything.
  const SweepResult strict = RunSweep(AdaptivePoints(true, "random", "1e-30"), "smoke.yaml", {2, false});
  for (const auto& seed : strict.points[0].seeds) {
    EXPECT_EQ(seed.agents[0].trials.size(), 60u);
    EXPECT_FALSE(seed.agents[0].stop->decided);
  }
  EXPECT_EQ(strict.counts.trials_run, full.counts.trials_run);
}

// Against one-module (which succeeds about as often) both sides win discordant pairs, so the
// e-value's pairing with the baseline's trials is checked where a wrong index would show.
TEST(SweepRunner, AdaptiveStopsPairEachTrialWithTheBaselinesTrialOfTheSameIndex) {
  const StopCounts n = CheckStops(RunSweep(AdaptivePoints(true, "one-module"), "smoke.yaml", {2, false}), 2);
  EXPECT_GT(n.baseline_won_pairs, 0);
  EXPECT_GT(n.ran_out, 0);
}

// A control that replays multi-module's module runs needs the whole run's pool: with it listed,
// multi-module and the control run in full, while the other gated agents still stop; one sweep
// has one stopping rule.
TEST(SweepRunner, AdaptiveBudgetsKeepTheShuffledControlsPoolAndOneRulePerSweep) {
  const SweepResult s =
      RunSweep(AdaptivePoints(true, "random", "0.05", "[multi-module,random,likelihood-gate,shuffled-gate]"),
               "smoke.yaml", {2, false});
  const SweepResult full =
      RunSweep(AdaptivePoints(false, "random", "0.05", "[multi-module,random,likelihood-gate,shuffled-gate]"),
               "smoke.yaml", {2, false});
  for (std::size_t p = 0; p < 2; ++p) {
    for (int k = 0; k < 2; ++k) {
      const auto& agents = s.points[p].seeds[k].agents;
      EXPECT_FALSE(agents[0].stop.has_value());
      EXPECT_FALSE(agents[3].stop.has_value());
      EXPECT_TRUE(agents[2].stop.has_value()) << "likelihood-gate still stops";
      EXPECT_EQ(HashResults(agents[3].trials), HashResults(full.points[p].seeds[k].agents[3].trials));
    }
  }
  for (const std::string change : {"eval.adaptive.alpha=0.01", "eval.adaptive.block=20",
                                   "eval.adaptive.baseline=one-module", "eval.adaptive.enabled=false"}) {
    std::vector<SweepPointConfig> mixed = AdaptivePoints(true);
    std::vector<std::string> o = mixed[1].overrides;
    o.push_back(change);
    mixed[1].config = Small(o);
    EXPECT_THROW(CheckSweepPoints(mixed, {2, false}), std::invalid_argument) << change;
    EXPECT_THROW(RunSweep(mixed, "smoke.yaml", {2, false}), std::invalid_argument) << change;
  }
}

// Whether multi-module stops early depends on the other agents listed (a shuffled-gate keeps it
// whole), so points that differ in eval.agents do not share its evaluation, in either order.
TEST(SweepRunner, AdaptiveEvaluationsAreSharedOnlyUnderTheSameBudgetRule) {
  const auto point = [](int index, const std::string& agents) {
    std::vector<std::string> o = {"eval.trials=60", "eval.agents=" + agents, "eval.adaptive.enabled=true",
                                  "eval.adaptive.baseline=random", "eval.adaptive.block=10"};
    return SweepPointConfig{index, agents, o, Small(o)};
  };
  const std::string without = "[multi-module,random,likelihood-gate]",
                    with = "[multi-module,random,likelihood-gate,shuffled-gate]";
  const SweepResult alone = RunSweep({point(0, with)}, "smoke.yaml", {2, false});
  for (const bool with_first : {false, true}) {
    const std::vector<SweepPointConfig> points =
        with_first ? std::vector{point(0, with), point(1, without)} : std::vector{point(0, without), point(1, with)};
    const SweepResult s = RunSweep(points, "smoke.yaml", {2, false});
    const std::size_t w = with_first ? 0 : 1;
    bool stopped_somewhere = false;
    for (int k = 0; k < 2; ++k) {
      const auto& kept = s.points[w].seeds[k].agents;
      EXPECT_FALSE(kept[0].stop.has_value()) << "multi-module stays whole beside shuffled-gate";
      EXPECT_EQ(kept[0].trials.size(), 60u);
      EXPECT_EQ(HashResults(kept[3].trials), HashResults(alone.points[0].seeds[k].agents[3].trials))
          << "shuffled-gate replays the whole run's pool";
      const auto& free = s.points[1 - w].seeds[k].agents;
      ASSERT_TRUE(free[0].stop.has_value()) << "without shuffled-gate multi-module runs with its budget";
      stopped_somewhere |= free[0].stop->trials < 60;
    }
    EXPECT_TRUE(stopped_somewhere) << "so the two points really differ in multi-module's trials";
  }
}

// Job-array shards: every unit belongs to exactly one shard (an exploration to each shard whose
// learned systems need it), and the shards' stores together hold the unsharded sweep's results.
class ShardStore : public MemoryStore {
 public:
  explicit ShardStore(const ShardShare& share) : share_(share) {}
  bool Claim(const UnitKey& unit) override { return share_.Owns(unit); }

 private:
  const ShardShare& share_;
};

TEST(SweepRunner, ShardsSplitTheUnitsAndTogetherGiveTheUnshardedResults) {
  std::vector<SweepPointConfig> points;
  int index = 0;
  for (const char* prior : {"0.5", "2"}) {
    for (const char* lambda : {"5", "40"}) {
      const std::vector<std::string> o = {std::string("model.prior=") + prior, std::string("gate.lambda=") + lambda};
      points.push_back({index++, o[0] + "," + o[1], o, Small(o)});
    }
  }
  MemoryStore whole;
  RunSweep(points, "smoke.yaml", {2, false}, &whole);
  const int n = 3;
  std::map<std::tuple<int, int, std::string>, AgentRun> joined;
  std::map<std::pair<int, int>, int> seed_records;
  long explored = 0;
  int systems = 0;
  for (int i = 0; i < n; ++i) {
    const ShardShare share(points, i, n);
    EXPECT_EQ(share.Systems(), 2 * 2) << "2 learning seeds x 2 model.prior values";
    systems += share.Owned();
    ShardStore shard(share);
    explored += RunSweep(points, "smoke.yaml", {2, false}, &shard).counts.explored;
    for (const auto& [key, run] : shard.runs) {
      EXPECT_TRUE(joined.emplace(key, run).second) << "a unit in two shards";
    }
    for (const auto& [key, seed] : shard.seeds) ++seed_records[key];
  }
  EXPECT_EQ(systems, 4) << "every learned system in exactly one shard";
  EXPECT_EQ(explored, 4) << "each shard explores only the seeds its systems need: 2 seeds, 2 shards need each";
  ASSERT_EQ(joined.size(), whole.runs.size());
  for (const auto& [key, run] : whole.runs) {
    EXPECT_EQ(HashResults(joined.at(key).trials), HashResults(run.trials)) << std::get<2>(key);
  }
  EXPECT_EQ(seed_records.size(), whole.seeds.size());
  for (const auto& [key, count] : seed_records) EXPECT_EQ(count, 1) << "a learning record stored by one shard";
  EXPECT_THROW(ShardShare(points, 3, 3), std::invalid_argument);
  EXPECT_THROW(ShardShare(points, 0, 0), std::invalid_argument);
}

}  // namespace
}  // namespace mmrl::bench

namespace mmrl::bench {
namespace {

// A supervised and a self-assigning point share one exploration (assignment is learning's
// setting); the self point stores the exploration's order beside its counts, and a resumed sweep
// reads it back (or explores again when it is missing) to the same results.
TEST(SweepRunner, SelfAssigningPointsShareTheExplorationAndResumeFromItsStream) {
  auto synthetic = [](std::vector<std::string> o) {
    for (const char* s : {"explore.episodes=400", "explore.heldout_episodes=20", "eval.trials=60", "learn.seeds=2",
                          "eval.agents=[multi-module,one-module,self-assignment]", "learn.assignment=self"}) {
      o.insert(o.begin(), s);
    }
    return LoadExperimentConfig(std::string(MMRL_SOURCE_DIR) + "/configs/synthetic.yaml", o);
  };
  ExperimentConfig supervised = synthetic({"eval.agents=[multi-module,one-module]", "learn.assignment=supervised"});
  std::vector<SweepPointConfig> points = {{0, "supervised", {}, supervised}, {1, "self", {}, synthetic({})}};
  EXPECT_EQ(StageKey(points[0].config, Stage::kExplore), StageKey(points[1].config, Stage::kExplore));
  EXPECT_NE(StageKey(points[0].config, Stage::kLearn), StageKey(points[1].config, Stage::kLearn));
  // The rule's settings are read by a self point's learning only.
  EXPECT_EQ(StageKey(supervised, Stage::kLearn),
            StageKey(synthetic({"eval.agents=[multi-module,one-module]", "learn.assignment=supervised",
                                "learn.self.hazard=0.1"}),
                     Stage::kLearn));
  EXPECT_NE(StageKey(points[1].config, Stage::kLearn), StageKey(synthetic({"learn.self.hazard=0.1"}), Stage::kLearn));
  MemoryStore store;
  const SweepResult first = RunSweep(points, "synthetic.yaml", {2, false}, &store);
  EXPECT_EQ(first.counts.explored, 2) << "one exploration per learning seed serves both points";
  EXPECT_EQ(first.counts.explore_reused, 2);
  const std::string key = ExperienceKey(points[1].config);
  ASSERT_TRUE(store.blobs.count({0, key + " stream"})) << "the self point stored the episodes' order";
  const auto& a = first.points[1].seeds[0].self_assignment;
  ASSERT_TRUE(a);
  EXPECT_EQ(a->modules, 3);
  EXPECT_FALSE(first.points[0].seeds[0].self_assignment);
  const ExperimentResult alone = RunExperiment(points[1].config, "synthetic.yaml", {2, false});
  EXPECT_EQ(HashResults(first.points[1].seeds[1].agents[2].trials), HashResults(alone.seeds[1].agents[2].trials));
  // Resumed with the trials gone: the exploration is read back with its stream, nothing explored.
  MemoryStore resumed = store;
  resumed.runs.clear();
  resumed.seeds.clear();
  const SweepResult again = RunSweep(points, "synthetic.yaml", {2, false}, &resumed);
  EXPECT_EQ(again.counts.explored, 0);
  EXPECT_EQ(HashResults(again.points[1].seeds[1].agents[2].trials), HashResults(alone.seeds[1].agents[2].trials));
  // Without the stream stored: explored again, the same results.
  MemoryStore lost = resumed;
  lost.runs.clear();
  lost.seeds.clear();
  lost.blobs.erase({0, key + " stream"});
  lost.blobs.erase({1, key + " stream"});
  const SweepResult rerun = RunSweep(points, "synthetic.yaml", {2, false}, &lost);
  EXPECT_EQ(rerun.counts.explored, 2);
  EXPECT_EQ(HashResults(rerun.points[1].seeds[0].agents[2].trials), HashResults(alone.seeds[0].agents[2].trials));
}

}  // namespace
}  // namespace mmrl::bench
