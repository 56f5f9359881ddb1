// `mmrl run CONFIG [key=value ...]`: the paper's experiment (explore, fit, plan every module,
// evaluate every agent of eval.agents on the same trial seeds) and its report; with --db also the
// store. Under mpirun with more than one rank, the ranks share it as a one-point sweep
// (run_on_ranks.h).
#pragma once

#include "app/run_on_ranks.h"

namespace CLI {
class App;
}

namespace mmrl::app {

CLI::App* AddRunCommand(CLI::App& app, RunRequest& request);
int RunCommand(const RunRequest& request, Cluster* cluster);

}  // namespace mmrl::app
