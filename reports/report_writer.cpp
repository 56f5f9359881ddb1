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

void DrawFigures(const std::string& python, const char* script, const std::string& dir, ReportFiles& files) {
  if (python.empty()) return;
  const ProgramResult plot = RunProgram({python, std::string(MMRL_SOURCE_DIR) + "/reports/" + script, dir});
  files.figures = plot.exit_code == 0;
  if (!files.figures) files.figure_message = plot.output.empty() ? "could not run " + python : plot.output;
}

void WriteMarkdownAndHtml(const std::string& dir, const std::string& stem, const std::string& md,
                          const std::string& title) {
  const std::filesystem::path d(dir);
  WriteFileAtomically((d / (stem + ".md")).string(), md);
  WriteFileAtomically((d / (stem + ".html")).string(), MarkdownToHtml(md, title));
}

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
  DrawFigures(python, "plot_figures.py", dir, files);
  WriteMarkdownAndHtml(dir, "report", ReportMarkdown(r, s, files.figures), r.name + " report");
  folder.Done();
  return files;
}

}  // namespace mmrl::reports
