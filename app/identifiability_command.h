// `mmrl identifiability CONFIG [key=value ...]`: the ceiling any gate built on this observation
// design can reach (bench/experiment/ceiling.h), printed as text or one JSON object.
#pragma once

#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace mmrl::core {
struct Identifiability;
}
namespace mmrl::bench {
struct Ceiling;
}

namespace mmrl::app {

/// What `mmrl identifiability` was asked.
struct IdentifiabilityRequest {
  std::string config;
  std::vector<std::string> overrides;
  int fit_episodes = 0;              ///< 0: 10 x explore.episodes
  int test_episodes = 0;             ///< 0: 2 x explore.episodes
  int heading_sectors = 0;           ///< the landmark's bearing sector joins the context (0: off)
  std::vector<std::string> context;  ///< context factors ("none": no factor; empty: the default)
  int decide_at_changes =
      -1;  ///< hold each action until the state changes, at most this many steps (0: off; -1: the config's)
  int policy_trials = 0;  ///< 0: eval.trials
  bool no_learned = false;
  int threads = 0;
  bool json = false;
};

/// Adds the subcommand to `app`, parsing into `request` (which must outlive the parse).
CLI::App* AddIdentifiabilityCommand(CLI::App& app, IdentifiabilityRequest& request);

/// Runs it: loads and checks the config (and the memory the budget implies) before any work,
/// measures, prints. Returns the exit code.
int IdentifiabilityCommand(const IdentifiabilityRequest& request);

/// One scoring of the ceiling `c` (its ceiling, or the learned models') as a JSON object: the
/// figures `mmrl identifiability --json` and `mmrl ladder` write, keys naming their units.
std::string CeilingJson(const core::Identifiability& r, const bench::Ceiling& c);

}  // namespace mmrl::app
