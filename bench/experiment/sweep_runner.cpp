#include "bench/experiment/sweep_runner.h"

#include <memory>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

#include "bench/experiment/provenance.h"
#include "bench/experiment/resources.h"
#include "bench/runner/threads.h"

namespace mmrl::bench {
namespace {

bool Starts(const std::string& line, const char* prefix) { return line.rfind(prefix, 0) == 0; }

// The settings of the canonical dump each stage reads. Fail-safe: a setting counts as read
// unless it is known not to be, so a section added later can only cost a cache miss, never let
// two points share a result they should not.
bool ReadBy(const std::string& line, Stage stage, bool gate_dependent) {
  if (Starts(line, "name:") || Starts(line, "learn.seeds:")) return false;  // neither changes a result
  const bool evaluation = Starts(line, "eval.") || Starts(line, "gate.");
  const bool model = Starts(line, "model.") || Starts(line, "planner.");
  // How modules are assigned is learning's choice: the same episodes are explored either way (a
  // self-assigning point also keeps their order, stored beside the counts as "<experience key> stream").
  const bool assignment = Starts(line, "learn.assignment:") || Starts(line, "learn.self.");
  if (stage == Stage::kExplore) return !evaluation && !model && !assignment;
  if (stage == Stage::kLearn) return !evaluation;
  if (Starts(line, "eval.agents:")) return false;  // the agent is part of the unit, not the list
  if (Starts(line, "gate.") || Starts(line, "eval.adaptive.")) return gate_dependent;  // only gated agents stop early
  return true;
}

}  // namespace

ExploredSeed DeserializeExplored(const std::string& fitted, const std::string& heldout,
                                 const ExperimentConfig& config) {
  const core::CellLayout cells = config.spec.camera.Layout();
  const int actions = config.spec.Actions().Size();
  const core::ModuleMap map = ModuleAssignment(config);
  ExploredSeed e;
  e.fitted = std::make_shared<const core::Experience>(core::Experience::Deserialize(fitted, cells, actions, map));
  e.heldout = std::make_shared<const core::Experience>(core::Experience::Deserialize(heldout, cells, actions, map));
  return e;
}

std::string ExperienceKey(const ExperimentConfig& config) {
  return fmt::format("experience {:016x}", StageKey(config, Stage::kExplore));
}

std::uint64_t StageKey(const ExperimentConfig& config, Stage stage, bool gate_dependent) {
  std::istringstream dump(CanonicalDump(config));
  std::string line, kept;
  const bool self = config.learn.assignment == "self";
  while (std::getline(dump, line)) {
    if (!self && Starts(line, "learn.self.")) continue;  // the rule's settings change only a self point's results
    if (ReadBy(line, stage, gate_dependent)) kept += line + "\n";
  }
  return HashText(kept);
}

void CheckSweepPoints(const std::vector<SweepPointConfig>& points, const RunOptions& options) {
  if (points.empty()) return;
  const ExperimentConfig& first = points.front().config;
  for (const auto& p : points) {
    if (p.config.learn.seeds != first.learn.seeds || p.config.eval.trials != first.eval.trials) {
      throw std::invalid_argument("sweep point '" + p.id +
                                  "' changes learn.seeds or eval.trials: sweep them as separate runs");
    }
    const AdaptiveConfig &a = p.config.eval.adaptive, &f = first.eval.adaptive;
    if (a.enabled != f.enabled || a.baseline != f.baseline || a.alpha != f.alpha || a.block != f.block) {
      throw std::invalid_argument(
          "sweep point '" + p.id +
          "' changes eval.adaptive.*: one sweep has one stopping rule "
          "(its e-BH adjustment is at one level against one baseline); sweep them as separate runs");
    }
    CheckResources(p.config, MachineResources(), EffectiveThreads(options.threads));
  }
}

std::string UnitKey::Text() const {
  const char* kind = stage == Stage::kExplore ? "explore" : stage == Stage::kLearn ? "learn" : "evaluate";
  std::string text = fmt::format("{} {} {:016x}", kind, learn_seed, key);
  if (stage == Stage::kEvaluate) text += fmt::format(":{}:{}", agent, adaptive ? "adaptive" : "fixed");
  return text;
}

ShardShare::ShardShare(const std::vector<SweepPointConfig>& points, int index, int count)
    : index_(index), count_(count) {
  if (count < 1 || index < 0 || index >= count)
    throw std::invalid_argument(fmt::format("shard {}/{}: expected 0 <= i < N", index, count));
  if (points.empty()) return;
  const int seeds = points.front().config.learn.seeds;
  int next = 0;
  for (int k = 0; k < seeds; ++k) {
    for (const auto& p : points) {
      const std::uint64_t lkey = StageKey(p.config, Stage::kLearn), ekey = StageKey(p.config, Stage::kExplore);
      if (owner_.emplace(std::make_pair(k, lkey), next % count).second) {
        ++next;
        learns_of_[{k, ekey}].push_back(lkey);
      }
    }
  }
}

bool ShardShare::Owns(const UnitKey& unit) const {
  if (unit.stage != Stage::kExplore) {
    const auto it = owner_.find({unit.learn_seed, unit.learn_key});
    return it != owner_.end() && it->second == index_;
  }
  const auto it = learns_of_.find({unit.learn_seed, unit.key});
  if (it == learns_of_.end()) return false;
  for (const std::uint64_t lkey : it->second) {
    if (owner_.at({unit.learn_seed, lkey}) == index_) return true;
  }
  return false;
}

int ShardShare::Owned() const {
  int n = 0;
  for (const auto& [group, shard] : owner_) n += shard == index_;
  return n;
}

}  // namespace mmrl::bench
