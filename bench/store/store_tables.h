// The results store's tables that hold result records, each made from its record's declaration
// (record_table.h): the key columns by hand, the rest from common/records.h. The tables of the
// run's identity and set-up (meta, runs, points, models, run_info, trial_sums) are
// written by hand in result_store.cpp.
#pragma once

#include <string>
#include <vector>

#include "bench/store/record_table.h"
#include "bench/store/result_store.h"
#include "common/records.h"

namespace mmrl::bench::tables {

const RecordTable<records::Contrast>& Contrasts();                    ///< (run, point, contrast_index)
const RecordTable<records::LearnSeedRecord>& LearnSeeds();            ///< (run, point) + the record (its learn_seed)
const RecordTable<records::PlanRecord>& Plans();                      ///< (run, point, learn_seed, module_index)
const RecordTable<records::AgentRecord>& Agents();                    ///< (run, point, learn_seed, agent_index)
const RecordTable<records::TrialRecord>& Trials();                    ///< (run, point, learn_seed, agent, trial_index)
const RecordTable<records::DiagnosticsRecord>& Diagnostics();         ///< (run, point, learn_seed, agent)
const RecordTable<records::TimeToEvent>& Latencies();                 ///< (run, point, learn_seed, agent, event_index)
const RecordTable<records::TraceRow>& Traces();                       ///< (run, point, learn_seed, agent, trial_index)
const RecordTable<records::StopRecord>& Stops();                      ///< (run, point, learn_seed, agent)
const RecordTable<records::SelfAssignmentRecord>& SelfAssignments();  ///< (run, point, learn_seed)
const RecordTable<UnitRow>& Units();                                  ///< (run) + the row (its unit)

/// Creates the tables of schema version `version` and older that are made from records (IF NOT
/// EXISTS), and gives every existing one the declared columns it lacks; whether it added a column
/// to a table that had rows to hold it.
bool CreateOrUpgrade(sql::Database& db, int version);

}  // namespace mmrl::bench::tables
