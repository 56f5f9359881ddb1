#include "app/run_on_ranks.h"

#include "reports/output_folder.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <optional>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "app/cluster.h"
#include "app/record_store.h"
#include "app/run_record.h"
#include "app/store_commands.h"
#include "app/store_sink.h"
#include "bench/config/config_error.h"
#include "bench/experiment/experiment.h"
#include "bench/experiment/sweep_runner.h"
#include "bench/runner/threads.h"
#include "reports/report_writer.h"

namespace mmrl::app {

void PrintRunSummary(const reports::Summary& summary) {
  fmt::print("{} learning seed(s) x {} trials per agent; rate = mean over seeds, interval = t across seeds\n",
             summary.learn_seeds, summary.trials_per_seed);
  bool clipped = false;
  for (const auto& a : summary.agents) {
    // A t interval over few seeds can reach past 0% or 100%: shown clipped to the rate's bounds.
    const bool clip = a.mean.HasInterval() && (a.mean.ci.lo < 0.0 || a.mean.ci.hi > 1.0);
    clipped |= clip;
    const std::string ci = a.mean.HasInterval()
                               ? fmt::format("95% [{:4.1f}%, {:4.1f}%]{}", 100 * std::max(0.0, a.mean.ci.lo),
                                             100 * std::min(1.0, a.mean.ci.hi), clip ? "*" : "")
                               : std::string("(one seed: no interval)");
    fmt::print("{:<16} {:5.1f}%  {}  seeds {:4.1f}% - {:4.1f}%\n", a.name, 100 * a.mean.mean, ci, 100 * a.min,
               100 * a.max);
  }
  if (clipped) {
    fmt::print("* clipped to [0%, 100%]: with {} seeds the t interval reaches past the rate's bounds\n",
               summary.learn_seeds);
  }
  for (const auto& c : summary.contrasts) {
    auto p = [](double v) {
      return std::isnan(v) ? std::string("-") : v > 0 ? fmt::format("{:.3g}", v) : std::string("< 1e-300");
    };
    const std::string ci = c.mean.HasInterval()
                               ? fmt::format("95% [{:+.1f}, {:+.1f}]", 100 * c.mean.ci.lo, 100 * c.mean.ci.hi)
                               : std::string("(one seed)");
    fmt::print("{} - {}: {:+.1f} points {}, {} of {} seeds positive, Holm p = {}\n", c.a, c.b, 100 * c.mean.mean, ci,
               c.seeds_a_better, c.differences.size(), p(c.holm_p));
  }
}

namespace {

// The figure: rank 0 learns seed 0 again from its stored exploration and traces the trial
// `mmrl run` would (the same system, bits for bits: learning is deterministic).
void TraceTheFigure(const bench::ResultStore& store, const bench::ExperimentConfig& config, int threads,
                    records::RunRecord& record) {
  const std::string key = bench::ExperienceKey(config);
  const auto fitted = store.ReadModel(-1, 0, key + " fitted"), heldout = store.ReadModel(-1, 0, key + " held-out");
  if (fitted && heldout && !record.learn_seeds.empty()) {
    const bench::LearnedSeed learned =
        bench::LearnSeed(bench::DeserializeExplored(*fitted, *heldout, config), config, {threads, false});
    std::vector<bench::AgentRun> agents;
    for (const auto& a : record.learn_seeds.front().agents) agents.push_back(FromRecord(a));
    bench::ExperimentResult figure;
    bench::TraceFigure(config, learned, agents, {threads, false}, figure);
    record.figure_agent = figure.figure_agent;
    record.figure_trial = figure.figure_trial;
    record.figure = ToTraceRows(figure.figure);
  }
}

}  // namespace

int RunOnRanks(Cluster& cluster, const RunRequest& request) {
  namespace fs = std::filesystem;
  const int rank = cluster.Rank(), ranks = cluster.Size();
  std::vector<std::string> overrides = request.overrides;
  if (request.trials > 0) overrides.push_back(fmt::format("eval.trials={}", request.trials));
  std::vector<bench::SweepPointConfig> points;
  std::optional<bench::ResultStore> store;
  std::string verdict, out_dir = request.out_dir, db = request.db;
  try {
    points.push_back({0, "", overrides, bench::LoadExperimentConfig(request.path, overrides)});
    if (out_dir.empty()) out_dir = "out/" + points.front().config.name;  // the name is a safe file name (checked)
    if (rank == 0) {  // rank 0 alone: it writes the folder, and another rank could look while rank 0 creates it
      reports::CheckOutputFolder(request.out_dir.empty() ? "the default folder" : "--out", out_dir, request.force);
    }
    if (db.empty()) db = out_dir + "/results.db";  // the ranks meet in a store
    try {
      bench::CheckSweepPoints(points, {request.threads, false});
    } catch (const ParameterError& e) {  // the resource check, before any work
      throw bench::LocateError(request.path, overrides, e);
    }
  } catch (const std::exception& e) {
    verdict = e.what();  // rank 0 names it, or a rank that alone failed (CompareRanks)
  }
  // Before any work, every rank shows rank 0 what it was asked to run.
  const std::string identity =
      verdict.empty()
          ? RankIdentity(SweepIdentity(points.front().config.name, request.path, points.front().config, points, ""), db)
          : "";
  const RankAgreement agreement = CompareRanks(cluster, verdict, identity, bench::EffectiveThreads(request.threads));
  if (rank == 0) verdict = agreement.verdict;
  if (rank == 0 && verdict.empty()) {
    try {
      store.emplace(OpenRunStore(db, points.front().config, request.path, overrides, request.allow_revision_change));
      if (request.db.empty()) reports::MarkOutputFolder(out_dir);  // the store lives in the output folder
      store->WriteScale(ranks, bench::EffectiveThreads(request.threads));
      store->WriteRunInfo("threads_by_rank", fmt::format("{}", fmt::join(agreement.threads, ",")));
      WritePointSetups(*store, points);  // before the other ranks start: they would wait on a rank 0 that failed here
    } catch (const std::exception& e) {
      verdict = e.what();
    }
  }
  if (!cluster.Agree(verdict).empty()) {
    if (rank == 0) fmt::print(stderr, "error: {}\n", verdict);  // once, from rank 0; the job ends cleanly
    return 2;
  }
  const bench::ExperimentConfig& config = points.front().config;
  if (rank == 0) {
    fmt::print("run {}: {} learning seeds x {} agents x {} trials, on {} MPI ranks x {} threads; store {}\n",
               config.name, config.learn.seeds, config.eval.agents.size(), config.eval.trials, ranks,
               bench::EffectiveThreads(request.threads), db);
    std::fflush(stdout);
  }
  WarnIfOverbound(cluster, request.threads);
  const auto start = std::chrono::steady_clock::now();
  std::optional<LocalRecords> local;
  std::optional<ServedCounts> served;
  if (rank == 0) {
    local.emplace(*store, kGroupCommit);
    local->StartQueue(points, ranks);
    served.emplace(cluster, *store, *local);
  }
  cluster.Run(local ? &*local : nullptr, [&](RecordStore& records) {
    StoreSink sink(records, points);
    return bench::RunSweep(points, request.path, {request.threads, false}, &sink).counts;
  });
  if (rank != 0) return 0;
  served->Record();

  records::RunRecord record = store->ReadPoint(0);
  TraceTheFigure(*store, config, request.threads, record);
  record.threads = bench::EffectiveThreads(request.threads);
  record.ranks = ranks;
  record.total_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  store->WritePointSetup(0, record);
  if (!record.figure.empty()) store->WriteTrace(0, 0, record.figure_agent, record.figure_trial, record.figure);
  store->MarkEnded();
  const reports::Summary summary = reports::Summarise(record);
  const reports::ReportFiles files = request.no_figures ? reports::WriteReport(record, summary, out_dir, "")
                                                        : reports::WriteReport(record, summary, out_dir);
  PrintRunSummary(summary);
  fmt::print("total {:.1f} s on {} ranks x {} threads\n", record.total_seconds, ranks, record.threads);
  if (!files.figures && !request.no_figures) fmt::print(stderr, "warning: no figures: {}\n", files.figure_message);
  fmt::print("report: {}/report.md (and report.html, summary.json, trials.csv)\nstore: {}\n", out_dir, db);
  return 0;
}

}  // namespace mmrl::app
