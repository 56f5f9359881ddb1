#include "bench/experiment/ceiling.h"

#include <algorithm>
#include <chrono>
#include <climits>

#include "bench/experiment/agent_registry.h"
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
constexpr int kFitGroups = 16;  // disjoint groups of fit episodes at most: their spread is the fit's standard error
constexpr int kBlocks = 64;     // episodes run in at most this many blocks, fixed by the design, never by the threads
constexpr std::uint64_t kBlockCountBytes = 1ULL << 30;  // all blocks' fit counts together at most

// The shape of the laws: contexts (opponent cell x the context list's values), outcomes (next
// cell, with the length bin of a decision). H: the heading sectors decisions end at.
struct Shape {
  int K = 0, H = 1, cap = 1, actions = 0, behaviours = 0, levels = 1;
  int Bins() const { return LengthBin(cap) + 1; }
  int Contexts() const { return K * levels; }
  int Outcomes() const { return K * Bins(); }
  std::uint64_t LawEntries() const {
    return static_cast<std::uint64_t>(behaviours) * Contexts() * actions * Outcomes();
  }
};

// The heading sectors measured: the option's, else the config's heading factor (0: none).
int HeadingSectors(const ExperimentConfig& config, const CeilingOptions& options) {
  if (options.heading_sectors > 0) return options.heading_sectors;
  const int configured = config.spec.camera.heading_sectors;
  return configured > 1 ? configured : 0;
}

// The decisions' cap measured: the option's, else the config's (0: a decision every step).
int DecideAtChanges(const ExperimentConfig& config, const CeilingOptions& options) {
  if (options.decide_at_changes >= 0) return options.decide_at_changes;
  return config.Decisions().max_hold;  // 0 unless decisions.at_state_changes
}

ContextDesign DesignOf(const ExperimentConfig& config, const CeilingOptions& options) {
  const sim::TrialSpec spec = config.ExplorationSpec();
  return {.heading_sectors = std::max(1, HeadingSectors(config, options)),
          .actions = spec.Actions().Size(),
          .cells = spec.camera.Layout().Count(),
          .sectors = spec.camera.sectors};
}

// The laws' context: the option's factors, else the learner's (the heading when measured).
ContextList ContextOf(const ExperimentConfig& config, const CeilingOptions& options) {
  const ContextDesign design = DesignOf(config, options);
  return options.context ? ContextList(*options.context, design) : ContextList::Default(design);
}

Shape ShapeOf(const ExperimentConfig& config, const CeilingOptions& options) {
  const sim::TrialSpec spec = config.ExplorationSpec();
  Shape s;
  s.K = spec.camera.Layout().Count();
  s.H = std::max(1, HeadingSectors(config, options));
  s.cap = std::max(1, DecideAtChanges(config, options));
  s.actions = spec.Actions().Size();
  s.behaviours = static_cast<int>(spec.opponent.behaviours.size());
  s.levels = ContextOf(config, options).Levels();
  return s;
}

// Fit blocks: 64, or fewer (48, 32, 16, 8, 4, 2, 1) when their counts would not fit
// kBlockCountBytes or there are fewer episodes; block b feeds fit group b mod FitGroups(blocks),
// so the groups hold equal shares. A function of the design and the budget only, never of threads.
int FitBlocks(const Shape& shape, int episodes) {
  const std::uint64_t per_block = std::max<std::uint64_t>(1, shape.LawEntries() * sizeof(std::uint32_t));
  for (const int blocks : {64, 48, 32, 16, 8, 4, 2}) {
    if (blocks <= episodes && static_cast<std::uint64_t>(blocks) * per_block <= kBlockCountBytes) return blocks;
  }
  return 1;
}
int FitGroups(int blocks) { return std::min(kFitGroups, blocks); }

// What one block of ceiling episodes produced: fit counts or labelled test steps.
struct Block {
  std::vector<core::LabelledStep> steps;
  std::unique_ptr<core::BehaviourCounts> counts;
};

