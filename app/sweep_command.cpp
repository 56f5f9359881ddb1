#include "app/sweep_command.h"

#include <CLI/CLI.hpp>

#include "app/cli_checks.h"
#include "app/command.h"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <optional>
#include <stdexcept>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "app/cluster.h"
#include "app/record_store.h"
#include "app/store_commands.h"
#include "app/store_sink.h"
#include "bench/config/config_error.h"
#include "bench/config/sweep.h"
#include "bench/experiment/sweep_runner.h"
#include "bench/experiment/sweep_spec.h"
#include "bench/runner/progress.h"
#include "bench/runner/threads.h"
#include "common/params.h"
#include "reports/output_folder.h"
#include "reports/sweep_report.h"

namespace mmrl::app {
namespace {

namespace fs = std::filesystem;

// The progress line of a sweep on several ranks, counted where the trials are stored (rank 0):
// trials stored over the budget left when the run started, trials/s, time left.
class ProgressRecords final : public ForwardingRecords {
 public:
  ProgressRecords(RecordStore& inner, long budget, int trials_per_unit, int ranks, bool enabled)
      : ForwardingRecords(inner),
        left_(budget),
        per_unit_(trials_per_unit),
        ranks_(ranks),
        enabled_(enabled),
        start_(std::chrono::steady_clock::now()) {}
  ~ProgressRecords() override {
    if (enabled_ && done_ > 0) std::fprintf(stderr, "\n");
  }
  void SaveAgent(int point, int learn_seed, int agent_index, const records::AgentRecord& agent) override {
    inner_.SaveAgent(point, learn_seed, agent_index, agent);
    std::lock_guard lock(mutex_);
    done_ += static_cast<long>(agent.trials.size());
    if (agent.stop) left_ -= per_unit_ - static_cast<long>(agent.trials.size());  // an adaptive unit's unused budget
    ++units_;
    if (!enabled_) return;
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const double rate = s > 0 ? static_cast<double>(done_) / s : 0.0;
    fmt::print(stderr, "\rsweep on {} ranks: {} units, {}/{} trials, {:.0f} trials/s, {:.0f} s left   ", ranks_, units_,
               done_, left_, rate, rate > 0 ? static_cast<double>(left_ - done_) / rate : 0.0);
    std::fflush(stderr);
  }

 private:
  std::mutex mutex_;
  long left_, done_ = 0, units_ = 0, per_unit_;
  int ranks_;
  bool enabled_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace

std::pair<int, int> ParseShard(const std::string& text) {
  const std::size_t slash = text.find('/');
  auto number = [&](const std::string& s) {
    if (s.empty() || s.size() > 6 || s.find_first_not_of("0123456789") != std::string::npos) return -1;
    return std::stoi(s);
  };
  const int i = slash == std::string::npos ? -1 : number(text.substr(0, slash));
  const int n = slash == std::string::npos ? -1 : number(text.substr(slash + 1));
  if (i < 0 || n < 1 || i >= n) {
    throw std::invalid_argument("--shard '" + text +
                                "': expected i/N with 0 <= i < N (e.g. --shard 0/4; Slurm: "
                                "--shard $SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT)");
  }
  return {i, n};
}

void WarnIfOverbound(const Cluster& cluster, int threads) {
  const int cores = cluster.BoundCores();
  if (cluster.Rank() != 0 || cores <= 0 || threads <= cores) return;
  fmt::print(
      stderr,
      "warning: mpirun bound this rank to {} core(s) but --threads {} runs {} threads on them; give each rank its "
      "cores (mpirun --map-by slot:PE={} ...) or let it use any (mpirun --bind-to none ...)\n",
      cores, threads, threads, threads);
}

ServedCounts::ServedCounts(const Cluster& cluster, bench::ResultStore& store, LocalRecords& records)
    : cluster_(cluster),
      store_(store),
      records_(records),
      served_(cluster.Served()),
      writes_(records.Writes()),
      commits_(store.Commits()) {}

void ServedCounts::Record() {
  records_.Tick(true);
  const long served = cluster_.Served() - served_, writes = records_.Writes() - writes_,
             commits = store_.Commits() - commits_;
  store_.WriteRunInfo("mpi_requests", std::to_string(served));
  store_.WriteRunInfo("mpi_writes", std::to_string(writes));
  store_.WriteRunInfo("mpi_commits", std::to_string(commits));
  store_.WriteRunInfo("mpi_requests_by_op", cluster_.ServedByOp());
  fmt::print("rank 0 served {} requests and stored {} writes in {} transactions\n", served, writes, commits);
}

namespace {

// What a sweep command resolved before any work: the points, names, folders and the store.
struct SweepPlan {
  std::optional<std::pair<int, int>> shard;
  std::vector<bench::SweepPointConfig> points;
  bench::SweepSpec spec;
  bench::ExperimentConfig base;
  std::string name, out, db;
  bool file = false;
  std::optional<bench::ResultStore> store;  ///< rank 0 only
  std::optional<bench::ShardShare> share;
  long budget = 0, resumed_units = 0;  ///< MPI: the trials left to run, the units stored before this session
  std::string verdict;                 ///< MPI: this rank's error, agreed on by all ranks
  std::vector<int> threads_by_rank;    ///< MPI, rank 0: each rank's worker threads

