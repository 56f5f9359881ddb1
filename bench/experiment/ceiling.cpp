#include "bench/experiment/ceiling.h"

#include <algorithm>
#include <chrono>
#include <climits>

#include "bench/experiment/diagnostics.h"
#include "bench/experiment/learning.h"
#include "bench/experiment/stages.h"
#include "bench/runner/progress.h"
#include "core/baseline_agents.h"
#include "core/forward_model.h"
#include "sim/trial.h"

namespace mmrl::bench {
namespace {

constexpr int kMaxAge = SHRT_MAX;
constexpr int kFitGroups = 4;  // disjoint groups of fit episodes: their spread is the fit's standard error
constexpr int kBlocks = 64;    // episodes run in this many blocks, fixed by the count, never by the threads

// What one block of ceiling episodes produced: fit counts or labelled test steps.
struct Block {
  std::vector<core::LabelledStep> steps;
  std::unique_ptr<core::BehaviourCounts> counts;
};

// Runs ceiling episodes [first, first + count) of the ceiling stream: fit episodes go into
// counts, test episodes into labelled steps numbered from 0.
void RunEpisodes(const ExperimentConfig& config, int first, int count, bool fit, const CeilingOptions& options,
                 const std::string& label, std::vector<Block>& blocks) {
  const sim::TrialSpec spec = config.ExplorationSpec();
  const core::CellLayout cells = spec.camera.Layout();
  const int K = cells.Count();
  const int actions = spec.Actions().Size();
  const int B = static_cast<int>(spec.opponent.behaviours.size());
  const int switch_steps = spec.SwitchSteps();
  const SeedPlan seeds = CeilingSeeds(config);
  const int nblocks = std::max(1, std::min(count, kBlocks));
  blocks.clear();
  blocks.resize(static_cast<std::size_t>(nblocks));
  Progress bar(label, count, options.progress);
  ParallelFor(nblocks, options.threads, [&](int bi) {
    Block& mine = blocks[static_cast<std::size_t>(bi)];
    if (fit) mine.counts = std::make_unique<core::BehaviourCounts>(B, K, actions, K);
    core::RandomAgent agent(actions, config.explore.hold_steps);
    const int lo = first + static_cast<int>(static_cast<long>(count) * bi / nblocks);
    const int hi = first + static_cast<int>(static_cast<long>(count) * (bi + 1) / nblocks);
    for (int e = lo; e < hi; ++e) {
      int step = 0;
      core::BehaviourCounts* counts = mine.counts.get();
      sim::TrialOptions trial;
      trial.on_transition = [&](const core::Observation& from, int a, const core::Observation& to) {
        const int age = switch_steps == INT_MAX ? step : step % switch_steps;
        if (counts) {
          counts->Add(from.true_behaviour, from.opp_cell, a, to.opp_cell);
        } else {
          mine.steps.push_back({e - first, from.opp_cell, static_cast<std::int16_t>(from.opp_cell),
                                static_cast<std::int16_t>(a), static_cast<std::int16_t>(to.opp_cell),
                                static_cast<std::int16_t>(from.true_behaviour),
                                static_cast<std::int16_t>(std::min(age, kMaxAge))});
        }
        ++step;
      };
      sim::RunTrial(spec, agent, seeds.Seed(static_cast<std::uint64_t>(e)), trial);
      bar.Add();
    }
  });
}

}  // namespace

SeedPlan CeilingSeeds(const ExperimentConfig& config) {
  return {core::SplitMix64(config.seed ^ 0x6365696C696E67ULL), 0, 0};  // "ceiling"
}

std::uint64_t CeilingMemory(const ExperimentConfig& config, const CeilingOptions& options) {
  const std::uint64_t fit = options.fit_episodes > 0 ? options.fit_episodes : 10ULL * config.explore.episodes;
  const std::uint64_t test = options.test_episodes > 0 ? options.test_episodes : 2ULL * config.explore.episodes;
  const std::uint64_t K = static_cast<std::uint64_t>(config.spec.camera.Layout().Count());
  const std::uint64_t law = config.spec.opponent.behaviours.size() * K * K * config.spec.Actions().Size();
  const std::uint64_t blocks = std::min<std::uint64_t>(fit, kBlocks) + kFitGroups;
  return test * static_cast<std::uint64_t>(config.explore.max_steps) * sizeof(core::LabelledStep) +
         2 * blocks * law * sizeof(std::uint32_t) + 4 * law * sizeof(double);
}

Ceiling MeasureCeiling(const ExperimentConfig& config, const CeilingOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  Ceiling out;
  out.behaviours = config.spec.opponent.behaviours;
  out.fit_episodes = options.fit_episodes > 0 ? options.fit_episodes : 10 * config.explore.episodes;
  out.test_episodes = options.test_episodes > 0 ? options.test_episodes : 2 * config.explore.episodes;
  out.control_period = config.spec.episode.control_period;
  out.period_steps = std::min({config.spec.SwitchSteps(), config.explore.max_steps, kMaxAge});
  const double prior = config.model.prior;

  std::vector<Block> blocks;
  RunEpisodes(config, 0, out.fit_episodes, true, options, "ceiling: fit episodes", blocks);
  std::vector<core::BehaviourCounts> groups;  // block b into group b mod kFitGroups
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    if (b < kFitGroups) groups.push_back(std::move(*blocks[b].counts));
    else groups[b % kFitGroups].Merge(*blocks[b].counts);
  }
  RunEpisodes(config, out.fit_episodes, out.test_episodes, false, options, "ceiling: test episodes", blocks);
  std::vector<core::LabelledStep> test;
  for (auto& b : blocks) test.insert(test.end(), b.steps.begin(), b.steps.end());
  blocks.clear();

  out.ceiling = core::EstimateIdentifiability(groups, test, prior, out.period_steps);

  if (options.learned) {  // learning seed 0, explored exactly as `mmrl run` explores it
    const ExploredSeed explored = ExploreSeed(config, 0, {options.threads, options.progress});
    out.learned = true;
    out.learned_episodes = config.explore.episodes;
    out.learned_on_test =
        core::EstimateIdentifiability(core::BehaviourCounts::FromExperience(*explored.fitted), test, prior, out.period_steps);
    if (explored.heldout->Transitions() > 0) {
      std::vector<core::CategoricalModel> models;
      for (int m = 0; m < explored.fitted->Modules(); ++m) {
        models.emplace_back(explored.fitted->Opponent(m), explored.fitted->Cells(), prior);
      }
      std::vector<const core::CategoricalModel*> pointers;
      for (const auto& m : models) pointers.push_back(&m);
      const auto L = CrossLogLoss(*explored.heldout, pointers);
      const std::size_t M = L.size();
      out.learned_heldout_gap.assign(M, std::vector<double>(M, 0.0));
      for (std::size_t i = 0; i < M; ++i) {
        for (std::size_t j = 0; j < M; ++j) out.learned_heldout_gap[i][j] = L[j][i] - L[i][i];
      }
    }
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace mmrl::bench
