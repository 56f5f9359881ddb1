// Writes a run's output folder: trials.csv (every per-trial result, the source of every number),
// figure_trace.csv, summary.json, report.md, report.html and PNG figures drawn by
// reports/plot_figures.py with matplotlib (started from an argument vector, never a shell). Each
// file is written atomically (atomic_file.h), so a crash never leaves a half-written file in place
// of a good one.
#pragma once

#include <string>

#include "common/records.h"
#include "reports/summary.h"

namespace mmrl::reports {

/// What WriteReport produced.
struct ReportFiles {
  std::string dir;
  bool figures = false;        ///< the PNGs were drawn
  std::string figure_message;  ///< why not, when they were not
};

/// Writes everything into `dir` (created if missing). `python` runs the plot script
/// (empty: no figures).
ReportFiles WriteReport(const RunRecord& result, const Summary& summary, const std::string& dir,
                        const std::string& python = "/usr/bin/python3");

}  // namespace mmrl::reports
