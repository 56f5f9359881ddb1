// Runs a helper program (the plot script) from an argument vector with posix_spawn: no shell ever
// sees a user string, so a config name or an output path with quotes, ';' or '$(...)' is just a name.
#pragma once

#include <string>
#include <vector>

namespace mmrl::reports {

/// What a finished program returned.
struct ProgramResult {
  int exit_code = -1;  ///< 0 on success; -1 when it could not be started or was killed by a signal
  std::string output;  ///< stdout and stderr, interleaved
};

/// Runs argv[0] (an absolute path) with arguments argv[1..], waits for it, captures its output.
ProgramResult RunProgram(const std::vector<std::string>& argv);

}  // namespace mmrl::reports
