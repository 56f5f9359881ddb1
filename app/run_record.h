// Turns a finished experiment into the plain records the reports read: the only place that knows
// both how results are made (bench/, sim/) and how they are reported (reports/).
#pragma once

#include "bench/experiment/experiment.h"
#include "reports/records.h"

namespace mmrl::app {

/// The records of `result`, with each agent's registry entry (description, paper value, contrasts).
reports::RunRecord ToRecord(const bench::ExperimentResult& result);

}  // namespace mmrl::app
