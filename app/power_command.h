// `mmrl power`: how many trials a comparison of two agents' success rates needs, before running
// it. The numbers come from reports/power.h; this file is the command line and the printout.
#pragma once

#include <limits>
#include <string>

namespace CLI {
class App;
}

namespace mmrl::app {

/// What `mmrl power` was asked.
struct PowerRequest {
  double p1 = std::numeric_limits<double>::quiet_NaN();  ///< success rate of agent A, in (0, 1)
  double p2 = std::numeric_limits<double>::quiet_NaN();  ///< success rate of agent B, in (0, 1), != p1
  double power = 0.8;                                    ///< in (0, 1)
  double alpha = 0.05;                                   ///< in (0, 1)
  bool one_sided = false;
  bool paired = false;                                           ///< both agents on the same trial seeds
  double discordant = std::numeric_limits<double>::quiet_NaN();  ///< paired only: P(exactly one succeeds)
  bool json = false;
};

/// Adds the `power` subcommand to `app`, parsing into `request` (which must outlive the parse).
/// Ranges are checked by CLI11 (a CLI::ValidationError names the option).
CLI::App* AddPowerCommand(CLI::App& app, PowerRequest& request);

/// What `mmrl power` prints: the text (or one JSON object) for a checked request.
std::string PowerReport(const PowerRequest& request);

}  // namespace mmrl::app