// Runs `count` trials of `prototype` on `spec` with seeds [first, first + count) of `seeds` in
// `nblocks` blocks: fit trials go into counts, test trials into labelled steps numbered from 0.
void RunEpisodes(const sim::TrialSpec& spec, const core::Agent& prototype, const SeedPlan& seeds, const Shape& shape,
                 const ContextList& context, int first, int count, bool fit, bool decisions, int nblocks,
                 const CeilingOptions& options, const std::string& label, std::vector<Block>& blocks) {
  const int switch_steps = spec.SwitchSteps();
  const int terminal = spec.camera.Layout().Terminal();
  blocks.clear();
  blocks.resize(static_cast<std::size_t>(nblocks));
  Progress bar(label, count, options.progress);
  ParallelFor(nblocks, options.threads, [&](int bi) {
    Block& mine = blocks[static_cast<std::size_t>(bi)];
    if (fit) {
      mine.counts =
          std::make_unique<core::BehaviourCounts>(shape.behaviours, shape.Contexts(), shape.actions, shape.Outcomes());
    }
    const std::unique_ptr<core::Agent> agent = prototype.Fresh();
    const int lo = first + static_cast<int>(static_cast<long>(count) * bi / nblocks);
    const int hi = first + static_cast<int>(static_cast<long>(count) * (bi + 1) / nblocks);
    for (int e = lo; e < hi; ++e) {
      DecisionSegmenter segments(shape.H, shape.cap, switch_steps, terminal, decisions, context);
      const auto emit = [&](core::LabelledStep s) {
        if (mine.counts) {
          mine.counts->Add(s.behaviour, s.x, s.a, s.y);
        } else {
          s.episode = e - first;
          mine.steps.push_back(s);
        }
      };
      sim::TrialOptions trial;
      trial.on_transition = [&](const core::Observation& from, int a, const core::Observation& to) {
        segments.Step(from, a, to, emit);
      };
      sim::RunTrial(spec, *agent, seeds.Seed(static_cast<std::uint64_t>(e)), trial);
      bar.Add();
    }
  });
}

std::vector<core::LabelledStep> Concatenate(std::vector<Block>& blocks) {
  std::size_t n = 0;
  for (const auto& b : blocks) n += b.steps.size();
  std::vector<core::LabelledStep> all;
  all.reserve(n);
  for (auto& b : blocks) {
    all.insert(all.end(), b.steps.begin(), b.steps.end());
    std::vector<core::LabelledStep>().swap(b.steps);
  }
  return all;
}

// Learning seed 0, explored and learned exactly as `mmrl run` does (so only for the design the
// pipeline has): its laws on the ceiling's test episodes, its held-out gap, and the ceiling, its
// laws and its gate under its own multi-module policy.
void ScoreLearned(const ExperimentConfig& config, const CeilingOptions& options, const Shape& shape,
                  const ContextList& context, const std::vector<core::BehaviourCounts>& groups,
                  const std::vector<core::LabelledStep>& test, Ceiling& out) {
  const double prior = config.model.prior;
  std::vector<Block> blocks;
  // learning seed 0, explored and learned exactly as `mmrl run` does (so only for the design the pipeline has)
  const RunOptions run{options.threads, options.progress};
  const ExploredSeed explored = ExploreSeed(config, 0, run);
  out.learned = true;
  out.learned_episodes = config.explore.episodes;
  const core::BehaviourCounts learned_laws = core::BehaviourCounts::FromExperience(*explored.fitted);
  out.learned_on_test = core::EstimateIdentifiability(learned_laws, test, prior, out.period_steps);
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
  // The same under the learned policy: the multi-module agent's own evaluation trials.
  const LearnedSeed learned = LearnSeed(explored, config, run);
  const auto agent =
      MakeAgent(CeilingPolicyAgent().name, {&config.spec, learned.system, nullptr, nullptr, config.Acting()});
  out.policy_trials = options.policy_trials > 0 ? options.policy_trials : config.eval.trials;
  const core::ModuleMap map = ModuleAssignment(config);
  const int trial_blocks = std::max(1, std::min(out.policy_trials, kBlocks));
  std::vector<std::vector<std::pair<int, double>>> gate(static_cast<std::size_t>(trial_blocks));
  blocks.clear();
  blocks.resize(static_cast<std::size_t>(trial_blocks));
  const SeedPlan seeds = EvaluationSeeds(config, 0);
  Progress bar("ceiling: multi-module trials", out.policy_trials, options.progress);
  ParallelFor(trial_blocks, options.threads, [&](int bi) {
    const auto mine = agent->Fresh();
    Block& steps = blocks[static_cast<std::size_t>(bi)];
    const int lo = static_cast<int>(static_cast<long>(out.policy_trials) * bi / trial_blocks);
    const int hi = static_cast<int>(static_cast<long>(out.policy_trials) * (bi + 1) / trial_blocks);
    for (int t = lo; t < hi; ++t) {
      DecisionSegmenter segments(shape.H, shape.cap, config.spec.SwitchSteps(), config.spec.camera.Layout().Terminal(),
                                 false, context);
      sim::TrialOptions trial;
      trial.on_transition = [&](const core::Observation& from, int a, const core::Observation& to) {
        gate[static_cast<std::size_t>(bi)].push_back({t, mine->ActiveModule() == map.ModuleOf(from.true_behaviour)});
        segments.Step(from, a, to, [&](core::LabelledStep s) {
          s.episode = t;
          steps.steps.push_back(s);
        });
      };
      sim::RunTrial(config.spec, *mine, seeds.Seed(static_cast<std::uint64_t>(t)), trial);
      bar.Add();
    }
  });
  const std::vector<core::LabelledStep> on_policy = Concatenate(blocks);
  std::vector<std::pair<int, double>> gate_steps;
  for (const auto& g : gate) gate_steps.insert(gate_steps.end(), g.begin(), g.end());
  const int period = std::min({config.spec.SwitchSteps(), config.spec.episode.max_steps, kMaxAge});
  out.ceiling_on_policy = core::EstimateIdentifiability(groups, on_policy, prior, period);
  out.learned_on_policy = core::EstimateIdentifiability(learned_laws, on_policy, prior, period);
  out.gate_on_policy = core::ClusteredMean(gate_steps);
}

}  // namespace

