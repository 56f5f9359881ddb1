// The information ladder (`mmrl ladder`): the identifiability ceiling (ceiling.h) measured on the
// same episodes (the same seed stream, so the same simulated episodes) for a list of declared
// opponent-model contexts, rung by rung, each one row of the table in ladder.cpp. Every rung past
// the first adds one context factor to the heading alone, and says by how much it raises the
// filter's accuracy over the heading: issue 29's test of where the information is (a rung that
// raises it by 5 points or more is worth building into learning). The factors are not stacked
// one on another: each multiplies the contexts (64 -> 640 -> 6400 -> 224,000 in the paper's
// design), past what the fit episodes fill long before the last rung (the heading alone is not
// settled at 2288 fit steps per behaviour, context and action in the paper's design).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "bench/experiment/ceiling.h"

namespace mmrl::bench {

/// One declared rung: its name in the table and the context factors of its laws, in order.
struct RungRow {
  const char* key;  ///< its name on the command line (`mmrl ladder --rungs`)
  const char* name;
  const char* doc;
  std::vector<std::string> context;
};

/// The declared rungs, in order: (o, a), + heading, then heading + one factor each, the reference last.
const std::vector<RungRow>& LadderRungs();

/// The rungs named by `keys` (RungRow::key), in the declared order; empty: every rung. Throws
/// std::invalid_argument naming a key that is not a rung, or one named twice, and the known keys.
std::vector<RungRow> SelectRungs(const std::vector<std::string>& keys);

/// One measured rung.
struct LadderRung {
  std::string name;
  std::vector<std::string> context;
  bool reference = false;  ///< reads the simulator's truth (a context factor marked reference)
  Ceiling ceiling;
};

struct Ladder {
  int heading_sectors = 0;  ///< the heading rungs' sectors
  std::vector<LadderRung> rungs;
  double seconds = 0.0;
};

/// The heading sectors the ladder measures: the option's, else the config's camera.heading_sectors
/// when it has a heading factor, else 8 (the designs of issue 14 that had one used 8).
int LadderHeadingSectors(const ExperimentConfig& config, const CeilingOptions& options);

/// Throws ParameterError (naming camera.heading_sectors) unless the config's world can measure the
/// heading rungs' sectors (the synthetic world has no landmark): checked before any work.
void CheckLadder(const ExperimentConfig& config, const CeilingOptions& options);

/// The ceiling options of each of `rungs` (its context on `options`, learned models off).
std::vector<CeilingOptions> LadderOptions(const ExperimentConfig& config, const CeilingOptions& options,
                                          const std::vector<RungRow>& rungs = LadderRungs());

/// Measures each of `rungs`. `on_rung` (when set) gets each rung as it is measured, for progress.
Ladder MeasureLadder(const ExperimentConfig& config, const CeilingOptions& options,
                     const std::function<void(const LadderRung&, int index, int count)>& on_rung = {},
                     const std::vector<RungRow>& rungs = LadderRungs());

}  // namespace mmrl::bench
