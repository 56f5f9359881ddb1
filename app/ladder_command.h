// `mmrl ladder CONFIG [key=value ...] [--out DIR]`: the information ladder (bench/experiment/
// ladder.h), the identifiability ceiling of each declared opponent-model context on the same
// episodes, as a table on stdout and, with --out, ladder.md, ladder.csv, ladder.json and
// ladder.png.
#pragma once

#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace mmrl::app {

/// What `mmrl ladder` was asked.
struct LadderRequest {
  std::string config;
  std::vector<std::string> overrides;
  int fit_episodes = 0;     ///< 0: 10 x explore.episodes
  int test_episodes = 0;    ///< 0: 2 x explore.episodes
  int heading_sectors = 0;  ///< 0: the config's camera.heading_sectors, else 8
  int decide_at_changes = -1;
  int threads = 0;
  std::vector<std::string> rungs;  ///< the rungs' keys to measure (empty: all)
  std::string out;                 ///< folder for the table, CSV, JSON and figure (empty: stdout only)
  bool force = false;
};

/// Adds the subcommand to `app`, parsing into `request` (which must outlive the parse).
CLI::App* AddLadderCommand(CLI::App& app, LadderRequest& request);

/// Runs it: the config, the output folder and the memory of the largest rung are checked before
/// any work. Returns the exit code.
int LadderCommand(const LadderRequest& request);

}  // namespace mmrl::app