int LengthBin(int tau) {
  int bin = 0;
  while (tau > 1) tau >>= 1, ++bin;
  return bin;
}

void DecisionSegmenter::Step(const core::Observation& from, int a, const core::Observation& to,
                             const std::function<void(const core::LabelledStep&)>& emit) {
  if (!open_) {
    start_ = from;
    action_ = a;
    age_ = switch_steps_ == INT_MAX ? step_ : step_ % switch_steps_;
    draw_ = switch_steps_ == INT_MAX ? 0 : step_ / switch_steps_;
    frames_ = 0;
    pinned_ = true;
    valid_ = open_ = true;
  } else if (a != action_) {
    throw std::logic_error("ceiling: the exploring agent changed its action inside a decision");
  }
  ++frames_;
  ++step_;
  pinned_ = pinned_ && from.opponent_pinned;
  // A decision ends where learning's do (core/decision_clock.h): the ball cell, the opponent cell
  // or the heading sector changes, or the cap passes.
  const bool turned = heading_ > 1 && sim::BearingSector(to.landmark_bearing.Radians(), heading_) !=
                                          sim::BearingSector(start_.landmark_bearing.Radians(), heading_);
  const bool ends = !decisions_ || frames_ >= cap_ || to.ball_cell != start_.ball_cell ||
                    to.opp_cell != start_.opp_cell || turned || to.ball_cell == terminal_ || to.opp_cell == terminal_;
  if (!ends && switch_steps_ != INT_MAX && step_ % switch_steps_ == 0) valid_ = false;  // a redraw comes next
  if (!ends) return;
  open_ = false;
  const int previous_action = previous_action_, previous_cell = previous_cell_;  // the decision before this one
  const int hold_age = previous_action == action_ ? hold_age_ + 1 : 0;
  hold_age_ = hold_age;
  previous_action_ = action_;
  previous_cell_ = start_.opp_cell;
  if (!valid_) return;
  core::LabelledStep s;
  s.x = start_.opp_cell * context_.Levels() +
        context_.Index({start_, to, action_, frames_, previous_action, previous_cell, hold_age});
  s.cell = static_cast<std::int16_t>(start_.opp_cell);
  s.a = static_cast<std::int16_t>(action_);
  s.y = static_cast<std::int16_t>(to.opp_cell * (LengthBin(cap_) + 1) + LengthBin(frames_));
  s.behaviour = static_cast<std::int16_t>(start_.true_behaviour);
  s.age = static_cast<std::int16_t>(std::min(age_, kMaxAge));
  s.next_cell = static_cast<std::int16_t>(to.opp_cell);
  s.frames = static_cast<std::int16_t>(frames_);
  s.draw = draw_;
  s.pinned = pinned_;
  emit(s);
}

SeedPlan CeilingSeeds(const ExperimentConfig& config) {
  return {core::SplitMix64(config.seed ^ 0x6365696C696E67ULL), 0, 0};  // "ceiling"
}