  const bench::ExperimentConfig& First() const { return points.empty() ? base : points.front().config; }
};

// Every rank reads the sweep itself (the same files give the same points): expands and checks it,
// names the run, its folder and its store. Throws without a cluster; on ranks, keeps the error as
// the verdict (a rank other than 0 that alone failed ends the job).
void ResolveSweep(const SweepRequest& request, Cluster* cluster, SweepPlan& plan) {
  const int rank = cluster ? cluster->Rank() : 0;
  try {
    if (!request.shard.empty()) plan.shard = ParseShard(request.shard);
    if (plan.shard && cluster)
      throw std::invalid_argument("--shard is for job arrays without MPI: under mpirun the ranks share the units");
    plan.file = bench::IsSweepFile(request.path);
    plan.spec =
        plan.file ? bench::LoadSweep(request.path, request.exprs) : bench::LoadSweepArgs(request.path, request.exprs);
    plan.base = bench::LoadExperimentConfig(plan.spec.base_path);
    for (const auto& p : bench::Expand(plan.spec)) {
      plan.points.push_back(
          {p.index, p.id, p.overrides, bench::LoadExperimentConfig(plan.spec.base_path, p.overrides)});
    }
    plan.name = !request.name.empty() ? request.name
                : plan.file           ? fs::path(request.path).stem().string()
                                      : plan.base.name + "-sweep";
    if (!SafeFileName(plan.name)) {  // it names the default folder out/<name>: never a path
      throw bench::ConfigError(
          fmt::format("{}: expected a plain name (letters, digits, '.', '_', '-', not starting with '.', at most {} "
                      "characters), got '{}'{}",
                      request.name.empty() ? "the sweep file's name" : "--name", kMaxFileName,
                      bench::Printable(plan.name.size() > 80 ? plan.name.substr(0, 80) + "..." : plan.name),
                      request.name.empty() ? "; give one with --name" : ""));
    }
    plan.out = request.out.empty() ? "out/" + plan.name : request.out;
    // Rank 0 alone: it writes the folder, and another rank could look while rank 0 creates it.
    if (rank == 0) {
      reports::CheckOutputFolder(request.out.empty() ? "the default folder" : "--out", plan.out, request.force);
    }
    const std::string default_db =
        plan.shard ? fmt::format("{}/shard-{}-of-{}.db", plan.out, plan.shard->first, plan.shard->second)
                   : plan.out + "/results.db";
    plan.db = request.db.empty() ? default_db : request.db;
    bench::CheckSweepPoints(plan.points, {request.threads, false});  // before the store is opened (and in a dry run)
  } catch (const std::exception& e) {
    if (!cluster) throw;
    plan.verdict = e.what();  // rank 0 names it, or a rank that alone failed (CompareRanks)
  }
}

// How the store names the sweep: its file's name, or "command-line sweep".
std::string SweepText(const SweepRequest& request, const SweepPlan& plan) {
  return plan.file ? "sweep file " + fs::path(request.path).filename().string() : "command-line sweep";
}

// Under MPI, before any work: every rank shows rank 0 what it was asked to run.
void CompareSweepRanks(const SweepRequest& request, Cluster& cluster, SweepPlan& plan) {
  std::string identity;
  if (plan.verdict.empty()) {
    identity = RankIdentity(
        SweepIdentity(plan.name, plan.spec.base_path, plan.base, plan.points, SweepText(request, plan)), plan.db);
  }
  RankAgreement agreement = CompareRanks(cluster, plan.verdict, identity, bench::EffectiveThreads(request.threads));
  if (cluster.Rank() != 0) return;
  plan.verdict = agreement.verdict;
  plan.threads_by_rank = std::move(agreement.threads);
}

// The sweep's first lines: its size, where it runs, which agents may stop early.
void PrintSweep(const SweepRequest& request, const Cluster* cluster, const SweepPlan& plan) {
  const bench::ExperimentConfig& first = plan.First();
  fmt::print(
      "sweep {}: {} points x {} learning seeds x {} trials per agent, base {}{}\n", plan.name, plan.points.size(),
      first.learn.seeds, first.eval.trials, plan.spec.base_path,
      cluster ? fmt::format(", on {} MPI ranks x {} threads", cluster->Size(), bench::EffectiveThreads(request.threads))
      : plan.shard ? fmt::format(", shard {}/{}", plan.shard->first, plan.shard->second)
                   : std::string());
  if (first.eval.adaptive.enabled) {  // say up front which agents may stop early, and by what rule
    std::string stopping;
    for (const auto& agent : first.eval.agents) {
      if (bench::Adaptive(first, agent)) stopping += (stopping.empty() ? "" : ", ") + agent;
    }
    fmt::print(
        "adaptive budgets: {} stop a learning seed once decided against {} (e-value >= 1/{:g}, looked at every {} "
        "trials){}\n",
        stopping.empty() ? std::string("no agent") : stopping, first.eval.adaptive.baseline, first.eval.adaptive.alpha,
        first.eval.adaptive.block,
        stopping.empty() ? ": none of the listed agents both reads the gate and may stop" : "");
  }
  std::fflush(stdout);
}

// Rank 0: opens (or resumes) the store, checks a resumed run is the same shard, records the scale;
// under MPI also the point set-ups and what is left to run, before the other ranks start.
void OpenSweepStore(const SweepRequest& request, const Cluster* cluster, SweepPlan& plan) {
  const std::string sweep_text = SweepText(request, plan);
  {
    // The store first, then the folder's marker: a store refused (a foreign file) leaves the
    // folder as it was, and a folder created for it is removed again.
    const CreatedFolders created(plan.db);
    plan.store.emplace(bench::ResultStore::Open(
        plan.db, SweepIdentity(plan.name, plan.spec.base_path, plan.base, plan.points, sweep_text),
        RunStoreOptions(request.allow_revision_change)));
    created.Keep();
  }
  if (request.db.empty()) reports::MarkOutputFolder(plan.out);  // the store lives in the output folder
  bench::ResultStore& store = *plan.store;
  const auto info = store.ReadRunInfo();
  const std::string stored_shard = info.count("shard") ? info.at("shard") : "";
  const std::string asked = plan.shard ? fmt::format("{}/{}", plan.shard->first, plan.shard->second) : "";
  if (store.Resumed() && stored_shard != asked) {
    throw bench::StoreError(plan.db + ": the run '" + plan.name + "' there is " +
                            (stored_shard.empty() ? "not a shard" : "shard " + stored_shard) + "; asked for " +
                            (asked.empty() ? "the whole sweep" : "shard " + asked) + ": use its own store (--db)");
  }
  if (plan.shard) {
    plan.share.emplace(plan.points, plan.shard->first, plan.shard->second);
    store.WriteRunInfo("shard", asked);
  }
  store.WriteScale(cluster ? cluster->Size() : 1, bench::EffectiveThreads(request.threads));
  if (cluster) store.WriteRunInfo("threads_by_rank", fmt::format("{}", fmt::join(plan.threads_by_rank, ",")));
  if (store.Resumed()) fmt::print("resuming the run '{}' in {}\n", plan.name, plan.db);
  if (!cluster) return;
  // Before the other ranks are told to start: they would wait on a rank 0 that failed here.
  WritePointSetups(store, plan.points);
  for (const auto& p : plan.points)
    plan.budget += static_cast<long>(p.config.eval.agents.size()) * p.config.eval.trials * p.config.learn.seeds;
  for (const auto& t : store.TrialCounts()) plan.budget -= t.done;
  for (const auto& p : plan.points) {
    for (int k = 0; k < p.config.learn.seeds; ++k) {
      for (const auto& agent : p.config.eval.agents) {
        plan.resumed_units +=
            LocalRecords(store).HasAgent(p.index, k, agent, bench::Adaptive(p.config, agent), p.config.eval.trials);
      }
    }
  }
}

// Runs the units: on the ranks (rank 0 serving the store) or in this process; the counts.
bench::SweepCounts RunSweepUnits(const SweepRequest& request, Cluster* cluster, SweepPlan& plan) {
  if (!cluster) {
    StoreSink sink(*plan.store, plan.points, plan.share ? &*plan.share : nullptr);
    return bench::RunSweep(plan.points, plan.spec.base_path, {request.threads, bench::StderrIsTerminal()}, &sink,
                           request.traces)
        .counts;
  }
  WarnIfOverbound(*cluster, request.threads);
  std::optional<LocalRecords> local;
  std::optional<ProgressRecords> progress;
  std::optional<ServedCounts> served;
  if (cluster->Rank() == 0) {
    local.emplace(*plan.store, kGroupCommit);
    local->StartQueue(plan.points, cluster->Size());
    progress.emplace(*local, plan.budget, plan.First().eval.trials, cluster->Size(), bench::StderrIsTerminal());
    served.emplace(*cluster, *plan.store, *local);
  }
  bench::SweepCounts c = cluster->Run(progress ? &*progress : nullptr, [&](RecordStore& records) {
    StoreSink sink(records, plan.points);
    return bench::RunSweep(plan.points, plan.spec.base_path, {request.threads, false}, &sink, request.traces).counts;
  });
  if (served) served->Record();
  c.eval_resumed = plan.resumed_units;
  return c;
}

// Rank 0, once every unit is stored: what was run and reused, and the report drawn from the store.
int FinishSweep(const SweepRequest& request, int ranks, SweepPlan& plan, const bench::SweepCounts& c, double seconds) {
  plan.store->MarkEnded();
  const std::string reuse = fmt::format(
      "Explored {} time(s), reused an exploration {} time(s), read {} back from the store; learned {} system(s), "
      "reused {}; ran {} units of (point, learning seed, agent), shared {} between points, read {} back from the "
      "store.",
      c.explored, c.explore_reused, c.explore_resumed, c.learned, c.learn_reused, c.evaluated, c.eval_reused,
      c.eval_resumed);
  fmt::print("{}{}\n{} trials run in {:.1f} s{}\n", reuse, ranks > 1 ? " (summed over ranks)" : "", c.trials_run,
             seconds, c.traces > 0 ? fmt::format("; {} per-step traces stored (table traces)", c.traces) : "");
  if (plan.shard) {
    fmt::print("store: {} (shard {}); when every shard is done: mmrl merge SHARD_DBS... --db FILE\n", plan.db,
               request.shard);
    return 0;
  }
  reports::SweepRecord sweep = ReadSweep(*plan.store);  // the report is drawn from the store alone
  sweep.seconds = seconds;
  sweep.reuse = reuse;
  const reports::ReportFiles files =
      request.no_figures ? reports::WriteSweepReport(sweep, reports::SummariseSweep(sweep), plan.out, "")
                         : reports::WriteSweepReport(sweep, reports::SummariseSweep(sweep), plan.out);
  if (!files.figures && !request.no_figures) fmt::print(stderr, "warning: no figures: {}\n", files.figure_message);
  fmt::print("store: {}\nreport: {}/sweep.md (and sweep.html, sweep.csv)\n", plan.db, plan.out);
  return 0;
}

}  // namespace

int SweepCommand(const SweepRequest& request, Cluster* cluster) {
  const int rank = cluster ? cluster->Rank() : 0, ranks = cluster ? cluster->Size() : 1;
  SweepPlan plan;
  ResolveSweep(request, cluster, plan);
  if (cluster) CompareSweepRanks(request, *cluster, plan);
  if (rank == 0 && plan.verdict.empty()) PrintSweep(request, cluster, plan);
  if (request.dry_run) {
    if (cluster && !cluster->Agree(plan.verdict).empty()) {
      if (rank == 0) fmt::print(stderr, "error: {}\n", plan.verdict);
      return 2;
    }
    if (rank == 0) {
      for (const auto& p : plan.points) fmt::print("  point {}: {}\n", p.index, p.id);
    }
    return 0;
  }
  if (rank == 0 && plan.verdict.empty()) {
    try {
      OpenSweepStore(request, cluster, plan);
    } catch (const std::exception& e) {
      if (!cluster) throw;
      plan.verdict = e.what();
    }
  }
  if (cluster && !cluster->Agree(plan.verdict).empty()) {
    if (rank == 0) fmt::print(stderr, "error: {}\n", plan.verdict);  // once, from rank 0; the job ends cleanly
    return 2;
  }
  if (plan.share && plan.share->Owned() == 0) {
    fmt::print(
        "shard {}: no units (the sweep has {} learned systems, one per learning seed and learn setting, dealt out in "
        "turn)\n",
        request.shard, plan.share->Systems());
  }
  const auto start = std::chrono::steady_clock::now();
  const bench::SweepCounts c = RunSweepUnits(request, cluster, plan);
  if (rank != 0) return 0;
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return FinishSweep(request, ranks, plan, c, seconds);
}

CLI::App* AddSweepCommand(CLI::App& app, SweepRequest& request) {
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
  sweep->add_option("sweep", request.path, "sweep file (with a top-level `base:`) or config file")->required();
  sweep->add_option("exprs", request.exprs, "sweep expressions and key=value overrides");
  sweep->add_option("--db", request.db, "results store (default: <out>/results.db)");
  sweep->add_option("--out,-o", request.out, "report folder (default: out/<name>)");
  sweep->add_option("--name", request.name,
                    "run name in the store (default: the sweep file's name, or <config name>-sweep)");
  sweep->add_option("--threads,-j", request.threads, "worker threads (0 = all cores)")->check(ThreadCount());
  sweep
      ->add_option("--traces", request.traces,
                   "also store the per-step trace (positions, true behaviour, module, gates) of the first N trials of\n"
                   "every gated agent at every point and learning seed (table traces)")
      ->check(NonNegativeNumber());
  sweep->add_flag("--dry-run", request.dry_run, "validate and list the points, run nothing");
  sweep->add_flag("--force", request.force, kForceHelp);
  sweep->add_flag("--no-figures", request.no_figures,
                  "write the sweep report without its PNG figures (no matplotlib run)");
  sweep->add_option("--shard", request.shard,
                    "i/N: run job-array shard i of N (0 <= i < N) into its own store (default <out>/shard-i-of-N.db),\n"
                    "e.g. --shard $SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT; join the N stores with `mmrl merge`.\n"
                    "Under mpirun (mpirun -np K mmrl sweep ...) the ranks share the units instead: no --shard");

  sweep->add_flag("--allow-revision-change", request.allow_revision_change,
                  "resume a run stored by another revision of mmrl (only sound if the change cannot alter results)");
  return sweep;
}

}  // namespace mmrl::app
