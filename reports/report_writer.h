// Writes a run's output folder: trials.csv (every per-trial result, the source of every number),
// figure_trace.csv, summary.json, report.md, report.html and PNG figures drawn by
// reports/plot_figures.py with matplotlib. Each file is written to a temporary name and renamed,
// so a crash never leaves a half-written file in place of a good one.
#pragma once

#include <string>

#include "bench/experiment/experiment.h"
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
ReportFiles WriteReport(const bench::ExperimentResult& result, const Summary& summary, const std::string& dir,
                        const std::string& python = "/usr/bin/python3");

/// Writes `text` to `path` atomically (temporary file + rename); throws std::runtime_error.
void WriteFileAtomically(const std::string& path, const std::string& text);

}  // namespace mmrl::reports
