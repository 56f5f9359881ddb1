// Sweeps checked against the experiment's schema, before any work starts: every key must exist,
// every value must read as its key's type (and is rewritten in that key's canonical text, so
// "5.0" and "5" are the same point), and every expanded point's config must validate. The
// grammar and the expansion are bench/config/sweep.h; a typical caller:
//
//   const SweepSpec spec = LoadSweep("configs/sweep_gate.yaml", cli_args);  // throws ConfigError
//   for (const SweepPoint& p : Expand(spec))
//     ExperimentConfig c = LoadExperimentConfig(spec.base_path, p.overrides);  // cannot fail now
#pragma once

#include <string>
#include <vector>

#include "bench/config/sweep.h"

namespace mmrl::bench {

/// Reads the sweep file at `path` (base relative to its folder), applies the command-line
/// expressions after the file's, and checks it all (CheckSweep). ConfigError naming the place.
SweepSpec LoadSweep(const std::string& path, const std::vector<std::string>& cli_exprs);

/// A sweep given on the command line alone over the config file `base_path`, checked.
SweepSpec LoadSweepArgs(const std::string& base_path, const std::vector<std::string>& cli_exprs);

/// `spec` with its values in canonical text, every point validated against the base config's
/// text `base_text` (read from spec.base_path by the loaders above; given here for tests).
/// Refuses unknown keys, an axis over learn.seeds (a setting of every point), values of the
/// wrong type, values that become equal, and any point whose config does not validate.
SweepSpec CheckSweep(const SweepSpec& spec, const std::string& base_text);

/// Builds every point's config (base text + the point's overrides) and validates it; the first
/// failing point throws a ConfigError at its expression: "sweep.yaml:4:16: gate.window: expected
/// an integer in [1, 100000], got 0 (sweep point 3: gate.lambda=5,gate.window=0)". Does not
/// canonicalize or check value types first (CheckSweep does both).
void ValidatePoints(const SweepSpec& spec, const std::string& base_text);

}  // namespace mmrl::bench
