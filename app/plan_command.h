// `mmrl plan` (solve a benchmark MDP folder and time it) and `mmrl export-mdp` (write a learned
// module in the same format, so other solvers can run on our real models).
#pragma once

#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace mmrl::app {

/// What `mmrl plan` was asked.
struct PlanRequest {
  std::string mdp_dir;
  std::string method = "value-iteration";  ///< value-iteration | policy-iteration
  std::string form = "factored";           ///< factored | explicit
  double discount = 0.95;
  double tolerance = 1e-6;
  int max_iterations = 100000;
  int threads = 1;  ///< workers for the sweep's blocks (0 = all cores); policy iteration runs on one
  bool json = false;
  std::string save_v;  ///< raw float64 V in state order, when set
};

/// Declares `mmrl plan` and its options on `app`.
CLI::App* AddPlanCommand(CLI::App& app, PlanRequest& request);
/// Solves the MDP and prints the timings; returns the exit code.
int Plan(const PlanRequest& request);

/// What `mmrl export-mdp` was asked.
struct ExportMdpRequest {
  std::string config;
  std::vector<std::string> overrides;
  std::string module = "stop";  ///< a module name, or "pooled"
  std::string out;
  bool with_joint = false;  ///< also the explicit joint matrices
  int threads = 0;
};
/// Declares `mmrl export-mdp` and its options on `app`.
CLI::App* AddExportMdpCommand(CLI::App& app, ExportMdpRequest& request);

/// Explores and fits `config`, then writes module `module` (a module name or "pooled") to `out`.
int ExportMdp(const std::string& config, const std::vector<std::string>& overrides, const std::string& module,
              const std::string& out, bool with_joint, int threads);

}  // namespace mmrl::app
