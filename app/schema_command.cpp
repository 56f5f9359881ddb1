#include "app/schema_command.h"

#include <CLI/CLI.hpp>

#include <fmt/format.h>

#include "bench/experiment/provenance.h"
#include "bench/store/result_store.h"
#include "common/records.h"
#include "reports/record_schema.h"

namespace mmrl::app {
namespace {

// One declared record: its name, where it is carried and its fields' schema.
struct RecordRow {
  const char* name;
  const char* carried_in;
  std::string (*schema)(bool csv, const std::string& prefix);
  std::string (*markdown)(const std::string&);
  bool csv = false;  ///< a CSV carries it (trials.csv, figure_trace.csv, the export's)
};

const RecordRow kRecords[] = {
    {"TrialRecord", "store table trials; trials.csv (after learn_seed, agent, trial); the MPI wire",
     reports::SchemaJson<records::TrialRecord>, reports::SchemaMarkdownRows<records::TrialRecord>, true},
    {"AgentRecord", "store table agents; summary.json agents' diagnostics; the MPI wire",
     reports::SchemaJson<records::AgentRecord>, reports::SchemaMarkdownRows<records::AgentRecord>},
    {"DiagnosticsRecord", "inside AgentRecord", reports::SchemaJson<records::DiagnosticsRecord>,
     reports::SchemaMarkdownRows<records::DiagnosticsRecord>},
    {"StopRecord", "store table stops; mmrl export's stops.csv (after point, learn_seed, agent)",
     reports::SchemaJson<records::StopRecord>, reports::SchemaMarkdownRows<records::StopRecord>, true},
    {"Contrast", "store table contrasts (the contrasts declared for a point's report)",
     reports::SchemaJson<records::Contrast>, reports::SchemaMarkdownRows<records::Contrast>},
    {"PlanRecord", "store table plans; summary.json planning_seed0", reports::SchemaJson<records::PlanRecord>,
     reports::SchemaMarkdownRows<records::PlanRecord>},
    {"TraceRow", "figure_trace.csv (gates as gate_<module>)", reports::SchemaJson<records::TraceRow>,
     reports::SchemaMarkdownRows<records::TraceRow>, true},
    {"SelfAssignmentRecord", "store table self_assignments; summary.json self_assignment.seeds",
     reports::SchemaJson<records::SelfAssignmentRecord>, reports::SchemaMarkdownRows<records::SelfAssignmentRecord>},
    {"LearnSeedRecord", "one learning seed of a run: its agents, plans and self-assignment",
     reports::SchemaJson<records::LearnSeedRecord>, reports::SchemaMarkdownRows<records::LearnSeedRecord>},
    {"UnitRow", "store table units (what mmrl scaling replays)", reports::SchemaJson<bench::UnitRow>,
     reports::SchemaMarkdownRows<bench::UnitRow>},
};

}  // namespace

std::string SchemaText() {
  std::string out = fmt::format("{{\"mmrl\": {}, \"records\": {{", reports::JsonString(bench::Version()));
  bool first = true;
  for (const auto& row : kRecords) {
    out += fmt::format("{}\n  {}: {{\"carried_in\": {}, \"fields\": {}}}", first ? "" : ",",
                       reports::JsonString(row.name), reports::JsonString(row.carried_in), row.schema(row.csv, ""));
    first = false;
  }
  return out + "\n}}\n";
}

std::string SchemaMarkdown() {
  std::string out = fmt::format(
      "# Result records\n\nWhat mmrl {} writes, from the records' declarations (`common/records.h`; made by "
      "`mmrl schema --markdown`, and a test keeps this page equal to it). `mmrl schema` prints the same as JSON.\n",
      bench::Version());
  for (const auto& row : kRecords) {
    out += fmt::format("\n## {}\n\nCarried in: {}.\n\n| field | type | unit | meaning |\n|---|---|---|---|\n{}",
                       row.name, reports::MarkdownText(row.carried_in), row.markdown(""));
  }
  return out;
}

CLI::App* AddSchemaCommand(CLI::App& app, SchemaRequest& request) {
  auto* cmd = app.add_subcommand(
      "schema",
      "Print the result records mmrl writes (store tables, summary.json, the CSVs) as JSON: each field's\n"
      "name, type, unit, meaning, store column and whether the CSVs carry it, from the records' own\n"
      "declarations. Scripts read field names from here (reports/mmrl_schema.py), not from lists of their own.");
  cmd->add_flag("--markdown", request.markdown, "print Markdown tables instead (docs/records.md)");
  return cmd;
}

int SchemaCommand(const SchemaRequest& request, Cluster*) {
  if (!request.markdown) {
    fmt::print("{}", SchemaText());
    return 0;
  }
  fmt::print("{}", SchemaMarkdown());
  return 0;
}

}  // namespace mmrl::app
