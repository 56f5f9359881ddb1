// The contrasts across learning seeds: "best:<group>" is chosen for each seed on the other seeds.
#include "reports/summary.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "reports/report_writer.h"
#include "reports/sweep_report.h"
#include "reports/sweep_summary.h"

namespace mmrl::reports {
namespace {

AgentRecord Agent(const std::string& name, const std::string& group, int successes, int trials = 10) {
  AgentRecord a;
  a.name = name;
  a.group = group;
  for (int i = 0; i < trials; ++i)
    a.trials.push_back(
        {static_cast<std::uint64_t>(i), i < successes ? "caught" : "timeout", i < successes, 10, false, 0, 0});
  return a;
}

// Three seeds; fixed-a is best on seeds 0 and 1, fixed-b on seed 2, and they tie on seed 1.
RunRecord ThreeSeeds() {
  RunRecord r;
  const int a[] = {9, 6, 2}, b[] = {5, 6, 8}, multi[] = {7, 7, 7};
  for (int k = 0; k < 3; ++k) {
    LearnSeedRecord seed;
    seed.index = k;
    seed.agents = {Agent("multi", "", multi[k]), Agent("fixed-a", "fixed", a[k]), Agent("fixed-b", "fixed", b[k])};
    r.learn_seeds.push_back(seed);
  }
  return r;
}

TEST(CompareAcrossSeeds, BestOfAGroupIsChosenOnTheOtherSeeds) {
  const RunRecord r = ThreeSeeds();
  const auto c = CompareAcrossSeeds(r, {"multi", "best:fixed", ""});
  ASSERT_TRUE(c.has_value());
  // seed 0: others are seeds 1, 2: a = (6+2)/2 = 4, b = (6+8)/2 = 7 -> b
  // seed 1: others 0, 2: a = 5.5, b = 6.5 -> b;  seed 2: others 0, 1: a = 7.5, b = 5.5 -> a
  EXPECT_EQ(c->b_used, (std::vector<std::string>{"fixed-b", "fixed-b", "fixed-a"}));
  EXPECT_NEAR(c->differences[0], 0.2, 1e-12);  // 0.7 - 0.5
  EXPECT_NEAR(c->differences[1], 0.1, 1e-12);  // 0.7 - 0.6
  EXPECT_NEAR(c->differences[2], 0.5, 1e-12);  // 0.7 - 0.2
  EXPECT_EQ(c->seeds_a_better, 3);
  EXPECT_TRUE(c->leave_one_out);
}

TEST(CompareAcrossSeeds, TiesGoToTheFirstAndOneSeedIsInSample) {
  RunRecord tie = ThreeSeeds();
  for (auto& seed : tie.learn_seeds) seed.agents[2] = seed.agents[1], seed.agents[2].name = "fixed-b";
  const auto t = CompareAcrossSeeds(tie, {"multi", "best:fixed", ""});
  EXPECT_EQ(t->b_used, (std::vector<std::string>{"fixed-a", "fixed-a", "fixed-a"}))
      << "equal means: the first in report order";

  RunRecord one = ThreeSeeds();
  one.learn_seeds.resize(1);
  const auto o = CompareAcrossSeeds(one, {"multi", "best:fixed", ""});
  EXPECT_EQ(o->b_used, (std::vector<std::string>{"fixed-a"}));
  EXPECT_FALSE(o->leave_one_out) << "with one seed the choice is in-sample, and says so";
  EXPECT_FALSE(o->mean.HasInterval());
  EXPECT_FALSE(CompareAcrossSeeds(one, {"multi", "best:gate", ""}).has_value()) << "no member of the group ran";
}

// A declared contrast carries its equivalence margin to the TOST across seeds, Holm-adjusted over
// the run's contrasts, and the report reads "equivalent" only when that test rejects.
TEST(Summarise, ContrastsCarryTheirEquivalenceTestWithinTheDeclaredMargin) {
  RunRecord r;
  const int multi[] = {70, 71, 69, 70}, one[] = {70, 70, 70, 71}, far[] = {40, 45, 42, 41};
  for (int k = 0; k < 4; ++k) {
    LearnSeedRecord seed;
    seed.index = k;
    seed.agents = {Agent("multi", "", multi[k], 100), Agent("one", "", one[k], 100), Agent("far", "", far[k], 100)};
    r.learn_seeds.push_back(seed);
  }
  r.contrasts = {{"multi", "one", "same?", 0.03}, {"multi", "far", "far?", 0.03}, {"multi", "one", "old store", 0.0}};
  const Summary s = Summarise(r);
  ASSERT_EQ(s.contrasts.size(), 3u);
  const auto& same = s.contrasts[0];
  EXPECT_DOUBLE_EQ(same.margin, 0.03);
  EXPECT_NEAR(same.tost_p, EquivalenceP(same.differences, 0.03), 1e-15);
  EXPECT_LT(same.tost_p, 0.05) << "differences of -1..+1 points are within 3";
  EXPECT_GT(s.contrasts[1].tost_p, 0.5) << "29 points apart is not equivalent";
  EXPECT_TRUE(std::isnan(s.contrasts[2].tost_p)) << "no margin declared (an older store): no test";
  const std::vector<double> holm = Holm(std::vector<double>{same.tost_p, s.contrasts[1].tost_p, NAN});
  EXPECT_DOUBLE_EQ(same.tost_holm_p, holm[0]);
  EXPECT_DOUBLE_EQ(s.contrasts[1].tost_holm_p, holm[1]);
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "mmrl_tost_report";
  std::filesystem::remove_all(dir);
  WriteReport(r, s, dir.string(), "");
  std::ifstream in(dir / "report.md");
  std::stringstream md;
  md << in.rdbuf();
  EXPECT_NE(md.str().find("equivalent within +-3 points (TOST Holm p < 0.05)"), std::string::npos);
  EXPECT_NE(md.str().find("| multi - far | far? |"), std::string::npos);
  std::ifstream json(dir / "summary.json");
  std::stringstream js;
  js << json.rdbuf();
  EXPECT_NE(js.str().find("\"holm_family\": \"the 3 declared contrasts of this run\""), std::string::npos);
  EXPECT_NE(js.str().find("\"equivalence_margin\": 0.03"), std::string::npos);
  std::filesystem::remove_all(dir);
}

// A unit with an adaptive budget stopped early: comparisons use the trials both ran.
TEST(Compare, UsesTheTrialsBothRan) {
  AgentRecord stopped = Agent("multi", "", 5, 6);
  EXPECT_THROW(Compare(stopped, Agent("one", "", 2, 10)), std::invalid_argument) << "cut short, not stopped";
  stopped.stop = StopRecord{"one", 0.05, 3, 6, 25.0, 3, 0, true};
  const Comparison c = Compare(stopped, Agent("one", "", 2, 10));
  EXPECT_EQ(Compare(Agent("one", "", 2, 10), stopped).pairs.N(), 6) << "either side may be the stopped one";
  EXPECT_EQ(c.pairs.N(), 6);
  EXPECT_EQ(c.pairs.both, 2);
  EXPECT_EQ(c.pairs.a_only, 3);
  EXPECT_NEAR(c.difference, 0.5, 1e-12);
  AgentRecord other = Agent("one", "", 2, 10);
  other.trials[3].seed = 99;
  EXPECT_THROW(Compare(stopped, other), std::invalid_argument) << "a shared index with another seed";
  EXPECT_THROW(Compare(Agent("multi", "", 0, 0), other), std::invalid_argument);
}

// The sweep summary of adaptive units: trials per seed as a range, e-values multiplied over the
// seeds, e-BH over the distinct cells, and the budget saved; the report says so.
TEST(SweepSummary, AdaptiveCellsCarryTheirStopsAndEBh) {
  SweepRecord sweep;
  sweep.name = "adaptive";
  sweep.axes = {"gate.window"};
  const int stopped_at[2][2] = {{4, 10}, {10, 10}};
  const double e[2][2] = {{40.0, 5.0}, {2.0, 0.5}};
  for (int p = 0; p < 2; ++p) {
    SweepPointRecord point;
    point.index = p;
    point.id = "gate.window=" + std::to_string(p);
    point.settings = {{"gate.window", std::to_string(p)}};
    for (int k = 0; k < 2; ++k) {
      LearnSeedRecord seed;
      seed.index = k;
      AgentRecord multi = Agent("multi-module", "", 4 + p, stopped_at[p][k]);
      multi.gated = true;
      multi.stop = StopRecord{"one-module", 0.05, 2, stopped_at[p][k], e[p][k], 4, 0, stopped_at[p][k] < 10};
      seed.agents = {multi, Agent("one-module", "", 3, 10)};
      point.run.learn_seeds.push_back(seed);
    }
    sweep.points.push_back(point);
  }
  // Point 2 ran exactly point 0's trials (one hypothesis with it); point 3 has point 1's e-values
  // but other trials (a hypothesis of its own).
  SweepPointRecord twin = sweep.points[0], look_alike = sweep.points[1];
  twin.index = 2;
  look_alike.index = 3;
  for (auto& seed : look_alike.run.learn_seeds) seed.agents[0].trials[9].steps += 1;
  // Point 4 ran point 0's agent trials against another baseline's trials: another hypothesis too.
  SweepPointRecord other_baseline = sweep.points[0];
  other_baseline.index = 4;
  for (auto& seed : other_baseline.run.learn_seeds) seed.agents[1].trials[0].steps += 1;
  SweepRecord with_twins = sweep;
  with_twins.points.push_back(twin);
  with_twins.points.push_back(look_alike);
  with_twins.points.push_back(other_baseline);
  const SweepSummary t = SummariseSweep(with_twins);
  EXPECT_EQ(t.adaptive_hypotheses, 4);
  EXPECT_EQ(t.hypotheses.at("one-module"), 4);
  EXPECT_DOUBLE_EQ(t.cells[2].stop->ebh, t.cells[0].stop->ebh);

  const SweepSummary s = SummariseSweep(sweep);
  ASSERT_EQ(s.cells.size(), 2u);
  const SweepCell& c = s.cells[0];
  EXPECT_EQ(c.min_trials, 4);
  EXPECT_EQ(c.max_trials, 10);
  ASSERT_TRUE(c.stop.has_value());
  EXPECT_EQ(c.stop->seeds, 2);
  EXPECT_EQ(c.stop->decided, 1);
  EXPECT_EQ(c.stop->agent_better, 1);
  EXPECT_NEAR(c.stop->log_e, std::log(200.0), 1e-12);
  // e-values 200 and 1: e-BH over K = 2 gives 2 / 200 and 1.
  EXPECT_NEAR(c.stop->ebh, 0.01, 1e-12);
  EXPECT_NEAR(s.cells[1].stop->ebh, 1.0, 1e-12);
  EXPECT_EQ(s.adaptive_hypotheses, 2);
  EXPECT_EQ(s.adaptive_trials_run, 4 + 10 + 10 + 10);
  EXPECT_EQ(s.adaptive_budget, 40);
  EXPECT_EQ(c.vs.front().contrast.differences.size(), 2u);
  const auto dir = std::filesystem::temp_directory_path() / "mmrl_adaptive_report";
  WriteSweepReport(sweep, s, dir.string(), "");
  std::ifstream in(dir / "sweep.md");
  std::stringstream md;
  md << in.rdbuf();
  EXPECT_NE(md.str().find("## Adaptive budgets"), std::string::npos);
  EXPECT_NE(md.str().find("Gated trials run: 34 of 40 (85%)"), std::string::npos) << md.str();
  EXPECT_NE(md.str().find("| 2 x 4-10 |"), std::string::npos) << "n per cell";
  EXPECT_NE(md.str().find("1/2 (1 won), 5.3, 0.0100 * |"), std::string::npos) << md.str();
  std::filesystem::remove_all(dir);
}

// The run report's declared contrasts at every point of a sweep, Holm-adjusted over the whole sweep
// (a point that ran exactly another's trials counts once), in sweep.md and sweep_contrasts.csv.
TEST(SweepSummary, DeclaredContrastsAtEveryPointAreHolmAdjustedOverTheSweep) {
  SweepRecord sweep;
  sweep.name = "declared";
  sweep.axes = {"opponent.speed"};
  const int oracle[2][3] = {{9, 8, 9}, {5, 6, 4}}, multi[2][3] = {{6, 7, 5}, {6, 5, 6}};
  for (int p = 0; p < 3; ++p) {  // point 2 is point 0 again
    const int q = p == 2 ? 0 : p;
    SweepPointRecord point;
    point.index = p;
    point.id = "opponent.speed=" + std::to_string(p);
    point.settings = {{"opponent.speed", std::to_string(p)}};
    point.run.contrasts = {{"oracle", "best:fixed", "are the modules competent, \"really\"?"},
                           {"multi-module", "one-module", "the paper's claim"}};
    for (int k = 0; k < 3; ++k) {
      LearnSeedRecord seed;
      seed.index = k;
      seed.agents = {Agent("multi-module", "", multi[q][k]), Agent("one-module", "", 4 + k % 2),
                     Agent("oracle", "", oracle[q][k]), Agent("fixed-a", "fixed", 5), Agent("fixed-b", "fixed", 4 + k)};
      point.run.learn_seeds.push_back(seed);
    }
    sweep.points.push_back(point);
  }
  const SweepSummary s = SummariseSweep(sweep);
  ASSERT_EQ(s.declared.size(), 3u);
  EXPECT_EQ(s.declared_hypotheses, 4);
  std::vector<double> p;
  for (int i = 0; i < 2; ++i) {
    ASSERT_EQ(s.declared[i].contrasts.size(), 2u);
    for (const auto& c : s.declared[i].contrasts) p.push_back(c.mean.p);
  }
  const std::vector<double> holm = Holm(p);
  for (int i = 0; i < 2; ++i) {
    for (int c = 0; c < 2; ++c) EXPECT_DOUBLE_EQ(s.declared[i].contrasts[c].holm_p, holm[2 * i + c]);
  }
  EXPECT_DOUBLE_EQ(s.declared[2].contrasts[0].holm_p, s.declared[0].contrasts[0].holm_p);
  // best:fixed chosen on the other seeds: fixed-b (4, 5, 6 of 10) on seed 0, fixed-a (5) on seeds 1 (a tie) and 2.
  EXPECT_NEAR(s.declared[0].contrasts[0].mean.mean, (0.9 - 0.4 + 0.8 - 0.5 + 0.9 - 0.5) / 3, 1e-12);

  const auto dir = std::filesystem::temp_directory_path() / "mmrl_declared_report";
  WriteSweepReport(sweep, s, dir.string(), "");
  std::ifstream md_in(dir / "sweep.md"), csv_in(dir / "sweep_contrasts.csv");
  std::stringstream md, csv;
  md << md_in.rdbuf();
  csv << csv_in.rdbuf();
  EXPECT_NE(md.str().find("## Declared contrasts at every point"), std::string::npos);
  EXPECT_NE(md.str().find("## Baselines at every point"), std::string::npos) << "the sweep varies opponent.speed";
  EXPECT_NE(md.str().find("| 1 | opponent.speed=1 | oracle | 50.0% |"), std::string::npos) << md.str();
  EXPECT_NE(md.str().find("Holm's over one family, all 4 distinct results of the sweep"), std::string::npos)
      << md.str();
  EXPECT_NE(md.str().find("TOST Holm p (sweep)"), std::string::npos);
  EXPECT_NE(csv.str().find(",tost_p,tost_holm_p_sweep,"), std::string::npos);
  EXPECT_NE(csv.str().find("\"are the modules competent, \"\"really\"\"?\""), std::string::npos) << csv.str();
  const std::string rows = csv.str();
  EXPECT_EQ(std::count(rows.begin(), rows.end(), '\n'), 1 + 3 * 2);
  std::filesystem::remove_all(dir);
}

// A run's report lists where each adaptive unit stopped, in the page and in summary.json.
TEST(RunReport, ListsTheAdaptiveStops) {
  RunRecord r;
  r.name = "adaptive-run";
  r.contrasts = {{"multi-module", "one-module", "does it beat one module?"}};
  for (int k = 0; k < 2; ++k) {
    LearnSeedRecord seed;
    seed.index = k;
    AgentRecord multi = Agent("multi-module", "", 10, 10 - 4 * k);
    multi.gated = true;
    multi.stop = StopRecord{"one-module", 0.05, 2, 10 - 4 * k, k == 1 ? 21.5 : 3.0, 5 - k, 1, k == 1};
    seed.agents = {multi, Agent("one-module", "", 0, 10)};
    r.learn_seeds.push_back(seed);
  }
  const auto dir = std::filesystem::temp_directory_path() / "mmrl_adaptive_run_report";
  WriteReport(r, Summarise(r), dir.string(), "");
  const auto slurp = [](const std::filesystem::path& p) {
    std::ifstream in(p);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
  };
  const std::string md = slurp(dir / "report.md"), json = slurp(dir / "summary.json");
  EXPECT_NE(md.find("## Adaptive budget"), std::string::npos);
  EXPECT_NE(md.find("| multi-module | 1 | 6 | 4 - 1 | 21.5 | decided: better |"), std::string::npos) << md;
  EXPECT_NE(md.find("| multi-module | 0 | 10 | 5 - 1 | 3 | budget ran out |"), std::string::npos) << md;
  EXPECT_NE(md.find("10 trials per agent and seed"), std::string::npos) << "the budget, not the stopped count";
  EXPECT_NE(md.find("| multi-module (adaptive) |"), std::string::npos) << md;
  const std::size_t row = md.find("| multi-module (adaptive) |");
  ASSERT_NE(row, std::string::npos);
  const std::string line = md.substr(row, md.find('\n', row) - row);
  EXPECT_NE(line.find("| 16 |"), std::string::npos) << "n: 10 + 6 trials over the seeds: " << line;
  EXPECT_NE(md.find("descriptive only: an agent of it stopped by its adaptive budget"), std::string::npos) << md;
  EXPECT_NE(md.find("descriptive only: the trials ran until an adaptive stopping rule fired"), std::string::npos) << md;
  EXPECT_EQ(md.find("multi-module is better"), std::string::npos)
      << "no verdict from a test the stopping invalidates: " << md;
  EXPECT_EQ(md.find("one-module is better"), std::string::npos) << md;
  EXPECT_NE(json.find("\"leave_one_seed_out\": true, \"descriptive_only\": true"), std::string::npos) << json;
  EXPECT_NE(json.find("\"neither\": 0}, \"descriptive_only\": true"), std::string::npos) << json;
  EXPECT_NE(json.find("\"learn_seed\": 1, \"baseline\": \"one-module\", \"alpha\": 0.05, \"block\": 2, \"trials\": 6, "
                      "\"e_value\": 21.5, \"agent_wins\": 4, \"baseline_wins\": 1, \"decided\": true"),
            std::string::npos)
      << json;
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace mmrl::reports
