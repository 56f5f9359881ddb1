#include "bench/experiment/resources.h"

#include <unistd.h>

#include <algorithm>
#include <limits>
#include <thread>

#include <fmt/format.h>

#include "sim/trial.h"

namespace mmrl::bench {
namespace {

constexpr double kGB = 1e9;
constexpr int kExploreBlocks = 64;  // as Explore() partitions episodes

}  // namespace

Machine MachineResources() {
  Machine m;
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGESIZE);
  m.memory_bytes = pages > 0 && page > 0 ? static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(page) : 0;
  m.cores = std::max(1u, std::thread::hardware_concurrency());
  return m;
}

StageMemory EstimateMemory(const ExperimentConfig& config, const Machine& machine, int threads) {
  const std::uint64_t K = static_cast<std::uint64_t>(config.spec.camera.Layout().Count());
  const std::uint64_t A =
      static_cast<std::uint64_t>(config.spec.robot.wheel_levels.size() * config.spec.robot.wheel_levels.size());
  const std::uint64_t M = config.spec.opponent.behaviours.size();
  const std::uint64_t H = static_cast<std::uint64_t>(config.spec.camera.Layout().ContextLevels());
  const std::uint64_t S = K * K * H;
  StageMemory m;
  // Ball, heading and per-module opponent counts (uint32) plus entered-pair counts (uint64), per block.
  const std::uint64_t experience = (M * H + 1) * K * A * K * 4 + H * A * H * 4 + K * K * 8;
  m.explore = experience * static_cast<std::uint64_t>(std::min(config.explore.episodes, kExploreBlocks));
  // Explicit, per action: S rows of K^2 H entries (column int32 + value double) and row pointers;
  // factored: the K x K ball factor, H opponent factors and the H x H heading factor (Eigen
  // sparse: index + value, plus outer offsets; with a heading factor also a dense copy of each,
  // counted as 12 bytes an entry too). Both: R and Q, and with decisions at state changes the
  // hold's two coefficients per (s, a) and the stay probabilities they are made from.
  const bool explicit_form = ModelFormNamed(config.planner.form).joint;
  m.nonzeros_per_action = explicit_form ? S * K * K * H : ((1 + H) * K * K + (H > 1 ? H * H : 0)) * (H > 1 ? 2 : 1);
  m.per_module =
      A * (m.nonzeros_per_action * 12 + (S + 1) * 4) + (config.decisions.at_state_changes ? 5 : 2) * S * A * 8;
  const int workers = threads > 0 ? threads : machine.cores;
  const std::uint64_t at_once = std::min<std::uint64_t>(M + 1, static_cast<std::uint64_t>(std::max(1, workers)));
  m.plan = at_once * m.per_module + (M + 1) * S * A * 8 + ((M + 1) * H + 1) * K * A * K * 8;
  const std::uint64_t trials = static_cast<std::uint64_t>(config.eval.trials);
  const std::uint64_t kept = static_cast<std::uint64_t>(config.learn.seeds) * config.eval.agents.size() * trials;
  constexpr std::uint64_t kRecordBytes = 96;  // records::TrialRecord with its outcome string
  m.evaluate = kept * (sizeof(sim::TrialResult) + kRecordBytes) +
               trials * static_cast<std::uint64_t>(config.spec.episode.max_steps) * sizeof(sim::StepBrief);
  return m;
}

void CheckResources(const ExperimentConfig& config, const Machine& machine, int threads) {
  const StageMemory m = EstimateMemory(config, machine, threads);
  const bool explicit_form = ModelFormNamed(config.planner.form).joint;
  std::vector<std::string> keys = {"camera.sectors", "camera.ring_edges"};
  if (config.spec.camera.heading_sectors > 1) keys.push_back("camera.heading_sectors");
  if (explicit_form) keys.push_back("planner.form");
  const bool headed = config.spec.camera.heading_sectors > 1;
  const char* advice =
      explicit_form
          ? (headed ? "use planner.form=factored, or fewer camera sectors, rings or heading sectors"
                    : "use planner.form=factored, or fewer camera sectors or rings")
          : (headed ? "use fewer camera sectors, rings or heading sectors" : "use fewer camera sectors or rings");
  const int K = config.spec.camera.Layout().Count();
  if (m.nonzeros_per_action > static_cast<std::uint64_t>(std::numeric_limits<int>::max())) {
    throw ParameterError(keys, fmt::format("{} cells per object make a joint matrix of {:.3g} entries per action, more "
                                           "than 32-bit indices address; {}",
                                           K, static_cast<double>(m.nonzeros_per_action), advice));
  }
  if (machine.memory_bytes == 0) return;  // unknown machine: nothing to compare with
  const double budget = 0.8 * static_cast<double>(machine.memory_bytes);
  const std::pair<const char*, std::uint64_t> stages[] = {{"exploration", m.explore}, {"planning", m.plan}};
  const bool fits_alone = threads != 1 && static_cast<double>(EstimateMemory(config, machine, 1).plan) <= budget;
  if (static_cast<double>(m.evaluate) > budget) {
    throw ParameterError(
        std::vector<std::string>{"eval.trials", "learn.seeds", "eval.agents", "episode.max_steps"},
        fmt::format("keeping every trial's result would need about {:.1f} GB, more than 80% of this "
                    "machine's {:.1f} GB; use fewer trials, learning seeds or agents",
                    static_cast<double>(m.evaluate) / kGB, static_cast<double>(machine.memory_bytes) / kGB));
  }
  for (const auto& [stage, bytes] : stages) {
    if (static_cast<double>(bytes) > budget) {
      throw ParameterError(
          keys,
          fmt::format("{} would need about {:.1f} GB ({} cells per object{}: {:.1f} GB per module's "
                      "model), more than 80% of this machine's {:.1f} GB; {}{}",
                      stage, static_cast<double>(bytes) / kGB, K,
                      headed ? fmt::format(" x {} heading sectors", config.spec.camera.heading_sectors) : std::string(),
                      static_cast<double>(m.per_module) / kGB, static_cast<double>(machine.memory_bytes) / kGB, advice,
                      fits_alone ? ", or plan one module at a time (--threads 1)" : ""));
    }
  }
}

void CheckTrialBatch(const ExperimentConfig& config, const Machine& machine) {
  if (machine.memory_bytes == 0) return;
  const double bytes = static_cast<double>(config.eval.trials) * static_cast<double>(sizeof(sim::TrialResult));
  if (bytes > 0.8 * static_cast<double>(machine.memory_bytes)) {
    throw ParameterError("eval.trials",
                         fmt::format("{} trials' results would need about {:.1f} GB, more than 80% of this "
                                     "machine's {:.1f} GB; run fewer trials",
                                     config.eval.trials, bytes / kGB, static_cast<double>(machine.memory_bytes) / kGB));
  }
}

}  // namespace mmrl::bench
