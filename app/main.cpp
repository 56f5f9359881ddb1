// mmrl: the command-line tool. Subcommands:
//   mmrl check CONFIG [key=value ...]             validate a config, print every setting and its source
//   mmrl keys                                     every config key with unit, range, default and meaning
//   mmrl trials CONFIG --policy chaser -n N        a batch of trials of an agent that needs no learning
//   mmrl run CONFIG [--out DIR]                    the paper's experiment and its report
//   mmrl plan --mdp DIR [--method M] [--form F]   solve a benchmark MDP folder, timed
//   mmrl export-mdp CONFIG --module NAME --out DIR a learned module in that format
//   mmrl power --p1 P --p2 P [--paired ...]        trials needed to tell two success rates apart
//   mmrl identifiability CONFIG [key=value ...]    the ceiling any gate can reach on this observation design
//   mmrl sweep SWEEP|CONFIG [expr ...] [--db DB]   a sweep into the results store, and its report
//   mmrl report DB --out DIR                       the report of a stored run or sweep
//   mmrl export DB --csv DIR                       every stored trial as CSV
#include <CLI/CLI.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>

#include <fmt/format.h>

#include "app/cli_checks.h"
#include "app/cluster.h"
#include "app/identifiability_command.h"
#include "app/plan_command.h"
#include "app/power_command.h"
#include "app/run_on_ranks.h"
#include "app/run_record.h"
#include "app/scaling_command.h"
#include "app/store_commands.h"
#include "app/sweep_command.h"
#include "bench/config/config_error.h"
#include "bench/config/config_schema.h"
#include "bench/experiment/agent_registry.h"
#include "bench/experiment/experiment.h"
#include "bench/experiment/provenance.h"
#include "bench/experiment/resources.h"
#include "bench/planner/mdp_files.h"
#include "bench/runner/batch_runner.h"
#include "bench/runner/progress.h"
#include "bench/runner/threads.h"
#include "bench/store/result_store.h"
#include "reports/output_folder.h"
#include "reports/report_writer.h"
#include "reports/summary.h"
#ifdef MMRL_WITH_MPI
#include "app/mpi/mpi_cluster.h"
#endif

