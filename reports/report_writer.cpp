#include "reports/report_writer.h"

#include <filesystem>

#include "reports/atomic_file.h"
#include "reports/output_folder.h"
#include "reports/report_parts.h"
#include "reports/subprocess.h"

#ifndef MMRL_SOURCE_DIR
#define MMRL_SOURCE_DIR "."
#endif

namespace mmrl::reports {

ReportFiles WriteReport(const RunRecord& r, const Summary& s, const std::string& dir, const std::string& python) {
  namespace fs = std::filesystem;
  OutputFolder folder(dir, "the report of run '" + r.name + "'");
  ReportFiles files;
  files.dir = dir;
  const fs::path d(dir);
  WriteFileAtomically((d / "trials.csv").string(), TrialsCsv(r));
  WriteFileAtomically((d / "figure_trace.csv").string(), TraceCsv(r));
  WriteFileAtomically((d / "survival.csv").string(), SurvivalCsv(s));
  WriteFileAtomically((d / "summary.json").string(), SummaryJson(r, s));
  if (!python.empty()) {
    const ProgramResult plot = RunProgram({python, std::string(MMRL_SOURCE_DIR) + "/reports/plot_figures.py", dir});
    files.figures = plot.exit_code == 0;
    if (!files.figures) files.figure_message = plot.output.empty() ? "could not run " + python : plot.output;
  }
  const std::string md = ReportMarkdown(r, s, files.figures);
  WriteFileAtomically((d / "report.md").string(), md);
  WriteFileAtomically((d / "report.html").string(), MarkdownToHtml(md, r.name + " report"));
  folder.Done();
  return files;
}

}  // namespace mmrl::reports
