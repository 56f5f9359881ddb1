// The results store as a sweep's sink, with adaptive budgets: a stopped unit is complete when the
// trials its stop names are stored, and not before; the report's check names what is missing.
#include "app/store_sink.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "app/declared_plan.h"
#include "app/store_commands.h"
#include "bench/experiment/experiment_config.h"
#include "bench/experiment/provenance.h"

namespace mmrl::app {
namespace {

namespace fs = std::filesystem;

bench::AgentRun UnitRun(const std::string& name, int trials, std::optional<bench::SequentialStop> stop = std::nullopt) {
  bench::AgentRun run;
  run.name = name;
  for (int i = 0; i < trials; ++i) {
    sim::TrialResult t;
    t.outcome = i % 3 == 0 ? sim::Outcome::kCaught : sim::Outcome::kTimeout;
    t.steps = 50 + i;
    run.trials.push_back(t);
  }
  run.stop = stop;
  return run;
}

TEST(StoreSink, AnAdaptiveUnitIsCompleteWithTheTrialsItsStopNames) {
  const fs::path dir = fs::temp_directory_path() / ("mmrl_store_sink_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const bench::ExperimentConfig config = bench::LoadExperimentConfig(
      std::string(MMRL_SOURCE_DIR) + "/configs/smoke.yaml",
      {"eval.trials=60", "learn.seeds=2", "eval.agents=[multi-module,random]", "eval.adaptive.enabled=true",
       "eval.adaptive.baseline=random", "eval.adaptive.block=10"});
  const std::vector<bench::SweepPointConfig> points = {{0, "", {}, config}};
  bench::ResultStore store =
      bench::ResultStore::Open((dir / "r.db").string(), SweepIdentity("t", "smoke.yaml", config, points, ""));
  StoreSink sink(store, points);
  const bench::SeedPlan seeds = bench::EvaluationSeeds(config, 0);
  const bench::SequentialStop stop{"random", 0.05, 10, 20, 31.5, 7, 0, true};
  sink.SaveRun(0, 0, UnitRun("random", 60), seeds);
  sink.SaveRun(0, 0, UnitRun("multi-module", 20, stop), seeds);
  const auto loaded = sink.LoadRun(0, 0, "multi-module");
  ASSERT_TRUE(loaded.has_value());
  EXPECT_EQ(loaded->trials.size(), 20u);
  ASSERT_TRUE(loaded->stop.has_value());
  EXPECT_EQ(loaded->stop->trials, 20);
  EXPECT_DOUBLE_EQ(loaded->stop->e_value, 31.5);
  EXPECT_EQ(sink.LoadRun(0, 0, "random")->trials.size(), 60u);

  // Seed 1 cut short: the stop row and only 10 of its 20 trials stored, as a kill between the
  // unit's transactions would leave it.
  sink.SaveRun(0, 1, UnitRun("random", 60), bench::EvaluationSeeds(config, 1));
  records::AgentRecord bare;
  bare.name = "multi-module";
  store.WriteAgent(0, 1, 0, bare);
  store.WriteStop(0, 1, "multi-module", records::StopRecord{"random", 0.05, 10, 20, 31.5, 7, 0, true});
  std::vector<records::TrialRecord> ten;
  for (std::size_t i = 0; i < 10; ++i) ten.push_back({seeds.Seed(i), "timeout", false, 50, false, 0.0, 0.0});
  store.WriteTrials(0, 1, "multi-module", 0, ten);
  EXPECT_FALSE(sink.LoadRun(0, 1, "multi-module").has_value()) << "10 of the 20 trials its stop names";
  std::string missing = Unfinished(store);
  EXPECT_NE(missing.find("point 0 learning seed 1 agent multi-module: 10 of 20 trials stored"), std::string::npos)
      << missing;
  EXPECT_EQ(missing.find("learning seed 0"), std::string::npos) << "seed 0 is complete: " << missing;
  // Trials past a gap are counted, and the gap named: 19 of 20 stored, trial 10 the one missing.
  std::vector<records::TrialRecord> nine;
  for (std::size_t i = 11; i < 20; ++i) nine.push_back({seeds.Seed(i), "timeout", false, 50, false, 0.0, 0.0});
  store.WriteTrials(0, 1, "multi-module", 11, nine);
  missing = Unfinished(store);
  EXPECT_NE(missing.find("agent multi-module: 19 of 20 trials stored (trial 10 missing)"), std::string::npos)
      << missing;
  // export refuses it as report does, unless asked; then missing.csv names what is missing.
  const std::string db = (dir / "r.db").string(), csv = (dir / "csv").string();
  try {
    ExportCommand(db, csv, "", false);
    ADD_FAILURE() << "an unfinished run exported";
  } catch (const bench::StoreError& e) {
    EXPECT_NE(std::string(e.what()).find("is unfinished (point 0 learning seed 1"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("--allow-unfinished"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(csv)) << "refused before writing";
  ASSERT_EQ(ExportCommand(db, csv, "", true), 0);
  std::ifstream in(fs::path(csv) / "missing.csv");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text, "missing\npoint 0 learning seed 1 agent multi-module: 19 of 20 trials stored (trial 10 missing)\n");
  fs::remove_all(dir);
}

// What is finished is what the run's stored config declared, not what the store happens to hold:
// a run killed after two of its three agents' trials were stored, or while its second learning
// seed explored, is unfinished, and so is one whose end was never recorded.
TEST(StoreSink, TheDeclaredPlanNotTheStoredUnitsSaysWhatIsFinished) {
  const fs::path dir = fs::temp_directory_path() / ("mmrl_store_plan_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const bench::ExperimentConfig config =
      bench::LoadExperimentConfig(std::string(MMRL_SOURCE_DIR) + "/configs/smoke.yaml",
                                  {"eval.trials=30", "learn.seeds=2", "eval.agents=[one-module,oracle,random]"});
  const std::vector<bench::SweepPointConfig> points = {{0, "", {}, config}};
  bench::ResultStore store =
      bench::ResultStore::Open((dir / "r.db").string(), SweepIdentity("t", "smoke.yaml", config, points, ""));
  StoreSink sink(store, points);
  const bench::SeedPlan seeds = bench::EvaluationSeeds(config, 0);
  sink.SaveRun(0, 0, UnitRun("one-module", 30), seeds);
  sink.SaveRun(0, 0, UnitRun("oracle", 30), seeds);
  // Seed 0 holds two of three agents, seed 1 nothing: both gaps are named.
  std::string missing = Unfinished(store);
  EXPECT_NE(missing.find("point 0 learning seed 0 agent random: not stored"), std::string::npos) << missing;
  EXPECT_NE(missing.find("point 0 learning seed 1: none of its 3 agents stored"), std::string::npos) << missing;
  sink.SaveRun(0, 0, UnitRun("random", 30), seeds);
  for (const char* agent : {"one-module", "oracle", "random"})
    sink.SaveRun(0, 1, UnitRun(agent, 30), bench::EvaluationSeeds(config, 1));
  EXPECT_EQ(Unfinished(store), "every unit is stored but the run's end was not recorded");
  store.MarkEnded();
  EXPECT_EQ(Unfinished(store), "");
  // A point the run declared but never recorded (a kill between the points' rows).
  store.WriteRunInfo("points", "2");
  EXPECT_EQ(Unfinished(store), "1 of 2 points recorded");
  fs::remove_all(dir);
}

// A store written before eval.adaptive.* existed (its run's dump lacks those keys) is resumed by
// today's tool with those settings at their defaults, and refused with adaptive budgets on.
TEST(StoreSink, RunsStoredBeforeAdaptiveBudgetsResumeAtTheirDefaults) {
  const fs::path dir = fs::temp_directory_path() / ("mmrl_store_old_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string path = std::string(MMRL_SOURCE_DIR) + "/configs/smoke.yaml";
  const bench::ExperimentConfig now = bench::LoadExperimentConfig(path);
  const std::vector<bench::SweepPointConfig> points = {{0, "", {}, now}};
  bench::RunIdentity old = SweepIdentity(now.name, path, now, points, "");  // the name OpenRunStore uses
  std::string dump;
  for (std::size_t at = 0, next; at < old.config_dump.size(); at = next + 1) {
    next = old.config_dump.find('\n', at);
    const std::string line = old.config_dump.substr(at, next - at);
    if (line.rfind("eval.adaptive.", 0) != 0) dump += line + "\n";
  }
  ASSERT_NE(dump, old.config_dump);
  old.config_dump = dump;
  old.config_hash = bench::HashText(dump);
  const std::string db = (dir / "old.db").string();
  { bench::ResultStore::Open(db, old); }
  EXPECT_TRUE(OpenRunStore(db, now, path, {}).Resumed()) << "the new keys at their defaults: the same run";
  std::string refused;
  try {
    const bench::ExperimentConfig on = bench::LoadExperimentConfig(path, {"eval.adaptive.enabled=true"});
    OpenRunStore(db, on, path, {"eval.adaptive.enabled=true"});
  } catch (const bench::StoreError& e) {
    refused = e.what();
  }
  EXPECT_NE(refused.find("eval.adaptive.enabled: (absent) -> true"), std::string::npos) << refused;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace mmrl::app
