// The commands that read or write a results store: `mmrl report DB`, `mmrl export DB`, and the
// storing half of `mmrl run --db` and `mmrl sweep`.
#pragma once

#include <string>
#include <vector>

#include "bench/experiment/experiment.h"
#include "bench/store/result_store.h"
#include "reports/sweep_summary.h"

namespace mmrl::app {

/// Stores a finished run as point 0 of run `result.config.name` in the store at `db` (created if
/// missing; storing the same run again is a no-op, a different config is refused naming the keys).
void StoreRun(const std::string& db, const bench::ExperimentResult& result, const std::vector<std::string>& overrides);

/// The sweep a store holds, as the sweep report reads it.
reports::SweepRecord ReadSweep(const bench::ResultStore& store);

/// `mmrl report DB --out DIR [--run NAME]`: the run report (one point) or the sweep report.
int ReportCommand(const std::string& db, const std::string& out_dir, const std::string& run);

/// `mmrl export DB --csv DIR [--run NAME]`: trials.csv (every trial of every point) and points.csv.
int ExportCommand(const std::string& db, const std::string& csv_dir, const std::string& run);

}  // namespace mmrl::app
