// The HTML reports in a real browser: headless Chromium (Debian's `chromium`, installed by
// scripts/setup.sh) loads each page; every figure must have rendered and nothing may reach the
// console.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>

#include "reports/report_writer.h"
#include "reports/subprocess.h"
#include "reports/summary.h"
#include "reports/sweep_report.h"

namespace mmrl::reports {
namespace {

namespace fs = std::filesystem;

struct Rendered {
  int loaded = -1, total = -1;
  std::string console;  ///< console lines Chromium logged
  std::string output;
};

Rendered Render(const fs::path& page) {
  const ProgramResult r =
      RunProgram({"/usr/bin/chromium", "--headless", "--no-sandbox", "--disable-gpu", "--enable-logging=stderr",
                  "--v=0", "--virtual-time-budget=10000", "--dump-dom", "file://" + fs::absolute(page).string()});
  Rendered out;
  out.output = r.output;
  std::smatch m;
  if (std::regex_search(r.output, m, std::regex("data-figures=\"(\\d+)/(\\d+)\""))) {
    out.loaded = std::stoi(m[1]);
    out.total = std::stoi(m[2]);
  }
  std::istringstream lines(r.output);
  for (std::string line; std::getline(lines, line);) {
    if (line.find(":CONSOLE") != std::string::npos) out.console += line + "\n";
  }
  return out;
}

AgentRecord Agent(const std::string& name, int successes, bool gated) {
  AgentRecord a;
  a.name = name;
  a.gated = gated;
  for (int i = 0; i < 20; ++i)
    a.trials.push_back(
        {static_cast<std::uint64_t>(i), i < successes ? "caught" : "timeout", i < successes, 100, false, 0.1, 1.0});
  if (gated) {
    DiagnosticsRecord d;
    d.steps = 100;
    d.correct = 40;
    d.confusion = {{20, 10}, {30, 40}};
    d.latencies = {{3, false}, {5, true}, {8, false}};
    d.entropy_sum = 30;
    d.entropy_steps = 100;
    a.diagnostics = d;
  }
  return a;
}

RunRecord TinyRun(int multi_successes) {
  RunRecord r;
  r.name = "browser";
  r.field_width = 3;
  r.field_length = 4;
  r.control_period = 0.033;
  r.behaviours = r.modules = {"stop", "left"};
  r.module_of_behaviour = {0, 1};
  r.contrasts = {{"multi-module", "one-module", "does it beat one module?"}};
  for (int k = 0; k < 2; ++k) {
    LearnSeedRecord seed;
    seed.index = k;
    seed.agents = {Agent("multi-module", multi_successes + k, true), Agent("one-module", 8 + 2 * k, false)};
    r.learn_seeds.push_back(seed);
  }
  return r;
}

TEST(Browser, RunAndSweepReportsRenderEveryFigureWithoutConsoleErrors) {
  ASSERT_TRUE(fs::exists("/usr/bin/chromium"))
      << "headless Chromium is missing: run ./scripts/setup.sh (it installs chromium)";
  const fs::path dir = fs::temp_directory_path() / "mmrl_browser_test";
  fs::remove_all(dir);
  const RunRecord run = TinyRun(12);
  const ReportFiles files = WriteReport(run, Summarise(run), (dir / "run").string());
  ASSERT_TRUE(files.figures) << files.figure_message;
  const Rendered page = Render(dir / "run" / "report.html");
  EXPECT_GE(page.total, 3) << page.output;
  EXPECT_EQ(page.loaded, page.total) << page.output;
  EXPECT_EQ(page.console, "");

  SweepRecord sweep;
  sweep.name = "browser-sweep";
  sweep.axes = {"gate.lambda", "gate.window"};
  int index = 0;
  for (const char* lambda : {"5", "20"}) {
    for (const char* window : {"10", "30"}) {
      SweepPointRecord p;
      p.index = index;
      p.id = std::string("gate.lambda=") + lambda + ",gate.window=" + window;
      p.settings = {{"gate.lambda", lambda}, {"gate.window", window}};
      p.run = TinyRun(10 + 2 * index++);
      sweep.points.push_back(p);
    }
  }
  const ReportFiles sweep_files = WriteSweepReport(sweep, SummariseSweep(sweep), (dir / "sweep").string());
  ASSERT_TRUE(sweep_files.figures) << sweep_files.figure_message;
  for (const char* f :
       {"heatmap_success_multi-module.csv", "heatmap_accuracy_multi-module.csv", "lines_multi-module.csv"}) {
    EXPECT_TRUE(fs::exists(dir / "sweep" / f)) << f << ": the data behind each figure";
  }
  const Rendered swept = Render(dir / "sweep" / "sweep.html");
  EXPECT_EQ(swept.total, 3) << swept.output;
  EXPECT_EQ(swept.loaded, swept.total) << swept.output;
  EXPECT_EQ(swept.console, "");

  // The check can fail: a page whose figure is missing is caught.
  fs::remove(dir / "sweep" / "lines_multi-module.png");
  EXPECT_EQ(Render(dir / "sweep" / "sweep.html").loaded, 2);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace mmrl::reports
