#include "bench/store/store_tables.h"

namespace mmrl::bench::tables {
namespace {

const std::string kRun = "run INTEGER NOT NULL", kPoint = "point INTEGER NOT NULL",
                  kSeed = "learn_seed INTEGER NOT NULL", kAgent = "agent TEXT NOT NULL";

}  // namespace

const RecordTable<records::Contrast>& Contrasts() {
  static const RecordTable<records::Contrast> t("contrasts", {kRun, kPoint, "contrast_index INTEGER NOT NULL"},
                                                "PRIMARY KEY (run, point, contrast_index)");
  return t;
}

const RecordTable<records::LearnSeedRecord>& LearnSeeds() {
  static const RecordTable<records::LearnSeedRecord> t("learn_seeds", {kRun, kPoint},
                                                       "PRIMARY KEY (run, point, learn_seed)");
  return t;
}

const RecordTable<records::PlanRecord>& Plans() {
  static const RecordTable<records::PlanRecord> t("plans", {kRun, kPoint, kSeed, "module_index INTEGER NOT NULL"},
                                                  "PRIMARY KEY (run, point, learn_seed, module_index)");
  return t;
}

const RecordTable<records::AgentRecord>& Agents() {
  static const RecordTable<records::AgentRecord> t(
      "agents", {kRun, kPoint, kSeed, "agent_index INTEGER NOT NULL"},
      "PRIMARY KEY (run, point, learn_seed, agent_index), UNIQUE (run, point, learn_seed, agent)");
  return t;
}

const RecordTable<records::TrialRecord>& Trials() {
  static const RecordTable<records::TrialRecord> t("trials",
                                                   {kRun, kPoint, kSeed, kAgent, "trial_index INTEGER NOT NULL"},
                                                   "UNIQUE (run, point, learn_seed, agent, trial_index)");
  return t;
}

const RecordTable<records::DiagnosticsRecord>& Diagnostics() {
  static const RecordTable<records::DiagnosticsRecord> t("diagnostics", {kRun, kPoint, kSeed, kAgent},
                                                         "PRIMARY KEY (run, point, learn_seed, agent)");
  return t;
}

const RecordTable<records::TimeToEvent>& Latencies() {
  static const RecordTable<records::TimeToEvent> t("latencies",
                                                   {kRun, kPoint, kSeed, kAgent, "event_index INTEGER NOT NULL"},
                                                   "PRIMARY KEY (run, point, learn_seed, agent, event_index)");
  return t;
}

const RecordTable<records::TraceRow>& Traces() {
  static const RecordTable<records::TraceRow> t("traces", {kRun, kPoint, kSeed, kAgent, "trial_index INTEGER NOT NULL"},
                                                "PRIMARY KEY (run, point, learn_seed, agent, trial_index, step)");
  return t;
}

const RecordTable<records::StopRecord>& Stops() {
  static const RecordTable<records::StopRecord> t("stops", {kRun, kPoint, kSeed, kAgent},
                                                  "PRIMARY KEY (run, point, learn_seed, agent)");
  return t;
}

const RecordTable<records::SelfAssignmentRecord>& SelfAssignments() {
  static const RecordTable<records::SelfAssignmentRecord> t("self_assignments", {kRun, kPoint, kSeed},
                                                            "PRIMARY KEY (run, point, learn_seed)");
  return t;
}

const RecordTable<UnitRow>& Units() {
  static const RecordTable<UnitRow> t("units", {kRun}, "PRIMARY KEY (run, unit)");
  return t;
}

bool CreateOrUpgrade(sql::Database& db, int version) {
  bool added = false;
  // The schema version that added each table: 1 the first ones, 2 stops, 3 units, 5 self_assignments.
  const auto each = [&](const auto& table, int since) {
    if (version < since) return;
    db.Exec(table.CreateSql());
    added = table.AddMissingColumns(db) > 0 || added;
  };
  each(Contrasts(), 1);
  each(LearnSeeds(), 1);
  each(Plans(), 1);
  each(Agents(), 1);
  each(Trials(), 1);
  each(Diagnostics(), 1);
  each(Latencies(), 1);
  each(Traces(), 1);
  each(Stops(), 2);
  each(Units(), 3);
  each(SelfAssignments(), 5);
  return added;
}

}  // namespace mmrl::bench::tables
