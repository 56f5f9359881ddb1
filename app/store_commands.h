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

/// The folders above `file` that do not exist yet, created on construction and removed again on
/// destruction unless Keep() was called, each only if it is still empty: a refused store leaves
/// no folder behind, and a store whose creation failed midway (a disk error) keeps what it wrote.
class CreatedFolders {
 public:
  explicit CreatedFolders(const std::string& file);
  ~CreatedFolders();
  CreatedFolders(const CreatedFolders&) = delete;
  CreatedFolders& operator=(const CreatedFolders&) = delete;
  void Keep() const { keep_ = true; }

 private:
  std::vector<std::string> made_;  ///< the folders created, innermost first
  mutable bool keep_ = false;
};

/// Opens (or creates, with the folders above it) the store at `db` for the run of `config` before any work, so a
/// foreign file or a stored run of the same name with other settings (or, unless allowed, another revision) is refused
/// up front (StoreError).
bench::ResultStore OpenRunStore(const std::string& db, const bench::ExperimentConfig& config, const std::string& path,
                                const std::vector<std::string>& overrides, bool allow_revision_change = false);
/// Stores a finished run as point 0 (storing the same run again is a no-op).
void StoreRun(bench::ResultStore& store, const bench::ExperimentResult& result,
              const std::vector<std::string>& overrides);

/// The sweep a store holds, as the sweep report reads it.
reports::SweepRecord ReadSweep(const bench::ResultStore& store);

/// `mmrl report DB --out DIR [--run NAME] [--no-figures]`: the run report (one point) or the sweep report.
int ReportCommand(const std::string& db, const std::string& out_dir, const std::string& run, bool force = false,
                  bool no_figures = false);

/// `mmrl export DB --csv DIR [--run NAME] [--allow-unfinished]`: trials.csv (every trial of every
/// point), points.csv, stops.csv (where each unit run with an adaptive budget stopped; only a
/// header without any) and missing.csv (what an unfinished run lacks; refused unless allowed).
int ExportCommand(const std::string& db, const std::string& csv_dir, const std::string& run, bool allow_unfinished,
                  bool force = false);

/// `mmrl merge SHARD... --db FILE [--out DIR]`: joins job-array shard stores (store_merge.h), then
/// writes the sweep report when asked.
int MergeCommand(const std::vector<std::string>& shards, const std::string& db, const std::string& out_dir,
                 bool force = false, bool no_figures = false);

struct ReportRequest {
  std::string db, out, run;
  bool force = false;
  bool no_figures = false;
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
  bool no_figures = false;
};
/// Declares `mmrl merge`; MergeCommand runs it.
CLI::App* AddMergeCommand(CLI::App& app, MergeRequest& request);

}  // namespace mmrl::app
