// The whole pipeline on a small config with two learning seeds: the report's numbers must follow
// from its stored per-trial results, and a rerun at another thread count (and with fewer learning
// seeds) must give the same trials.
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

using SeedAgent = std::pair<int, std::string>;

struct Stored {
  std::map<SeedAgent, long> successes, trials;
  std::map<std::pair<int, long>, std::map<std::string, bool>> by_trial;  // (learn seed, trial) -> agent -> success
};

Stored ReadTrialsCsv(const fs::path& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "learn_seed,agent,trial,seed,outcome,steps,collided,final_ball_distance,final_opponent_distance");
  Stored s;
  while (std::getline(in, line)) {
    std::stringstream row(line);
    std::string learn, agent, trial, seed, outcome;
    std::getline(row, learn, ',');
    std::getline(row, agent, ',');
    std::getline(row, trial, ',');
    std::getline(row, seed, ',');
    std::getline(row, outcome, ',');
    const SeedAgent key{std::stoi(learn), agent};
    ++s.trials[key];
    s.successes[key] += outcome == "caught";
    s.by_trial[{key.first, std::stol(trial)}][agent] = outcome == "caught";
  }
  return s;
}

const std::vector<std::string> kAgents = {"multi-module", "one-module", "oracle",       "random",
                                          "fixed-stop",   "fixed-left", "shuffled-gate"};

