// The learning stages of the experiment, run in parallel: random exploration in the simulator
// (episodes in parallel, counts merged in a fixed block order) and planning every module by value
// iteration (modules in parallel).
#pragma once

#include <memory>
#include <vector>

#include "bench/experiment/experiment_config.h"
#include "bench/runner/batch_runner.h"
#include "core/experience.h"
#include "core/learned_agents.h"
#include "core/module_map.h"
#include "solver/factored_mdp.h"

namespace mmrl::bench {

/// Planning figures of one module.
struct PlanStats {
  std::string name;
  std::string form;       ///< model form planned in ("factored", "explicit")
  std::string method;     ///< "value-iteration" or "policy-iteration"
  int iterations = 0;     ///< sweeps or policy improvements
  int sweeps = 0;         ///< Bellman backups
  bool converged = false;
  double residual = 0.0;  ///< Bellman residual of the final V
  double error_bound = 0.0;  ///< guaranteed max |V - V*|
  long nonzeros = 0;      ///< stored transition entries over all actions (factors, or joint matrices)
  double seconds = 0.0;   ///< build + solve
};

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

/// Runs the random exploration episodes of `range` on `threads` workers (0 = all cores).
core::Experience Explore(const ExperimentConfig& config, const EpisodeRange& range, int threads, bool progress);
/// The fitted episodes of learning seed 0.
inline core::Experience Explore(const ExperimentConfig& config, int threads, bool progress) {
  return Explore(config, EpisodeRange::Fitted(config, 0), threads, progress);
}

/// Fits the models (eq. 1) and plans each module and the one-module system (eq. 2).
std::shared_ptr<const core::LearnedSystem> Plan(const core::Experience& experience, const ExperimentConfig& config,
                                                int threads, std::vector<PlanStats>* stats = nullptr);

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