namespace {

using namespace mmrl;

int RunTrials(const std::string& path, std::vector<std::string> overrides, const std::string& policy, int trials,
              int threads, bool json) {
  if (trials > 0) overrides.push_back(fmt::format("eval.trials={}", trials));  // checked as the config's own value is
  const bench::ExperimentConfig config = bench::LoadExperimentConfig(path, overrides);
  try {
    bench::CheckTrialBatch(config, bench::MachineResources());
  } catch (const ParameterError& e) {
    throw bench::LocateError(path, overrides, e);
  }
  const bench::AgentEntry* entry = bench::FindAgent(policy);
  if (entry == nullptr || entry->needs_learning) {
    std::string usable;
    for (const auto& e : bench::Agents()) {
      if (!e.needs_learning) usable += (usable.empty() ? "" : ", ") + e.name;
    }
    throw bench::ConfigError(fmt::format("--policy: {} '{}', expected one of {} (learned agents run with `mmrl run`)",
                                         entry ? "needs learning:" : "unknown policy", policy, usable));
  }
  const auto agent = bench::MakeAgent(policy, {&config.spec, nullptr, nullptr});
  const int n = config.eval.trials;
  bench::BatchOptions options;
  options.threads = threads;
  options.progress = bench::StderrIsTerminal();
  options.label = "trials " + policy;
  const auto start = std::chrono::steady_clock::now();
  const auto results = bench::RunBatch(config.spec, *agent, bench::EvaluationSeeds(config), n, options);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  const sim::OutcomeCounts counts = sim::CountOutcomes(results);
  long steps = 0;
  for (const auto& r : results) steps += r.steps;
  const double rate = static_cast<double>(counts.caught) / n;
  const std::uint64_t hash = bench::HashResults(results);
  const int used = bench::EffectiveThreads(threads);
  if (json) {
    std::string outcomes;
    for (const sim::Outcome o : sim::kOutcomes) {
      outcomes += fmt::format("{}\"{}\": {}", outcomes.empty() ? "" : ", ", sim::OutcomeName(o), counts.Of(o));
    }
    fmt::print(
        "{{\"config\": \"{}\", \"policy\": \"{}\", \"seed\": {}, \"trials\": {}, \"successes\": {}, \"rate\": {:.6f}, "
        "\"outcomes\": {{{}}}, \"mean_steps\": {:.3f}, \"threads\": {}, \"seconds\": {:.3f}, \"hash\": \"{:016x}\"}}\n",
        path, policy, config.seed, n, counts.caught, rate, outcomes, static_cast<double>(steps) / n, used, secs, hash);
  } else {
    fmt::print("{} trials of '{}' on {} (seed {}): {} caught ({:.1f}%), {} collided, {} timed out, {} invalid\n", n,
               policy, path, config.seed, counts.caught, 100.0 * rate, counts.collided, counts.timeout, counts.invalid);
    fmt::print("mean steps {:.1f}, {:.2f} s ({:.0f} trials/s on {} threads), result hash {:016x}\n",
               static_cast<double>(steps) / n, secs, n / secs, used, hash);
  }
  return 0;
}

int RunPaper(const app::RunRequest& r) {
  const std::string& path = r.path;
  const std::string& db = r.db;
  std::vector<std::string> overrides = r.overrides;
  if (r.trials > 0) overrides.push_back(fmt::format("eval.trials={}", r.trials));
  const bench::ExperimentConfig config = bench::LoadExperimentConfig(path, overrides);
  const std::string out_dir =
      r.out_dir.empty() ? "out/" + config.name : r.out_dir;  // the name is a safe file name (checked)
  reports::CheckOutputFolder(r.out_dir.empty() ? "the default folder" : "--out", out_dir, r.force);
  std::optional<bench::ResultStore> store;  // opened first: a bad store is refused before any work
  if (!db.empty()) store.emplace(app::OpenRunStore(db, config, path, overrides, r.allow_revision_change));
  bench::ExperimentResult result;
  try {
    result = bench::RunExperiment(config, path, {r.threads, bench::StderrIsTerminal()});
  } catch (const ParameterError& e) {  // the resource check, before any work
    throw bench::LocateError(path, overrides, e);
  }
  const records::RunRecord record = app::ToRecord(result);
  const reports::Summary summary = reports::Summarise(record);
  const reports::ReportFiles files = r.no_figures ? reports::WriteReport(record, summary, out_dir, "")
                                                  : reports::WriteReport(record, summary, out_dir);
  if (store) app::StoreRun(*store, result, overrides);
  app::PrintRunSummary(summary);
  fmt::print("explore {:.1f} s, plan {:.1f} s, evaluate {:.1f} s, total {:.1f} s on {} threads\n",
             result.explore_seconds, result.plan_seconds, result.eval_seconds, result.total_seconds, result.threads);
  if (!files.figures && !r.no_figures) std::fprintf(stderr, "warning: no figures: %s\n", files.figure_message.c_str());
  fmt::print("report: {}/report.md (and report.html, summary.json, trials.csv)\n", out_dir);
  if (store) fmt::print("store: {}\n", db);
  return 0;
}

int Check(const std::string& path, const std::vector<std::string>& overrides) {
  const bench::ExperimentConfig config = bench::LoadExperimentConfig(path, overrides);  // as `run` would
  try {
    bench::CheckResources(config, bench::MachineResources(), bench::EffectiveThreads(0));
  } catch (const ParameterError& e) {
    throw bench::LocateError(path, overrides, e);
  }
  const auto settings = bench::SettingSources(path, overrides);
  std::size_t width = 0;
  for (const auto& s : settings) width = std::max(width, s.key.size() + s.value.size() + 3);
  for (const auto& s : settings) {
    const std::string kv = s.key + " = " + s.value;
    fmt::print("{:<{}}  # {}\n", kv, width, s.source);
  }
  fmt::print("{}: OK ({} settings)\n", path, settings.size());
  return 0;
}

int Keys(bool markdown) {
  bench::ExperimentConfig defaults;
  const auto docs = bench::BuildSchema(defaults).Docs();
  if (markdown) fmt::print("| key | default | unit | allowed | meaning |\n|---|---|---|---|---|\n");
  for (const auto& d : docs) {
    if (markdown) {
      fmt::print("| `{}` | `{}` | {} | {} | {} |\n", d.key, d.default_value, d.unit, d.range, d.doc);
    } else {
      fmt::print("{} = {}{}{}\n    {}\n", d.key, d.default_value, d.unit.empty() ? "" : " " + d.unit,
                 d.range.empty() ? "" : "   (" + d.range + ")", d.doc);
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  // Under mpirun every rank runs this program: MPI starts before the command line is read.
  std::unique_ptr<app::Cluster> cluster;
#ifdef MMRL_WITH_MPI
  if (app::LaunchedByMpirun()) cluster = app::MakeMpiCluster(&argc, &argv);
#endif
  const int rank = cluster ? cluster->Rank() : 0;
  CLI::App app{
      "mmrl: multi-module model-based RL (Takahashi, Edazawa & Asada) on a Box2D soccer field,\n"
      "evaluated in parallel batches. Configs are YAML; any setting can be overridden as key=value\n"
      "(see `mmrl keys`). Same config and seed give the same results at any thread count."};
  app.require_subcommand(1);
  app.set_version_flag("--version", fmt::format("mmrl {} (revision {})", bench::Version(), bench::BuildRevision()),
                       "Print the version and the source revision this binary was built from (as summary.json "
                       "records it), and exit");

  std::string config_path;
  std::vector<std::string> overrides;
  auto* check = app.add_subcommand("check",
                                   "Validate a config (and key=value overrides) without running anything;\n"
                                   "print every setting with where its value came from");
  check->add_option("config", config_path, "YAML config file")->required();
  check->add_option("overrides", overrides, "dotted key=value overrides, e.g. opponent.speed=0.5");

  bool markdown = false;
  auto* keys = app.add_subcommand("keys", "List every config key with its default, unit, allowed range and meaning");
  keys->add_flag("--markdown", markdown, "print a Markdown table");

  std::string policy = "chaser";
  int trials = 0, threads = 0;
  bool json = false;
  auto* run_trials = app.add_subcommand("trials",
                                        "Run a batch of trials of an agent that needs no learning\n"
                                        "(random, chaser) and print its outcomes and result hash");
  run_trials->add_option("config", config_path, "YAML config file")->required();
  run_trials->add_option("overrides", overrides, "dotted key=value overrides, e.g. eval.trials=500");
  run_trials->add_option("--policy", policy, "agent: random or chaser")->capture_default_str();
  run_trials->add_option("--trials,-n", trials, "number of trials (default: eval.trials from the config)")
      ->check(app::PositiveNumber());
  run_trials->add_option("--threads,-j", threads, "worker threads (0 = all cores)")->check(app::ThreadCount());
  run_trials->add_flag("--json", json, "print a machine-readable summary on stdout");

  std::string out_dir;
  auto* run = app.add_subcommand(
      "run",
      "The paper's experiment: explore randomly, fit the forward models, plan every module, evaluate\n"
      "every agent of eval.agents on the same trial seeds, write the report");
  run->add_option("config", config_path, "YAML config file")->required();
  run->add_option("overrides", overrides, "dotted key=value overrides, e.g. gate.lambda=30");
  run->add_option("--out,-o", out_dir, "output folder (default: out/<config name>)");
  run->add_option("--trials,-n", trials, "trials per agent (default: eval.trials)")->check(app::PositiveNumber());
  run->add_option("--threads,-j", threads, "worker threads (0 = all cores)")->check(app::ThreadCount());
  std::string db;
  run->add_option("--db", db,
                  "also store every result in this SQLite results store (created if missing; see `mmrl report`)");
  bool force = false;  // one flag, on each command that writes a folder (only one command runs)
  constexpr const char* kForceHelp =
      "write into an existing folder that is not an mmrl output folder (one without .mmrl-output)";
  run->add_flag("--force", force, kForceHelp);
  bool no_figures = false;
  run->add_flag("--no-figures", no_figures,
                "write the report without its PNG figures (no matplotlib run: faster, or where it is missing)");
  bool run_allow_revision_change = false;
  run->add_flag("--allow-revision-change", run_allow_revision_change,
                "write into a run of the same name stored by another revision of mmrl (only sound if the change cannot "
                "alter results)");

  app::SweepRequest sweep_request;
  auto* sweep = app.add_subcommand(
      "sweep",
      "Run a sweep: a sweep file (configs/sweep_gate.yaml) or a config with sweep expressions, e.g.\n"
      "  mmrl sweep configs/paper.yaml gate.lambda=5,10,20,40 gate.window=range(5,65,10) --db out/gate.db\n"
      "Expressions: key=a,b,c  key=range(start,stop[,step])  key=logrange(start,stop,num)\n"
      "  key=sample(interval(lo,hi)|loginterval(lo,hi)|range(...),n=N,seed=S)  zip(k1,k2)=(a,b),(c,d)\n"
      "  key=value (fixed). Every point is validated before any work. Stages are cached by the settings they\n"
      "read; results go into the store unit by unit, and the same command again resumes. The report is\n"
      "drawn from the store (see configs/sweep_examples.yaml for every form). Adaptive budgets:\n"
      "  eval.adaptive.enabled=true stops a gated agent's trials on a learning seed once its comparison with\n"
      "  eval.adaptive.baseline is decided (anytime-valid, error <= eval.adaptive.alpha; "
      "configs/sweep_gate_adaptive.yaml)");
  sweep->add_option("sweep", sweep_request.path, "sweep file (with a top-level `base:`) or config file")->required();
  sweep->add_option("exprs", sweep_request.exprs, "sweep expressions and key=value overrides");
  sweep->add_option("--db", sweep_request.db, "results store (default: <out>/results.db)");
  sweep->add_option("--out,-o", sweep_request.out, "report folder (default: out/<name>)");
  sweep->add_option("--name", sweep_request.name,
                    "run name in the store (default: the sweep file's name, or <config name>-sweep)");
  sweep->add_option("--threads,-j", sweep_request.threads, "worker threads (0 = all cores)")->check(app::ThreadCount());
  sweep
      ->add_option("--traces", sweep_request.traces,
                   "also store the per-step trace (positions, true behaviour, module, gates) of the first N trials of\n"
                   "every gated agent at every point and learning seed (table traces)")
      ->check(app::NonNegativeNumber());
  sweep->add_flag("--dry-run", sweep_request.dry_run, "validate and list the points, run nothing");
  sweep->add_flag("--force", sweep_request.force, kForceHelp);
  sweep->add_flag("--no-figures", sweep_request.no_figures,
                  "write the sweep report without its PNG figures (no matplotlib run)");
  sweep->add_option("--shard", sweep_request.shard,
                    "i/N: run job-array shard i of N (0 <= i < N) into its own store (default <out>/shard-i-of-N.db),\n"
                    "e.g. --shard $SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT; join the N stores with `mmrl merge`.\n"
                    "Under mpirun (mpirun -np K mmrl sweep ...) the ranks share the units instead: no --shard");

  std::vector<std::string> merge_shards;
  std::string merge_db, merge_out;
  auto* merge =
      app.add_subcommand("merge",
                         "Join the stores of a sweep's job-array shards (mmrl sweep ... --shard i/N) into one\n"
                         "store whose rows are those of the sweep run unsharded. Refuses shards of different\n"
                         "runs, configs or builds, and missing or overlapping shards, before writing anything;\n"
                         "never changes the shards; merging again is a no-op");
  merge->add_option("shards", merge_shards, "the N shard stores")->required();
  merge->add_option("--db", merge_db, "the merged store (created if missing)")->required();
  merge->add_option("--out,-o", merge_out, "also write the sweep report into this folder");
  merge->add_flag("--force", force, kForceHelp);
  sweep->add_flag("--allow-revision-change", sweep_request.allow_revision_change,
                  "resume a run stored by another revision of mmrl (only sound if the change cannot alter results)");

  std::string report_db, report_out, report_run;
  auto* report = app.add_subcommand("report",
                                    "Write the report of a stored run (report.md/.html) or sweep (sweep.md/.html,\n"
                                    "heatmaps, line plots) from the results store alone");
  report->add_option("db", report_db, "results store")->required();
  report->add_option("--out,-o", report_out, "report folder")->required();
  report->add_option("--run", report_run, "which run of the store (needed when it holds several)");
  report->add_flag("--force", force, kForceHelp);

  std::string export_db, export_csv, export_run;
  bool export_allow_unfinished = false;
  auto* export_cmd =
      app.add_subcommand("export",
                         "Export every stored trial as CSV (trials.csv, points.csv, and stops.csv: where\n"
                         "adaptive units stopped), for pandas or R");
  export_cmd->add_option("db", export_db, "results store")->required();
  export_cmd->add_option("--csv", export_csv, "output folder")->required();
  export_cmd->add_option("--run", export_run, "which run of the store (needed when it holds several)");
  export_cmd->add_flag("--force", force, kForceHelp);
  export_cmd->add_flag(
      "--allow-unfinished", export_allow_unfinished,
      "export an unfinished run as it is (refused otherwise, as by report); missing.csv names what is missing");

  app::PlanRequest plan_request;
  auto* plan = app.add_subcommand("plan",
                                  "Solve an MDP folder in the benchmark format (gen_mdp.py, mmrl export-mdp) and\n"
                                  "print sweeps, time per sweep, time to converge, the error bound and peak memory");
  plan->add_option("--mdp", plan_request.mdp_dir,
                   "folder with Pb_<a>.mtx, Po_<a>.mtx, [P_<a>.mtx,] R.mtx, terminal.txt")
      ->required();
  plan->add_option("--method", plan_request.method, "value-iteration or policy-iteration")->capture_default_str();
  plan->add_option("--form", plan_request.form,
                   "factored (Kronecker factors), explicit (joint matrices,\n"
                   "our CSR sweep) or explicit-cholmod (joint matrices, cholmod_sdmult)")
      ->capture_default_str();
  plan->add_option("--gamma", plan_request.discount, "discount")->capture_default_str();
  plan->add_option("--tolerance", plan_request.tolerance, "stop when the Bellman residual is below this")
      ->capture_default_str();
  plan->add_option("--max-iterations", plan_request.max_iterations, "sweep (or improvement) cap")
      ->capture_default_str()
      ->check(app::PositiveNumber());
  plan->add_option("--threads,-j", plan_request.threads, "workers for a sweep's blocks (0 = all cores)")
      ->capture_default_str()
      ->check(app::ThreadCount());
  plan->add_flag("--json", plan_request.json, "one JSON object; keys name their units (ms_per_sweep, peak_rss_mib)");
  plan->add_option("--save-v", plan_request.save_v, "write V as raw float64 in state order s = b * no + o");

  std::string module = "stop", export_out;
  bool with_joint = false;
  auto* export_mdp = app.add_subcommand("export-mdp",
                                        "Explore and fit a config, then write one module's model in the\n"
                                        "benchmark MDP format (so other solvers can run on it)");
  export_mdp->add_option("config", config_path, "YAML config file")->required();
  export_mdp->add_option("overrides", overrides, "dotted key=value overrides");
  export_mdp->add_option("--module", module, "module name (a behaviour, e.g. stop) or pooled")->capture_default_str();
  export_mdp->add_option("--out,-o", export_out, "output folder")->required();
  export_mdp->add_flag("--joint", with_joint, "also write the explicit joint matrices P_<a>.mtx (K^4 entries each)");
  export_mdp->add_option("--threads,-j", threads, "worker threads (0 = all cores)")->check(app::ThreadCount());

  app::PowerRequest power_request;
  auto* power = app::AddPowerCommand(app, power_request);

  app::ScalingRequest scaling_request;
  auto* scaling = app::AddScalingCommand(app, scaling_request);

  app::IdentifiabilityRequest identifiability_request;
  auto* identifiability = app::AddIdentifiabilityCommand(app, identifiability_request);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // One message, from rank 0; every bad command line exits 2, as every other bad input does, and
    // the values it echoes are shown with their control characters escaped.
    if (e.get_exit_code() == 0) return rank == 0 ? app.exit(e) : 0;  // --help
    if (rank == 0) {
      std::fprintf(stderr, "%s\nRun with --help for more information.\n", bench::Printable(e.what()).c_str());
    }
    return 2;
  }
  try {
    // One rank has no one to serve: it runs as a plain process (the same results, no server thread).
    if (*sweep) return app::SweepCommand(sweep_request, cluster && cluster->Size() > 1 ? cluster.get() : nullptr);
    if (*run && cluster && cluster->Size() > 1) {
      return app::RunOnRanks(*cluster, {config_path, overrides, threads, trials, out_dir, db, run_allow_revision_change,
                                        force, no_figures});
    }
    if (cluster && rank != 0) return 0;  // the other commands run on rank 0 alone
    if (*run)
      return RunPaper(
          {config_path, overrides, threads, trials, out_dir, db, run_allow_revision_change, force, no_figures});
    if (*report) return app::ReportCommand(report_db, report_out, report_run, force);
    if (*merge) return app::MergeCommand(merge_shards, merge_db, merge_out, force);
    if (*scaling) return app::ScalingCommand(scaling_request);
    if (*export_cmd) return app::ExportCommand(export_db, export_csv, export_run, export_allow_unfinished, force);
    if (*check) return Check(config_path, overrides);
    if (*keys) return Keys(markdown);
    if (*run_trials) return RunTrials(config_path, overrides, policy, trials, threads, json);
    if (*plan) return app::Plan(plan_request);
    if (*identifiability) return app::IdentifiabilityCommand(identifiability_request);
    if (*export_mdp) return app::ExportMdp(config_path, overrides, module, export_out, with_joint, threads);
    if (*power) {
      fmt::print("{}", app::PowerReport(power_request));
      return 0;
    }
  } catch (const std::exception& e) {
    const bool input = dynamic_cast<const bench::StoreError*>(&e) || dynamic_cast<const bench::MdpFileError*>(&e) ||
                       dynamic_cast<const bench::ConfigError*>(&e) ||
                       dynamic_cast<const reports::OutputFolderError*>(&e);
    std::fprintf(stderr, "error: %s\n", bench::Printable(e.what()).c_str());  // input echoed never drives the terminal
    // On MPI ranks the others may be waiting for this one: end the job rather than leave them.
    if (cluster && cluster->Size() > 1) cluster->Abort(input ? 2 : 1);
    return input ? 2 : 1;
  }
  return 0;
}
