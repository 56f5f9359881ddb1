// Writes a sweep's report folder: sweep.csv (one row per point and gated agent: rate, accuracy,
// and against each baseline the difference, interval, p, Holm and BH adjusted p), sweep.json,
// sweep.md and sweep.html, and the figures drawn by reports/plot_sweep.py (heatmaps of success and
// identification over the first two swept keys with the significant cells marked, line plots with
// interval bands), each with the CSV of the data behind it. Files are written atomically.
#pragma once

#include <string>

#include "reports/report_writer.h"
#include "reports/sweep_summary.h"

namespace mmrl::reports {

/// Writes everything into `dir` (created if missing); `python` runs the plot script (empty: none).
ReportFiles WriteSweepReport(const SweepRecord& sweep, const SweepSummary& summary, const std::string& dir,
                             const std::string& python = "/usr/bin/python3");

}  // namespace mmrl::reports