TEST(EndToEnd, ReportNumbersFollowFromTheStoredTrials) {
  // The figures need Debian's matplotlib (scripts/setup.sh installs it): say so plainly if absent.
  const ProgramResult probe = RunProgram({"/usr/bin/python3", "-c", "import matplotlib"});
  ASSERT_EQ(probe.exit_code, 0) << "/usr/bin/python3 cannot import matplotlib, so no figures can be drawn: run "
                                   "./scripts/setup.sh (it installs python3-matplotlib). Output: "
                                << probe.output;
  const std::string config_path = std::string(MMRL_SOURCE_DIR) + "/configs/smoke.yaml";
  const bench::ExperimentConfig config = bench::LoadExperimentConfig(
      config_path, {"explore.episodes=300", "explore.heldout_episodes=60", "eval.trials=120", "learn.seeds=2",
                    "eval.agents=[multi-module,one-module,oracle,random,fixed-stop,fixed-left,shuffled-gate]"});
  const bench::ExperimentResult result = bench::RunExperiment(config, config_path, {2, false});
  const fs::path dir = fs::path(MMRL_BINARY_DIR) / "tests_out" / "end_to_end";
  fs::remove_all(dir);
  const RunRecord record = app::ToRecord(result);
  const Summary summarised = Summarise(record);
  const ReportFiles files = WriteReport(record, summarised, dir.string());
  EXPECT_TRUE(files.figures) << files.figure_message;
  for (const char* f : {"report.md", "report.html", "summary.json", "trials.csv", "survival.csv", "fig5_paths.png",
                        "fig6_gates.png", "success_rates.png", "contrasts.png", "latency_survival.png"}) {
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  }

  const Stored stored = ReadTrialsCsv(dir / "trials.csv");
  const YAML::Node summary = YAML::LoadFile((dir / "summary.json").string());  // JSON is YAML
  ASSERT_EQ(summary["learn_seeds"].as<int>(), 2);
  ASSERT_EQ(summary["agents"].size(), kAgents.size());
  for (const auto& a : summary["agents"]) {
    const std::string name = a["agent"].as<std::string>();
    long k = 0, n = 0;
    for (int seed = 0; seed < 2; ++seed) {
      const long ks = stored.successes.at({seed, name}), ns = stored.trials.at({seed, name});
      EXPECT_EQ(ns, 120) << name;
      EXPECT_NEAR(a["seed_rates"][seed].as<double>(), static_cast<double>(ks) / ns, 1e-6) << name;
      k += ks;
      n += ns;
    }
    EXPECT_EQ(a["successes"].as<long>(), k) << name;
    EXPECT_EQ(a["trials"].as<long>(), n) << name;
    EXPECT_NEAR(a["rate"].as<double>(), static_cast<double>(k) / n, 1e-6);  // equal trials per seed
    const Interval w = Wilson(k, n);
    EXPECT_NEAR(a["wilson95"][0].as<double>(), w.lo, 1e-6);
    const std::vector<double> rates = {a["seed_rates"][0].as<double>(), a["seed_rates"][1].as<double>()};
    const MeanInterval t = StudentT(rates);
    EXPECT_NEAR(a["seed_ci95"][0].as<double>(), std::max(0.0, t.ci.lo), 1e-5) << name;
  }

  // The declared contrast multi - one: per-seed paired differences from the stored trials.
  const YAML::Node c = summary["contrasts"][0];
  ASSERT_EQ(c["a"].as<std::string>(), "multi-module");
  ASSERT_EQ(c["b"].as<std::string>(), "one-module");
  std::vector<double> diffs;
  PairedCounts seed0;
  for (int seed = 0; seed < 2; ++seed) {
    long a_only = 0, b_only = 0;
    for (long i = 0; i < 120; ++i) {
      const auto& o = stored.by_trial.at({seed, i});
      const bool a = o.at("multi-module"), b = o.at("one-module");
      a_only += a && !b;
      b_only += b && !a;
      if (seed == 0) (a && b ? seed0.both : a ? seed0.a_only : b ? seed0.b_only : seed0.neither)++;
    }
    diffs.push_back(static_cast<double>(a_only - b_only) / 120);
    EXPECT_NEAR(c["differences"][seed].as<double>(), diffs.back(), 1e-6);
  }
  EXPECT_NEAR(c["mean_difference"].as<double>(), StudentT(diffs).mean, 1e-6);
  EXPECT_NEAR(c["p"].as<double>(), StudentT(diffs).p, 1e-5);
  // best:fixed is chosen on the other seed: the fixed control with the better rate there.
  const YAML::Node best = summary["contrasts"][1];
  ASSERT_EQ(best["b"].as<std::string>(), "best:fixed");
  for (int seed = 0; seed < 2; ++seed) {
    const int other = 1 - seed;
    const std::string expected = stored.successes.at({other, "fixed-left"}) > stored.successes.at({other, "fixed-stop"})
                                     ? "fixed-left"
                                     : "fixed-stop";
    EXPECT_EQ(best["b_used"][seed].as<std::string>(), expected) << "seed " << seed;
  }
  // Trial-level tests of learning seed 0 (conditional on one system).
  const YAML::Node c0 = summary["comparisons_seed0"][0];
  EXPECT_EQ(c0["pairs"]["a_only"].as<long>(), seed0.a_only);
  EXPECT_EQ(c0["pairs"]["b_only"].as<long>(), seed0.b_only);
  EXPECT_NEAR(c0["mcnemar_p"].as<double>(), McNemarExact(seed0), 1e-6);

  // Diagnostics: the gated agent, the controls with modules; none for random and one-module.
  std::map<std::string, YAML::Node> diag;
  for (std::size_t i = 0; i < summary["diagnostics"].size(); ++i) {
    const YAML::Node d = summary["diagnostics"][i];
    diag.emplace(d["agent"].as<std::string>(), d);
  }
  for (const char* name : {"multi-module", "oracle", "fixed-stop", "fixed-left", "shuffled-gate"}) {
    EXPECT_EQ(diag.count(name), 1u) << name;
  }
  EXPECT_EQ(diag.count("random") + diag.count("one-module"), 0u);
  EXPECT_NEAR(diag["oracle"]["accuracy"].as<double>(), 1.0, 1e-12) << "the oracle always uses the true module";
  EXPECT_NEAR(diag["oracle"]["costly"].as<double>(), 0.0, 1e-12);
  EXPECT_EQ(diag["oracle"]["median_latency_steps"].as<int>(), 0);
  long confusion_steps = 0, stop_column = 0;
  for (const auto& row : diag["fixed-stop"]["confusion"]) {
    for (std::size_t m = 0; m < row.size(); ++m) {
      confusion_steps += row[m].as<long>();
      if (m == 0) stop_column += row[m].as<long>();
    }
  }
  EXPECT_GT(confusion_steps, 0);
  EXPECT_EQ(stop_column, confusion_steps) << "fixed-stop is always in module 0 ('stop')";
  EXPECT_GT(diag["multi-module"]["mean_entropy_nats"].as<double>(), 0.0);
  EXPECT_EQ(summary["cross_logloss_nats"].size(), 3u);

  // The report names the run it came from.
  std::ifstream md(dir / "report.md");
  const std::string text((std::istreambuf_iterator<char>(md)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find(result.revision), std::string::npos);
  EXPECT_NE(text.find("Fisher's exact p = 0.155"), std::string::npos) << "the paper's own test, computed";
  EXPECT_EQ(summary["threads"].as<int>(), 2);
  EXPECT_NE(text.find(fmt::format("{:016x}", result.config_hash)), std::string::npos);
  std::ifstream html(dir / "report.html");
  const std::string page((std::istreambuf_iterator<char>(html)), std::istreambuf_iterator<char>());
  EXPECT_NE(page.find("<img src=\"latency_survival.png\""), std::string::npos);
  EXPECT_NE(page.find("<td>multi-module - one-module</td>"), std::string::npos);

  // The learning seeds learned different systems.
  EXPECT_NE(result.seeds[0].explored_transitions, result.seeds[1].explored_transitions);

  // One thread and one learning seed: seed 0's trials again, bit for bit.
  bench::ExperimentConfig one = config;
  one.learn.seeds = 1;
  const bench::ExperimentResult again = bench::RunExperiment(one, config_path, {1, false});
  ASSERT_EQ(again.seeds.size(), 1u);
  for (std::size_t i = 0; i < result.seeds[0].agents.size(); ++i) {
    EXPECT_EQ(bench::HashResults(result.seeds[0].agents[i].trials), bench::HashResults(again.seeds[0].agents[i].trials))
        << result.seeds[0].agents[i].name;
  }
}

}  // namespace
}  // namespace mmrl::reports
