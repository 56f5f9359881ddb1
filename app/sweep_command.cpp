#include "app/sweep_command.h"

#include <cstdio>
#include <filesystem>

#include <fmt/format.h>

#include "app/store_commands.h"
#include "app/store_sink.h"
#include "bench/config/sweep.h"
#include "bench/experiment/sweep_runner.h"
#include "bench/experiment/sweep_spec.h"
#include "bench/runner/progress.h"
#include "reports/sweep_report.h"

namespace mmrl::app {

int SweepCommand(const SweepRequest& request) {
  namespace fs = std::filesystem;
  const bool file = bench::IsSweepFile(request.path);
  const bench::SweepSpec spec =
      file ? bench::LoadSweep(request.path, request.exprs) : bench::LoadSweepArgs(request.path, request.exprs);
  const bench::ExperimentConfig base = bench::LoadExperimentConfig(spec.base_path);
  std::vector<bench::SweepPointConfig> points;
  for (const auto& p : bench::Expand(spec)) {
    points.push_back({p.index, p.id, p.overrides, bench::LoadExperimentConfig(spec.base_path, p.overrides)});
  }
  const std::string name =
      !request.name.empty() ? request.name : file ? fs::path(request.path).stem().string() : base.name + "-sweep";
  const std::string out = request.out.empty() ? "out/" + name : request.out;
  const std::string db = request.db.empty() ? out + "/results.db" : request.db;
  bench::CheckSweepPoints(points, {request.threads, false});  // before the store is opened (and in a dry run)
  const bench::ExperimentConfig& first = points.front().config;
  fmt::print("sweep {}: {} points x {} learning seeds x {} trials per agent, base {}\n", name, points.size(),
             first.learn.seeds, first.eval.trials, spec.base_path);
  if (first.eval.adaptive.enabled) {  // say up front which agents may stop early, and by what rule
    std::string stopping;
    for (const auto& agent : first.eval.agents) {
      if (bench::Adaptive(first, agent)) stopping += (stopping.empty() ? "" : ", ") + agent;
    }
    fmt::print("adaptive budgets: {} stop a learning seed once decided against {} (e-value >= 1/{:g}, looked at every {} "
               "trials){}\n",
               stopping.empty() ? std::string("no agent") : stopping, first.eval.adaptive.baseline, first.eval.adaptive.alpha,
               first.eval.adaptive.block, stopping.empty() ? ": none of the listed agents both reads the gate and may stop" : "");
  }
  std::fflush(stdout);
  if (request.dry_run) {
    for (const auto& p : points) fmt::print("  point {}: {}\n", p.index, p.id);
    return 0;
  }
  if (!db.empty() && fs::path(db).has_parent_path()) fs::create_directories(fs::path(db).parent_path());
  std::string sweep_text = file ? "sweep file " + fs::path(request.path).filename().string() : "command-line sweep";
  bench::StoreOptions store_options;
  store_options.allow_revision_change = request.allow_revision_change;
  store_options.default_dump = bench::CanonicalDump(bench::ExperimentConfig{});  // settings added since keep their old meaning
  bench::ResultStore store =
      bench::ResultStore::Open(db, SweepIdentity(name, spec.base_path, base, points, sweep_text), store_options);
  if (store.Resumed()) fmt::print("resuming the run '{}' in {}\n", name, db);
  StoreSink sink(store, points);
  const bench::SweepResult result = bench::RunSweep(points, spec.base_path, {request.threads, bench::StderrIsTerminal()}, &sink, request.traces);
  store.MarkEnded();
  const bench::SweepCounts& c = result.counts;
  const std::string reuse = fmt::format(
      "Explored {} time(s), reused an exploration {} time(s), read {} back from the store; learned {} system(s), "
      "reused {}; ran {} units of (point, learning seed, agent), shared {} between points, read {} back from the store.",
      c.explored, c.explore_reused, c.explore_resumed, c.learned, c.learn_reused, c.evaluated, c.eval_reused,
      c.eval_resumed);
  fmt::print("{}\n{} trials run in {:.1f} s{}\n", reuse, c.trials_run, result.seconds,
             c.traces > 0 ? fmt::format("; {} per-step traces stored (table traces)", c.traces) : "");

  reports::SweepRecord sweep = ReadSweep(store);  // the report is drawn from the store alone
  sweep.seconds = result.seconds;
  sweep.reuse = reuse;
  const reports::ReportFiles files = reports::WriteSweepReport(sweep, reports::SummariseSweep(sweep), out);
  if (!files.figures) fmt::print(stderr, "warning: no figures: {}\n", files.figure_message);
  fmt::print("store: {}\nreport: {}/sweep.md (and sweep.html, sweep.csv)\n", db, out);
  return 0;
}

}  // namespace mmrl::app
