// `mpirun -np K mmrl run CONFIG ...`: the paper's experiment as a one-point sweep over the ranks
// (rank 0 serves the store, default <out>/results.db, and every rank runs units), then, on rank 0,
// the figure's trace and the same report `mmrl run` writes, drawn from the store.
#pragma once

#include <string>
#include <vector>

#include "app/cluster.h"
#include "reports/summary.h"

namespace mmrl::app {

struct RunRequest {
  std::string path;
  std::vector<std::string> overrides;
  int threads = 0, trials = 0;
  std::string out_dir, db;
  bool allow_revision_change = false;
  bool force = false;       ///< write into an existing folder that is not an mmrl output folder
  bool no_figures = false;  ///< the report without its PNG figures
};

int RunOnRanks(Cluster& cluster, const RunRequest& request);

/// The run's summary on stdout: each agent's rate and interval, each declared contrast.
void PrintRunSummary(const reports::Summary& summary);

}  // namespace mmrl::app
