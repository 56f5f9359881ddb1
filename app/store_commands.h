// The commands that read or write a results store: `mmrl report DB`, `mmrl export DB`, and the
// storing half of `mmrl run --db` and `mmrl sweep`.
#pragma once

#include <string>
#include <vector>

#include "bench/experiment/experiment.h"
#include "bench/store/result_store.h"
#include "reports/sweep_summary.h"

namespace CLI {
class App;
}

namespace mmrl::app {

/// Opens (or creates) the store at `db` for the run of `config` before any work, so a foreign file
/// or a stored run of the same name with other settings (or, unless allowed, another revision)
/// is refused up front (StoreError).
bench::ResultStore OpenRunStore(const std::string& db, const bench::ExperimentConfig& config, const std::string& path,
                                const std::vector<std::string>& overrides, bool allow_revision_change = false);
/// Stores a finished run as point 0 (storing the same run again is a no-op).
void StoreRun(bench::ResultStore& store, const bench::ExperimentResult& result,
              const std::vector<std::string>& overrides);

/// "" when every point of the stored run holds every unit of every learning seed; else what is
/// missing, in words, "; "-separated (the report refuses such a store: rerun the sweep to finish
/// it), counting every stored row of a unit and naming its first missing trial.
std::string Unfinished(const reports::SweepRecord& sweep, const bench::ResultStore& store);

/// The sweep a store holds, as the sweep report reads it.
reports::SweepRecord ReadSweep(const bench::ResultStore& store);

/// `mmrl report DB --out DIR [--run NAME]`: the run report (one point) or the sweep report.
int ReportCommand(const std::string& db, const std::string& out_dir, const std::string& run, bool force = false);

/// `mmrl export DB --csv DIR [--run NAME] [--allow-unfinished]`: trials.csv (every trial of every
/// point), points.csv, stops.csv (where each unit run with an adaptive budget stopped; only a
/// header without any) and missing.csv (what an unfinished run lacks; refused unless allowed).
int ExportCommand(const std::string& db, const std::string& csv_dir, const std::string& run, bool allow_unfinished,
                  bool force = false);

/// `mmrl merge SHARD... --db FILE [--out DIR]`: joins job-array shard stores (store_merge.h), then
/// writes the sweep report when asked.
int MergeCommand(const std::vector<std::string>& shards, const std::string& db, const std::string& out_dir,
                 bool force = false);

struct ReportRequest {
  std::string db, out, run;
  bool force = false;
};
/// Declares `mmrl report`; ReportCommand runs it.
CLI::App* AddReportCommand(CLI::App& app, ReportRequest& request);

struct ExportRequest {
  std::string db, csv, run;
  bool allow_unfinished = false;
  bool force = false;
};
/// Declares `mmrl export`; ExportCommand runs it.
CLI::App* AddExportCommand(CLI::App& app, ExportRequest& request);

struct MergeRequest {
  std::vector<std::string> shards;
  std::string db, out;
  bool force = false;
};
/// Declares `mmrl merge`; MergeCommand runs it.
CLI::App* AddMergeCommand(CLI::App& app, MergeRequest& request);

}  // namespace mmrl::app
