// Turns finished experiments into the plain records the reports read, and stored records back into
// results: the only place that knows both how results are made (bench/, sim/) and how they are
// reported (reports/).
#pragma once

#include "bench/experiment/experiment.h"
#include "common/records.h"

namespace mmrl::app {

/// The records of `result`, with each agent's registry entry (description, paper value, group).
records::RunRecord ToRecord(const bench::ExperimentResult& result);
/// The records of one learning seed (its agents too, unless `with_agents` is false).
records::LearnSeedRecord ToRecord(const bench::LearnSeedResult& seed, const bench::ExperimentConfig& config,
                                  bool with_agents = true);
/// One agent's records on learning seed `learn_seed` (trial seeds from the config).
records::AgentRecord ToRecord(const bench::AgentRun& run, const bench::ExperimentConfig& config, int learn_seed);

/// The per-step trace of a traced trial as report rows.
std::vector<records::TraceRow> ToTraceRows(const sim::TrialResult& traced);
/// A stored learning seed's record back as a LearnSeedResult, without its agents.
bench::LearnSeedResult FromRecord(const records::LearnSeedRecord& seed);
/// A stored agent's results back as an AgentRun (std::invalid_argument for an unknown outcome).
bench::AgentRun FromRecord(const records::AgentRecord& agent);

}  // namespace mmrl::app
