// The pieces of a report folder, each a pure function of the records and their summary
// (internal to reports/; WriteReport in report_writer.h puts them on disk).
#pragma once

#include <string>

#include "common/records.h"
#include "reports/record_json.h"
#include "reports/report_writer.h"
#include "reports/summary.h"

namespace mmrl::reports {

/// Draws a report folder's figures: runs reports/`script` with `python` on `dir` ("" draws none),
/// into files.figures and, when it fails, files.figure_message.
void DrawFigures(const std::string& python, const char* script, const std::string& dir, ReportFiles& files);
/// Writes `md` as `dir`/`stem`.md and, as a page titled `title`, `dir`/`stem`.html.
void WriteMarkdownAndHtml(const std::string& dir, const std::string& stem, const std::string& md,
                          const std::string& title);

/// trials.csv: one row per (learning seed, agent, trial), the source of every number.
std::string TrialsCsv(const RunRecord& r);
/// figure_trace.csv: the traced trial, one row per control step.
std::string TraceCsv(const RunRecord& r);
/// survival.csv: the Kaplan-Meier latency curve of every agent with modules.
std::string SurvivalCsv(const Summary& s);
/// summary.json: every number of the report, machine-readable.
std::string SummaryJson(const RunRecord& r, const Summary& s);
/// report.md; `figures` says whether the PNGs exist.
std::string ReportMarkdown(const RunRecord& r, const Summary& s, bool figures);
/// A self-contained HTML page from the Markdown subset ReportMarkdown writes (headings,
/// paragraphs, lists, pipe tables, images, fenced code, **bold**, `code`).
std::string MarkdownToHtml(const std::string& markdown, const std::string& title);
/// report.md's section on self module assignment ("" without one).
std::string SelfAssignmentMarkdown(const RunRecord& r, const Summary& s);
/// summary.json's "self_assignment" value ("null" without one).
std::string SelfAssignmentJson(const RunRecord& r, const Summary& s);

}  // namespace mmrl::reports
