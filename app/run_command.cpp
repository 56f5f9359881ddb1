#include "app/run_command.h"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "app/cli_checks.h"
#include "app/command.h"
#include "app/run_record.h"
#include "app/store_commands.h"
#include "bench/config/config_error.h"
#include "bench/config/config_schema.h"
#include "bench/experiment/experiment.h"
#include "bench/runner/progress.h"
#include "bench/store/result_store.h"
#include "reports/output_folder.h"
#include "reports/report_writer.h"
#include "reports/summary.h"

namespace mmrl::app {
namespace {

// An MPI `mmrl run` keeps its work in OUT/results.db; one that stopped leaves it unfinished. A
// plain run into that folder would explore anew and leave the store beside a report it did not
// write: it is refused, saying how to resume.
void RefuseUnfinishedRankStore(const std::string& left, const std::string& name) {
  if (!std::filesystem::exists(left)) return;
  const std::optional<bool> ended = bench::ResultStore::RunEnded(left, name);
  if (!ended || *ended) return;
  throw bench::StoreError(left + ": holds the run '" + name +
                          "', unfinished: a run that stopped before it ended. One run on MPI ranks resumes from it "
                          "with the same mpirun command (on any number of ranks); a run in one process would start "
                          "anew beside it: give it another --out, or remove the store");
}

// One process: the experiment, its report and, with --db, the store.
int RunHere(const RunRequest& r) {
  const std::string& path = r.path;
  const std::string& db = r.db;
  std::vector<std::string> overrides = r.overrides;
  if (r.trials > 0) overrides.push_back(fmt::format("eval.trials={}", r.trials));
  const bench::ExperimentConfig config = bench::LoadExperimentConfig(path, overrides);
  const std::string out_dir =
      r.out_dir.empty() ? "out/" + config.name : r.out_dir;  // the name is a safe file name (checked)
  reports::CheckOutputFolder(r.out_dir.empty() ? "the default folder" : "--out", out_dir, r.force);
  if (db.empty()) RefuseUnfinishedRankStore(out_dir + "/results.db", config.name);
  std::optional<bench::ResultStore> store;  // opened first: a bad store is refused before any work
  if (!db.empty()) store.emplace(OpenRunStore(db, config, path, overrides, r.allow_revision_change));
  bench::ExperimentResult result;
  try {
    result = bench::RunExperiment(config, path, {r.threads, bench::StderrIsTerminal()});
  } catch (const ParameterError& e) {  // the resource check, before any work
    throw bench::LocateError(path, overrides, e);
  }
  const records::RunRecord record = ToRecord(result);
  const reports::Summary summary = reports::Summarise(record);
  const reports::ReportFiles files = r.no_figures ? reports::WriteReport(record, summary, out_dir, "")
                                                  : reports::WriteReport(record, summary, out_dir);
  if (store) StoreRun(*store, result, overrides);
  PrintRunSummary(summary);
  fmt::print("explore {:.1f} s, plan {:.1f} s, evaluate {:.1f} s, total {:.1f} s on {} threads\n",
             result.explore_seconds, result.plan_seconds, result.eval_seconds, result.total_seconds, result.threads);
  if (!files.figures && !r.no_figures) std::fprintf(stderr, "warning: no figures: %s\n", files.figure_message.c_str());
  fmt::print("report: {}/report.md (and report.html, summary.json, trials.csv)\n", out_dir);
  if (store) fmt::print("store: {}\n", db);
  return 0;
}

}  // namespace

CLI::App* AddRunCommand(CLI::App& app, RunRequest& request) {
  auto* run = app.add_subcommand(
      "run",
      "The paper's experiment: explore randomly, fit the forward models, plan every module, evaluate\n"
      "every agent of eval.agents on the same trial seeds, write the report");
  run->add_option("config", request.path, "YAML config file")->required();
  run->add_option("overrides", request.overrides, "dotted key=value overrides, e.g. gate.lambda=30");
  run->add_option("--out,-o", request.out_dir, "output folder (default: out/<config name>)");
  run->add_option("--trials,-n", request.trials, "trials per agent (default: eval.trials)")->check(PositiveNumber());
  run->add_option("--threads,-j", request.threads, "worker threads (0 = all cores)")->check(ThreadCount());
  run->add_option("--db", request.db,
                  "also store every result in this SQLite results store (created if missing; see `mmrl report`)");
  run->add_flag("--force", request.force, kForceHelp);
  run->add_flag("--no-figures", request.no_figures,
                "write the report without its PNG figures (no matplotlib run: faster, or where it is missing)");
  run->add_flag("--allow-revision-change", request.allow_revision_change,
                "write into a run of the same name stored by another revision of mmrl (only sound if the change cannot "
                "alter results)");
  return run;
}

int RunCommand(const RunRequest& request, Cluster* cluster) {
  return cluster ? RunOnRanks(*cluster, request) : RunHere(request);
}

}  // namespace mmrl::app
