#include "bench/experiment/ladder.h"

#include <algorithm>
#include <chrono>
#include <stdexcept>

namespace mmrl::bench {

const std::vector<RungRow>& LadderRungs() {
  static const std::vector<RungRow> rungs = {
      {"cell-action", "cell, action", "the opponent's cell and the robot's action alone (the paper's state)", {}},
      {"heading", "+ heading", "the far goal's bearing sector (the heading factor of learning)", {"heading"}},
      {"heading-change",
       "+ heading change",
       "and the sector at the decision's end: the robot's turn h -> h'",
       {"heading", "heading-change"}},
      {"ball-move", "+ ball move", "and the signs of the ball's sector and ring change", {"heading", "ball-move"}},
      {"previous-action",
       "+ previous action",
       "and the previous decision's action (the robot's speed lags its commands)",
       {"heading", "previous-action"}},
      {"hold-age",
       "+ hold age",
       "and the age of the exploration's hold (decisions in a row with this action)",
       {"heading", "hold-age"}},
      {"previous-cell",
       "+ previous cell",
       "and the opponent's cell a decision before (a second-order law)",
       {"heading", "previous-cell"}},
      {"true-motion",
       "+ true motion (reference)",
       "and the sign of the opponent's true world-x motion: the truth, no learner's",
       {"heading", "opponent-motion"}},
  };
  return rungs;
}

std::vector<RungRow> SelectRungs(const std::vector<std::string>& keys) {
  if (keys.empty()) return LadderRungs();
  std::string known;
  for (const RungRow& row : LadderRungs()) known += (known.empty() ? "" : ", ") + std::string(row.key);
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const bool exists =
        std::any_of(LadderRungs().begin(), LadderRungs().end(), [&](const RungRow& row) { return keys[i] == row.key; });
    if (!exists) throw std::invalid_argument("--rungs: '" + keys[i] + "' is not a rung; expected some of " + known);
    if (std::find(keys.begin(), keys.begin() + static_cast<std::ptrdiff_t>(i), keys[i]) !=
        keys.begin() + static_cast<std::ptrdiff_t>(i))
      throw std::invalid_argument("--rungs: '" + keys[i] + "' is named twice");
  }
  std::vector<RungRow> out;
  for (const RungRow& row : LadderRungs()) {
    if (std::find(keys.begin(), keys.end(), row.key) != keys.end()) out.push_back(row);
  }
  return out;
}

int LadderHeadingSectors(const ExperimentConfig& config, const CeilingOptions& options) {
  if (options.heading_sectors > 0) return options.heading_sectors;
  return config.spec.camera.heading_sectors > 1 ? config.spec.camera.heading_sectors : 8;
}

void CheckLadder(const ExperimentConfig& config, const CeilingOptions& options) {
  sim::TrialSpec explore = config.ExplorationSpec();
  explore.camera.heading_sectors = LadderHeadingSectors(config, options);
  explore.Validate();  // the world's own refusals, naming their key
}

std::vector<CeilingOptions> LadderOptions(const ExperimentConfig& config, const CeilingOptions& options,
                                          const std::vector<RungRow>& rungs) {
  std::vector<CeilingOptions> out;
  for (const RungRow& row : rungs) {
    CeilingOptions o = options;
    o.heading_sectors = LadderHeadingSectors(config, options);
    o.context = row.context;
    o.learned = false;  // the ladder compares the laws' contexts, not the pipeline's models
    out.push_back(o);
  }
  return out;
}

Ladder MeasureLadder(const ExperimentConfig& config, const CeilingOptions& options,
                     const std::function<void(const LadderRung&, int index, int count)>& on_rung,
                     const std::vector<RungRow>& rows) {
  const auto start = std::chrono::steady_clock::now();
  CheckLadder(config, options);
  Ladder ladder;
  ladder.heading_sectors = LadderHeadingSectors(config, options);
  const std::vector<CeilingOptions> rungs = LadderOptions(config, options, rows);
  for (std::size_t i = 0; i < rungs.size(); ++i) {
    LadderRung rung;
    rung.name = rows[i].name;
    rung.context = *rungs[i].context;
    for (const auto& name : rung.context) rung.reference = rung.reference || FindContextFactor(name)->reference;
    rung.ceiling = MeasureCeiling(config, rungs[i]);
    ladder.rungs.push_back(std::move(rung));
    if (on_rung) on_rung(ladder.rungs.back(), static_cast<int>(i), static_cast<int>(rungs.size()));
  }
  ladder.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return ladder;
}

}  // namespace mmrl::bench
