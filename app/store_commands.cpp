#include "app/store_commands.h"

#include <CLI/CLI.hpp>

#include "app/command.h"

#include <filesystem>
#include <limits>

#include <fmt/format.h>

#include "app/declared_plan.h"
#include "app/run_record.h"
#include "app/store_sink.h"
#include "bench/store/store_merge.h"
#include "reports/atomic_file.h"
#include "reports/output_folder.h"
#include "reports/record_csv.h"
#include "reports/report_writer.h"
#include "reports/summary.h"
#include "reports/sweep_report.h"

namespace mmrl::app {
namespace {

std::pair<std::string, std::string> KeyValue(const std::string& override_text) {
  const auto eq = override_text.find('=');
  if (eq == std::string::npos) return {override_text, ""};
  return {override_text.substr(0, eq), override_text.substr(eq + 1)};
}

std::string CsvField(const std::string& s) { return reports::CsvText(s); }

}  // namespace

bench::ResultStore OpenRunStore(const std::string& db, const bench::ExperimentConfig& config, const std::string& path,
                                const std::vector<std::string>& overrides, bool allow_revision_change) {
  const std::vector<bench::SweepPointConfig> points = {{0, "", overrides, config}};
  const CreatedFolders created(db);  // --db dir/x.db creates dir/, removed again when the store is refused
  bench::ResultStore store = bench::ResultStore::Open(db, SweepIdentity(config.name, path, config, points, ""),
                                                      RunStoreOptions(allow_revision_change));
  created.Keep();
  return store;
}

CreatedFolders::CreatedFolders(const std::string& file) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::path up = fs::absolute(file, ec).parent_path();
  while (!up.empty() && !fs::exists(up, ec) && up != up.parent_path()) {
    made_.push_back(up.string());
    up = up.parent_path();
  }
  if (!made_.empty()) fs::create_directories(fs::path(file).parent_path());
}

CreatedFolders::~CreatedFolders() {
  if (keep_) return;
  std::error_code ec;
  for (const auto& dir : made_) std::filesystem::remove(dir, ec);  // an empty folder only: never a file
}

void StoreRun(bench::ResultStore& store, const bench::ExperimentResult& result,
              const std::vector<std::string>& overrides) {
  std::vector<bench::SweepPointConfig> points = {{0, "", overrides, result.config}};
  StoreSink sink(store, points);
  for (const auto& seed : result.seeds) {
    sink.SaveSeed(0, seed);
    for (const auto& run : seed.agents)
      sink.SaveRun(0, seed.index, run, bench::EvaluationSeeds(result.config, seed.index));
  }
  const records::RunRecord record = ToRecord(result);
  store.WritePointSetup(0, record);  // with the figure's choice and the timings
  if (!record.figure.empty()) store.WriteTrace(0, 0, record.figure_agent, record.figure_trial, record.figure);
  store.WriteScale(1, result.threads);
  store.MarkEnded();
}

reports::SweepRecord ReadSweep(const bench::ResultStore& store) {
  reports::SweepRecord sweep;
  const bench::RunIdentity& id = store.Identity();
  sweep.name = id.name;
  sweep.base_config = id.config_path;
  sweep.sweep_text = id.sweep_text;
  sweep.revision = id.revision;
  sweep.seed = id.base_seed;
  const auto points = store.Points();
  // The axes: keys whose value differs between points, in the order the first point lists them.
  for (const auto& o : points.empty() ? std::vector<std::string>{} : points.front().overrides) {
    const auto [key, value] = KeyValue(o);
    bool varies = false;
    for (const auto& p : points) {
      for (const auto& q : p.overrides) {
        const auto [k, v] = KeyValue(q);
        varies |= k == key && v != value;
      }
    }
    if (varies) sweep.axes.push_back(key);
  }
  for (const auto& p : points) {
    reports::SweepPointRecord rec;
    rec.index = p.index;
    rec.id = p.id;
    for (const auto& o : p.overrides) {
      const auto kv = KeyValue(o);
      if (std::find(sweep.axes.begin(), sweep.axes.end(), kv.first) != sweep.axes.end()) rec.settings.push_back(kv);
    }
    rec.run = store.ReadPoint(p.index);
    sweep.seconds += rec.run.total_seconds;  // the work of its points (the sweep command sets its wall time)
    sweep.points.push_back(std::move(rec));
  }
  return sweep;
}