std::uint64_t CeilingMemory(const ExperimentConfig& config, const CeilingOptions& options) {
  const std::uint64_t fit = options.fit_episodes > 0 ? options.fit_episodes : 10ULL * config.explore.episodes;
  const std::uint64_t test = options.test_episodes > 0 ? options.test_episodes : 2ULL * config.explore.episodes;
  const Shape shape = ShapeOf(config, options);
  const std::uint64_t law = shape.LawEntries();
  const std::uint64_t blocks =
      static_cast<std::uint64_t>(FitBlocks(shape, static_cast<int>(std::min<std::uint64_t>(fit, INT_MAX))));
  const std::uint64_t groups = static_cast<std::uint64_t>(FitGroups(static_cast<int>(blocks)));
  const std::uint64_t per_context =
      static_cast<std::uint64_t>(shape.behaviours) * shape.actions;  // the estimator's weights
  // Test steps twice (the blocks' and the joined copy while joining), every block's and group's
  // counts, and the estimator's log-probabilities.
  return 2 * test * static_cast<std::uint64_t>(std::max(config.explore.max_steps, config.spec.episode.max_steps)) *
             sizeof(core::LabelledStep) +
         (blocks + groups) * law * sizeof(std::uint32_t) + law * sizeof(double) +
         per_context * shape.Contexts() * sizeof(double);
}

Ceiling MeasureCeiling(const ExperimentConfig& config, const CeilingOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  if (options.heading_sectors < 0 || options.heading_sectors > 64 || options.decide_at_changes < -1 ||
      DecideAtChanges(config, options) > 250 || options.fit_episodes < 0 || options.test_episodes < 0 ||
      options.policy_trials < 0) {
    throw std::invalid_argument(
        "MeasureCeiling: heading_sectors in [0, 64], decide_at_changes in [-1, 250], counts >= 0");
  }
  Ceiling out;
  out.behaviours = config.spec.opponent.behaviours;
  out.fit_episodes = options.fit_episodes > 0 ? options.fit_episodes : 10 * config.explore.episodes;
  out.test_episodes = options.test_episodes > 0 ? options.test_episodes : 2 * config.explore.episodes;
  if (static_cast<long long>(out.fit_episodes) + out.test_episodes > INT_MAX) {
    throw std::invalid_argument("MeasureCeiling: fit + test episodes exceed 2^31 - 1");
  }
  out.control_period = config.spec.episode.control_period;
  out.period_steps = std::min({config.spec.SwitchSteps(), config.explore.max_steps, kMaxAge});
  out.heading_sectors = HeadingSectors(config, options);
  out.decide_at_changes = DecideAtChanges(config, options);
  const double prior = config.model.prior;
  const Shape shape = ShapeOf(config, options);
  const ContextList context = ContextOf(config, options);
  out.context = context.Names();
  out.context_levels = context.Levels();
  if (static_cast<std::uint64_t>(shape.Outcomes()) > static_cast<std::uint64_t>(SHRT_MAX)) {
    throw std::invalid_argument("MeasureCeiling: cells x length bins exceed 32767 outcomes");
  }
  // The observations carry the measured heading sector, so decisions end at its changes as
  // learning's do, however the heading was asked for (--heading-sectors or the config's key).
  sim::TrialSpec explore = config.ExplorationSpec();
  explore.camera.heading_sectors = std::max(1, out.heading_sectors);
  const bool decisions = out.decide_at_changes > 0;
  const core::RandomAgent explorer(shape.actions, {config.explore.hold_steps, decisions ? shape.cap : 0});

  std::vector<Block> blocks;
  const int fit_blocks = FitBlocks(shape, out.fit_episodes);
  RunEpisodes(explore, explorer, CeilingSeeds(config), shape, context, 0, out.fit_episodes, true, decisions, fit_blocks,
              options, "ceiling: fit episodes", blocks);
  const int G = FitGroups(fit_blocks);
  std::vector<core::BehaviourCounts> groups;  // block b into group b mod G
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    if (b < static_cast<std::size_t>(G))
      groups.push_back(std::move(*blocks[b].counts));
    else
      groups[b % static_cast<std::size_t>(G)].Merge(*blocks[b].counts);
  }
  RunEpisodes(explore, explorer, CeilingSeeds(config), shape, context, out.fit_episodes, out.test_episodes, false,
              decisions, std::max(1, std::min(out.test_episodes, kBlocks)), options, "ceiling: test episodes", blocks);
  const std::vector<core::LabelledStep> test = Concatenate(blocks);

  const auto estimating = std::chrono::steady_clock::now();
  out.ceiling = core::EstimateIdentifiability(groups, test, prior, out.period_steps);
  out.estimate_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - estimating).count();

  const bool learners_context = context.Names() == ContextList::Default(DesignOf(config, options)).Names();
  if (options.learned && learners_context && !decisions && !config.decisions.at_state_changes &&
      std::max(1, out.heading_sectors) == config.spec.camera.heading_sectors) {
    ScoreLearned(config, options, shape, context, groups, test, out);
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace mmrl::bench
