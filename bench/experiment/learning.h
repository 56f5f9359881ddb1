// The learning stages of the experiment, run in parallel: random exploration in the simulator
// (episodes in parallel, counts merged in a fixed block order) and planning every module by value
// iteration (modules in parallel).
#pragma once

#include <memory>
#include <vector>

#include "bench/experiment/experiment_config.h"
#include "bench/runner/batch_runner.h"
#include "common/records.h"
#include "core/experience.h"
#include "core/learned_agents.h"
#include "core/module_map.h"
#include "core/self_assignment.h"
#include "core/transition_stream.h"
#include "solver/factored_mdp.h"

namespace mmrl::bench {

/// Which exploration episodes to run: indices [first, first + count) of learning seed
/// `learn_seed`'s episode stream.
struct EpisodeRange {
  int learn_seed = 0;
  int first = 0;
  int count = 0;
  /// The fitted episodes of `learn_seed`: [0, explore.episodes).
  static EpisodeRange Fitted(const ExperimentConfig& config, int learn_seed) {
    return {learn_seed, 0, config.explore.episodes};
  }
  /// Its held-out episodes: [explore.episodes, + explore.heldout_episodes), never fitted.
  static EpisodeRange HeldOut(const ExperimentConfig& config, int learn_seed) {
    return {learn_seed, config.explore.episodes, config.explore.heldout_episodes};
  }
};

/// Runs the random exploration episodes of `range` on `threads` workers (0 = all cores). With
/// `stream`, also every opponent transition in episode order (what self assignment learns from).
core::Experience Explore(const ExperimentConfig& config, const EpisodeRange& range, int threads, bool progress,
                         core::TransitionStream* stream = nullptr);
/// The fitted episodes of learning seed 0.
inline core::Experience Explore(const ExperimentConfig& config, int threads, bool progress) {
  return Explore(config, EpisodeRange::Fitted(config, 0), threads, progress);
}

/// Fits the models (eq. 1) and plans each module and the one-module system (eq. 2). The gates
/// that read the task's switching structure (filter) get `gate_context`, by default the
/// supervised one: uniform draws of the behaviours every switch period, mapped by the modules.
/// Without `plan_pooled` the one-module system is left unplanned (no Q) and `stats` has no line for it.
std::shared_ptr<const core::LearnedSystem> Plan(const core::Experience& experience, const ExperimentConfig& config,
                                                int threads, std::vector<records::PlanRecord>* stats = nullptr,
                                                const core::GateContext* gate_context = nullptr,
                                                bool plan_pooled = true);

/// The self-assigned modules of one learning seed (learn.assignment: self).
struct SelfLearned {
  std::shared_ptr<const core::LearnedSystem>
      system;  ///< its modules (names self-1, ...); map: behaviour -> module holding most of it
  std::vector<records::PlanRecord> plans;  ///< per module (the one-module system is the supervised one's)
  core::SelfAssignment assignment;         ///< without its labels (dropped once scored)
  core::AssignmentQuality quality;         ///< against the true behaviours (reports only)
  core::TruthGain truth;                   ///< the true labels' gain over one module (reports only)
  std::uint64_t transitions = 0;           ///< steps assigned
  double seconds = 0.0;                    ///< assignment + planning
};

/// The record a report and the store keep of it.
records::SelfAssignmentRecord SelfRecord(const SelfLearned& learned);

/// Creates modules from `stream` alone (core/self_assignment.h; the labels only score it), fits
/// them with `experience`'s shared ball, heading and reward counts and plans them. Their gate
/// context knows no behaviour-to-module map: a redraw lands on every module alike.
SelfLearned LearnSelfAssigned(const core::Experience& experience, const core::TransitionStream& stream,
                              const ExperimentConfig& config, int threads);

/// The fitted model of one module ("pooled": the one-module system) in factored form, as planned.
/// std::invalid_argument naming the known modules for any other name.
solver::FactoredMdp ModuleModel(const core::Experience& experience, const ExperimentConfig& config,
                                const std::string& module);

/// The module of each opponent behaviour: the paper's fixed assignment, one module per behaviour.
core::ModuleMap ModuleAssignment(const ExperimentConfig& config);

/// The seed stream of learning seed `learn_seed`'s exploration episodes (distinct from
/// evaluation trials and from every other learning seed's).
SeedPlan ExplorationSeeds(const ExperimentConfig& config, int learn_seed = 0);

}  // namespace mmrl::bench