int ReportCommand(const std::string& db, const std::string& out_dir, const std::string& run, bool force,
                  bool no_figures) {
  reports::CheckOutputFolder("--out", out_dir, force);
  const bench::ResultStore store = bench::ResultStore::OpenExisting(db, run);
  if (const std::string missing = Unfinished(store); !missing.empty()) {
    throw bench::StoreError(db + ": run '" + store.Identity().name + "' is unfinished (" + missing +
                            "); rerun the same command to finish it, then report");
  }
  const auto points = store.Points();
  const reports::SweepRecord sweep = ReadSweep(store);
  if (points.size() == 1 && store.Identity().sweep_text.empty()) {
    const records::RunRecord record = store.ReadPoint(points.front().index);
    const reports::ReportFiles files = no_figures
                                           ? reports::WriteReport(record, reports::Summarise(record), out_dir, "")
                                           : reports::WriteReport(record, reports::Summarise(record), out_dir);
    if (!files.figures && !no_figures) fmt::print(stderr, "warning: no figures: {}\n", files.figure_message);
    fmt::print("report: {}/report.md (and report.html, summary.json, trials.csv)\n", out_dir);
    return 0;
  }
  const reports::ReportFiles files = no_figures
                                         ? reports::WriteSweepReport(sweep, reports::SummariseSweep(sweep), out_dir, "")
                                         : reports::WriteSweepReport(sweep, reports::SummariseSweep(sweep), out_dir);
  if (!files.figures && !no_figures) fmt::print(stderr, "warning: no figures: {}\n", files.figure_message);
  fmt::print("report: {}/sweep.md (and sweep.html, sweep.csv, figures with their data as CSV)\n", out_dir);
  return 0;
}

int ExportCommand(const std::string& db, const std::string& csv_dir, const std::string& run, bool allow_unfinished,
                  bool force) {
  reports::CheckOutputFolder("--csv", csv_dir, force);
  const bench::ResultStore store = bench::ResultStore::OpenExisting(db, run);
  // As the report does: an unfinished run is refused (or, when asked, exported with what is missing named).
  const std::string missing = Unfinished(store);
  if (!missing.empty() && !allow_unfinished) {
    throw bench::StoreError(db + ": run '" + store.Identity().name + "' is unfinished (" + missing +
                            "); rerun the same command to finish it, or export what is there with --allow-unfinished");
  }
  const reports::SweepRecord sweep = ReadSweep(store);
  reports::OutputFolder folder(csv_dir, "the CSV export of " + db);
  std::string points = "point,point_id,overrides\n";
  std::string trials = "point,learn_seed,agent,trial," + reports::CsvHeader<records::TrialRecord>() + "\n";
  std::string stops = "point,learn_seed,agent," + reports::CsvHeader<records::StopRecord>() + "\n";
  long rows = 0;
  const auto infos = store.Points();
  for (std::size_t at = 0; at < infos.size(); ++at) {
    const bench::PointInfo& p = infos[at];
    std::string overrides;
    for (const auto& o : p.overrides) overrides += (overrides.empty() ? "" : " ") + o;
    points += fmt::format("{},{},{}\n", p.index, CsvField(p.id), CsvField(overrides));
    const records::RunRecord& record = sweep.points[at].run;
    for (const auto& seed : record.learn_seeds) {
      for (const auto& a : seed.agents) {
        const std::string agent = CsvField(a.name);
        if (const auto& st = a.stop) {  // a unit run with an adaptive budget: where it stopped
          stops += fmt::format("{},{},{},", p.index, seed.index, agent) + reports::CsvRow(*st) + "\n";
        }
        for (std::size_t i = 0; i < a.trials.size(); ++i) {
          trials += fmt::format("{},{},{},{},", p.index, seed.index, agent, i) + reports::CsvRow(a.trials[i]) + "\n";
          ++rows;
        }
      }
    }
  }
  const std::filesystem::path d(csv_dir);
  reports::WriteFileAtomically((d / "points.csv").string(), points);
  reports::WriteFileAtomically((d / "trials.csv").string(), trials);
  reports::WriteFileAtomically((d / "stops.csv").string(), stops);
  std::string missing_csv = "missing\n";
  for (const auto& gap : MissingUnits(store, std::numeric_limits<std::size_t>::max()))
    missing_csv += CsvField(gap) + "\n";
  reports::WriteFileAtomically((d / "missing.csv").string(), missing_csv);
  folder.Done();
  if (!missing.empty())
    fmt::print(stderr, "warning: {}: unfinished, exported as it is; missing.csv lists what is missing\n", db);
  fmt::print("{}: {} trials of {} point(s) -> {}/trials.csv, points.csv, stops.csv, missing.csv\n", db, rows,
             infos.size(), csv_dir);
  return 0;
}

