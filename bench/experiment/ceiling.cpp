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
#include "sim/omni_camera.h"
#include "sim/trial.h"

namespace mmrl::bench {
namespace {

constexpr int kMaxAge = SHRT_MAX;
constexpr int kFitGroups = 4;  // disjoint groups of fit episodes: their spread is the fit's standard error
constexpr int kBlocks = 64;    // episodes run in at most this many blocks, fixed by the design, never by the threads
constexpr std::uint64_t kBlockCountBytes = 1ULL << 30;  // all blocks' fit counts together at most

// The bin of a decision's length tau (control steps): floor(log2 tau), so 1 | 2-3 | 4-7 | 8-15 | ...
// (the length carries the speed of what changed; exact lengths would spread the laws too thin).
int LengthBin(int tau) {
  int bin = 0;
  while (tau > 1) tau >>= 1, ++bin;
  return bin;
}

// The shape of the laws: contexts (opponent cell, with the heading sector), outcomes (next cell,
// with the length bin of a decision).
struct Shape {
  int K = 0, H = 1, cap = 1, actions = 0, behaviours = 0;
  int Bins() const { return LengthBin(cap) + 1; }
  int Contexts() const { return K * H; }
  int Outcomes() const { return K * Bins(); }
  std::uint64_t LawEntries() const {
    return static_cast<std::uint64_t>(behaviours) * Contexts() * actions * Outcomes();
  }
};

Shape ShapeOf(const ExperimentConfig& config, const CeilingOptions& options) {
  const sim::TrialSpec spec = config.ExplorationSpec();
  Shape s;
  s.K = spec.camera.Layout().Count();
  s.H = std::max(1, options.heading_sectors);
  s.cap = std::max(1, options.decide_at_changes);
  s.actions = spec.Actions().Size();
  s.behaviours = static_cast<int>(spec.opponent.behaviours.size());
  return s;
}

// Fit blocks: as many as kBlocks, fewer when their counts would not fit kBlockCountBytes, always
// a multiple of the fit groups (block b feeds group b mod kFitGroups). A function of the design only.
int FitBlocks(const Shape& shape, int episodes) {
  const std::uint64_t per_block = shape.LawEntries() * sizeof(std::uint32_t);
  const std::uint64_t fit = std::max<std::uint64_t>(1, kBlockCountBytes / std::max<std::uint64_t>(1, per_block));
  int blocks = static_cast<int>(std::min<std::uint64_t>(kBlocks, fit));
  blocks = std::max(kFitGroups, blocks - blocks % kFitGroups);
  return std::max(1, std::min(blocks, episodes));
}

// What one block of ceiling episodes produced: fit counts or labelled test steps.
struct Block {
  std::vector<core::LabelledStep> steps;
  std::unique_ptr<core::BehaviourCounts> counts;
};

// Runs ceiling episodes [first, first + count) of the ceiling stream: fit episodes go into
// counts, test episodes into labelled steps numbered from 0.
void RunEpisodes(const ExperimentConfig& config, const Shape& shape, int first, int count, bool fit, int nblocks,
                 const CeilingOptions& options, const std::string& label, std::vector<Block>& blocks) {
  const sim::TrialSpec spec = config.ExplorationSpec();
  const int switch_steps = spec.SwitchSteps();
  const int terminal = spec.camera.Layout().Terminal();
  const SeedPlan seeds = CeilingSeeds(config);
  blocks.clear();
  blocks.resize(static_cast<std::size_t>(nblocks));
  Progress bar(label, count, options.progress);
  ParallelFor(nblocks, options.threads, [&](int bi) {
    Block& mine = blocks[static_cast<std::size_t>(bi)];
    if (fit) {
      mine.counts = std::make_unique<core::BehaviourCounts>(shape.behaviours, shape.Contexts(), shape.actions, shape.Outcomes());
    }
    std::unique_ptr<core::Agent> agent;
    if (options.decide_at_changes > 0) agent = std::make_unique<core::RandomUntilChangeAgent>(shape.actions, shape.cap);
    else agent = std::make_unique<core::RandomAgent>(shape.actions, config.explore.hold_steps);
    const int lo = first + static_cast<int>(static_cast<long>(count) * bi / nblocks);
    const int hi = first + static_cast<int>(static_cast<long>(count) * (bi + 1) / nblocks);
    for (int e = lo; e < hi; ++e) {
      int step = 0;
      // The decision in progress: its first observation, action, age and length so far.
      core::Observation start;
      int action = -1, age = 0, frames = 0;
      const auto emit = [&](const core::Observation& to) {
        const int h = shape.H > 1 ? sim::BearingSector(start.landmark_bearing, shape.H) : 0;
        const int x = start.opp_cell * shape.H + h;
        const int y = to.opp_cell * shape.Bins() + LengthBin(frames);
        if (mine.counts) {
          mine.counts->Add(start.true_behaviour, x, action, y);
        } else {
          mine.steps.push_back({e - first, x, static_cast<std::int16_t>(start.opp_cell), static_cast<std::int16_t>(action),
                                static_cast<std::int16_t>(y), static_cast<std::int16_t>(start.true_behaviour),
                                static_cast<std::int16_t>(std::min(age, kMaxAge)), static_cast<std::int16_t>(to.opp_cell),
                                static_cast<std::int16_t>(frames)});
        }
        action = -1;
      };
      sim::TrialOptions trial;
      trial.on_transition = [&](const core::Observation& from, int a, const core::Observation& to) {
        if (action < 0) {
          start = from;
          action = a;
          age = switch_steps == INT_MAX ? step : step % switch_steps;
          frames = 0;
        }
        ++frames;
        ++step;
        const bool ends = options.decide_at_changes == 0 || frames >= shape.cap || to.ball_cell != start.ball_cell ||
                          to.opp_cell != start.opp_cell || to.ball_cell == terminal || to.opp_cell == terminal;
        if (ends) emit(to);  // a decision cut by the episode's end (a timeout) is dropped: its length is unknown
      };
      sim::RunTrial(spec, *agent, seeds.Seed(static_cast<std::uint64_t>(e)), trial);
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
  const Shape shape = ShapeOf(config, options);
  const std::uint64_t law = shape.LawEntries();
  const std::uint64_t blocks = static_cast<std::uint64_t>(FitBlocks(shape, static_cast<int>(std::min<std::uint64_t>(fit, INT_MAX))));
  const std::uint64_t per_context = static_cast<std::uint64_t>(shape.behaviours) * shape.actions;  // the estimator's weights
  return test * static_cast<std::uint64_t>(config.explore.max_steps) * sizeof(core::LabelledStep) +
         (blocks + kFitGroups) * law * sizeof(std::uint32_t) + law * sizeof(double) +
         per_context * shape.Contexts() * sizeof(double);
}

Ceiling MeasureCeiling(const ExperimentConfig& config, const CeilingOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  Ceiling out;
  out.behaviours = config.spec.opponent.behaviours;
  out.fit_episodes = options.fit_episodes > 0 ? options.fit_episodes : 10 * config.explore.episodes;
  out.test_episodes = options.test_episodes > 0 ? options.test_episodes : 2 * config.explore.episodes;
  out.control_period = config.spec.episode.control_period;
  out.period_steps = std::min({config.spec.SwitchSteps(), config.explore.max_steps, kMaxAge});
  out.heading_sectors = options.heading_sectors;
  out.decide_at_changes = options.decide_at_changes;
  const double prior = config.model.prior;
  const Shape shape = ShapeOf(config, options);
  if (static_cast<std::uint64_t>(shape.Outcomes()) > static_cast<std::uint64_t>(SHRT_MAX)) {
    throw std::invalid_argument("MeasureCeiling: cells x decide_at_changes exceeds 32767 outcomes");
  }

  std::vector<Block> blocks;
  RunEpisodes(config, shape, 0, out.fit_episodes, true, FitBlocks(shape, out.fit_episodes), options,
              "ceiling: fit episodes", blocks);
  std::vector<core::BehaviourCounts> groups;  // block b into group b mod kFitGroups
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    if (b < kFitGroups) groups.push_back(std::move(*blocks[b].counts));
    else groups[b % kFitGroups].Merge(*blocks[b].counts);
  }
  RunEpisodes(config, shape, out.fit_episodes, out.test_episodes, false, std::max(1, std::min(out.test_episodes, kBlocks)),
              options, "ceiling: test episodes", blocks);
  std::vector<core::LabelledStep> test;
  for (auto& b : blocks) test.insert(test.end(), b.steps.begin(), b.steps.end());
  blocks.clear();

  const auto estimating = std::chrono::steady_clock::now();
  out.ceiling = core::EstimateIdentifiability(groups, test, prior, out.period_steps);
  out.estimate_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - estimating).count();

  if (options.learned && options.heading_sectors == 0 && options.decide_at_changes == 0) {
    // learning seed 0, explored exactly as `mmrl run` explores it (its models have the pipeline's design only)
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
