// The whole pipeline on a small config: the report's numbers must follow from its stored
// per-trial results, and a rerun at another thread count must give the same trials.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <fmt/format.h>

#include "app/run_record.h"
#include "bench/experiment/experiment.h"
#include "bench/runner/batch_runner.h"
#include "reports/report_writer.h"
#include "reports/subprocess.h"
#include "reports/summary.h"

namespace mmrl::reports {
namespace {

namespace fs = std::filesystem;

struct Stored {
  std::map<std::string, long> successes, trials;
  std::map<long, std::map<std::string, bool>> by_trial;
};

Stored ReadTrialsCsv(const fs::path& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "agent,trial,seed,outcome,steps,collided,final_ball_distance,final_opponent_distance");
  Stored s;
  while (std::getline(in, line)) {
    std::stringstream row(line);
    std::string agent, trial, seed, outcome;
    std::getline(row, agent, ',');
    std::getline(row, trial, ',');
    std::getline(row, seed, ',');
    std::getline(row, outcome, ',');
    ++s.trials[agent];
    s.successes[agent] += outcome == "caught";
    s.by_trial[std::stol(trial)][agent] = outcome == "caught";
  }
  return s;
}

TEST(EndToEnd, ReportNumbersFollowFromTheStoredTrials) {
  // The figures need Debian's matplotlib (scripts/setup.sh installs it): say so plainly if absent.
  const ProgramResult probe = RunProgram({"/usr/bin/python3", "-c", "import matplotlib"});
  ASSERT_EQ(probe.exit_code, 0) << "/usr/bin/python3 cannot import matplotlib, so no figures can be drawn: run "
                                   "./scripts/setup.sh (it installs python3-matplotlib). Output: " << probe.output;
  const std::string config_path = std::string(MMRL_SOURCE_DIR) + "/configs/smoke.yaml";
  const bench::ExperimentConfig config =
      bench::LoadExperimentConfig(config_path, {"explore.episodes=300", "eval.trials=120"});
  const bench::ExperimentResult result = bench::RunExperiment(config, config_path, {2, false});
  const fs::path dir = fs::path(MMRL_BINARY_DIR) / "tests_out" / "end_to_end";
  fs::remove_all(dir);
  const RunRecord record = app::ToRecord(result);
  const ReportFiles files = WriteReport(record, Summarise(record), dir.string());
  EXPECT_TRUE(files.figures) << files.figure_message;
  for (const char* f : {"report.md", "report.html", "summary.json", "trials.csv", "fig5_paths.png", "fig6_gates.png",
                        "success_rates.png"}) {
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  }

  const Stored stored = ReadTrialsCsv(dir / "trials.csv");
  const YAML::Node summary = YAML::LoadFile((dir / "summary.json").string());  // JSON is YAML
  ASSERT_EQ(summary["agents"].size(), 4u);
  for (const auto& a : summary["agents"]) {
    const std::string name = a["agent"].as<std::string>();
    const long k = a["successes"].as<long>(), n = a["trials"].as<long>();
    EXPECT_EQ(n, 120);
    EXPECT_EQ(k, stored.successes.at(name)) << name;
    EXPECT_EQ(n, stored.trials.at(name)) << name;
    EXPECT_NEAR(a["rate"].as<double>(), static_cast<double>(k) / n, 1e-6);
    const Interval w = Wilson(k, n);
    EXPECT_NEAR(a["wilson95"][0].as<double>(), w.lo, 1e-6);
    EXPECT_NEAR(a["wilson95"][1].as<double>(), w.hi, 1e-6);
  }
  const YAML::Node c = summary["comparisons"][0];
  ASSERT_EQ(c["a"].as<std::string>(), "multi-module");
  PairedCounts pairs;
  for (const auto& [trial, outcomes] : stored.by_trial) {
    const bool a = outcomes.at("multi-module"), b = outcomes.at("one-module");
    (a && b ? pairs.both : a ? pairs.a_only : b ? pairs.b_only : pairs.neither)++;
  }
  EXPECT_EQ(c["pairs"]["a_only"].as<long>(), pairs.a_only);
  EXPECT_EQ(c["pairs"]["b_only"].as<long>(), pairs.b_only);
  EXPECT_NEAR(c["mcnemar_p"].as<double>(), McNemarExact(pairs), 1e-6);
  EXPECT_NEAR(c["difference"].as<double>(), static_cast<double>(pairs.a_only - pairs.b_only) / 120, 1e-6);
  EXPECT_EQ(summary["config_hash"].as<std::string>().size(), 16u);
  EXPECT_EQ(summary["seed"].as<std::uint64_t>(), config.seed);

  // The random agent is far below the learned ones, which learned something.
  EXPECT_EQ(stored.successes.at("random"), 0);
  EXPECT_GT(stored.successes.at("oracle"), 12);  // > 10% after only 300 exploration episodes

  // The report names the run it came from.
  std::ifstream md(dir / "report.md");
  const std::string text((std::istreambuf_iterator<char>(md)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find(result.revision), std::string::npos);
  EXPECT_NE(text.find("Fisher's exact p = 0.155"), std::string::npos) << "the paper's own test, computed";
  EXPECT_EQ(summary["threads"].as<int>(), 2);
  EXPECT_NE(text.find(fmt::format("{:016x}", result.config_hash)), std::string::npos);

  // Same config and seed at one thread: the same trials, bit for bit.
  const bench::ExperimentResult again = bench::RunExperiment(config, config_path, {1, false});
  for (std::size_t i = 0; i < result.agents.size(); ++i) {
    EXPECT_EQ(bench::HashResults(result.agents[i].trials), bench::HashResults(again.agents[i].trials))
        << result.agents[i].name;
  }
}

}  // namespace
}  // namespace mmrl::reports