int MergeCommand(const std::vector<std::string>& shards, const std::string& db, const std::string& out_dir, bool force,
                 bool no_figures) {
  if (!out_dir.empty()) reports::CheckOutputFolder("--out", out_dir, force);
  const bench::MergeSummary m = bench::MergeShards(db, shards);
  fmt::print(
      "merged {} of {} shard(s) of run '{}' into {} ({} already there); {} units of (point, learning seed, agent)\n",
      m.merged, m.shards, m.run, db, m.shards - m.merged, m.units);
  if (!out_dir.empty()) return ReportCommand(db, out_dir, m.run, force, no_figures);
  fmt::print("report: mmrl report {} --out DIR\n", db);
  return 0;
}

CLI::App* AddReportCommand(CLI::App& app, ReportRequest& request) {
  auto* report = app.add_subcommand("report",
                                    "Write the report of a stored run (report.md/.html) or sweep (sweep.md/.html,\n"
                                    "heatmaps, line plots) from the results store alone");
  report->add_option("db", request.db, "results store")->required();
  report->add_option("--out,-o", request.out, "report folder")->required();
  report->add_option("--run", request.run, "which run of the store (needed when it holds several)");
  report->add_flag("--force", request.force, kForceHelp);
  report->add_flag("--no-figures", request.no_figures, "write the tables and CSVs only (no matplotlib)");
  return report;
}

CLI::App* AddExportCommand(CLI::App& app, ExportRequest& request) {
  auto* c = app.add_subcommand("export",
                               "Export every stored trial as CSV (trials.csv, points.csv, and stops.csv: where\n"
                               "adaptive units stopped), for pandas or R");
  c->add_option("db", request.db, "results store")->required();
  c->add_option("--csv", request.csv, "output folder")->required();
  c->add_option("--run", request.run, "which run of the store (needed when it holds several)");
  c->add_flag("--force", request.force, kForceHelp);
  c->add_flag("--allow-unfinished", request.allow_unfinished,
              "export an unfinished run as it is (refused otherwise, as by report); missing.csv names what is missing");
  return c;
}

CLI::App* AddMergeCommand(CLI::App& app, MergeRequest& request) {
  auto* merge =
      app.add_subcommand("merge",
                         "Join the stores of a sweep's job-array shards (mmrl sweep ... --shard i/N) into one\n"
                         "store whose rows are those of the sweep run unsharded. Refuses shards of different\n"
                         "runs, configs or builds, and missing or overlapping shards, before writing anything;\n"
                         "never changes the shards; merging again is a no-op");
  merge->add_option("shards", request.shards, "the N shard stores")->required();
  merge->add_option("--db", request.db, "the merged store (created if missing)")->required();
  merge->add_option("--out,-o", request.out, "also write the sweep report into this folder");
  merge->add_flag("--force", request.force, kForceHelp);
  merge->add_flag("--no-figures", request.no_figures, "with --out: the report's tables and CSVs only (no matplotlib)");
  return merge;
}

}  // namespace mmrl::app
