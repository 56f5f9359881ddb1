// `mmrl plan` (solve a benchmark MDP folder and time it) and `mmrl export-mdp` (write a learned
// module in the same format, so other solvers can run on our real models).
#pragma once

#include <string>
#include <vector>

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

/// Solves the MDP and prints the timings; returns the exit code.
int Plan(const PlanRequest& request);

/// Explores and fits `config`, then writes module `module` (a module name or "pooled") to `out`.
int ExportMdp(const std::string& config, const std::vector<std::string>& overrides, const std::string& module,
              const std::string& out, bool with_joint, int threads);

}  // namespace mmrl::app
