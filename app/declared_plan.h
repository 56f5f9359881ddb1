// What a stored run declared it would hold, and whether it holds it. The plan is read from the
// run's stored config (its canonical dump, with each point's overrides), never from the units the
// store happens to hold: points x learning seeds x agents x trials, or for an agent with an
// adaptive budget the trials its stop row names. `report`, `export` and `scaling` check a store
// against it before they read a result.
#pragma once

#include <string>
#include <vector>

#include "bench/experiment/experiment_config.h"
#include "bench/store/result_store.h"

namespace mmrl::app {

/// One declared point: its index and its config as the run stored it.
struct DeclaredPoint {
  int index = 0;
  bench::ExperimentConfig config;
};

/// The run's points with their configs, rebuilt from the stored dump and overrides; StoreError
/// naming the store and the setting when this build cannot read them.
std::vector<DeclaredPoint> DeclaredPoints(const bench::ResultStore& store);

/// What is missing from the declared plan, one entry per gap (at most `limit` named, then a count
/// of the rest): a missing point, learning seed or agent, an agent with fewer trials than
/// declared (and the first trial missing when rows lie past a gap), an adaptive unit without its
/// stop, and a run whose end was never recorded. Empty when the run holds all of it.
std::vector<std::string> MissingUnits(const bench::ResultStore& store, std::size_t limit = 20);

/// MissingUnits joined by "; " ("" when finished).
std::string Unfinished(const bench::ResultStore& store);

}  // namespace mmrl::app
