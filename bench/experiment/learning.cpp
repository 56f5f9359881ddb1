#include "bench/experiment/learning.h"

#include <algorithm>
#include <chrono>

#include "bench/runner/batch_runner.h"
#include "bench/runner/progress.h"
#include "bench/runner/tbb_executor.h"
#include "core/baseline_agents.h"
#include "core/forward_model.h"
#include "sim/trial.h"
#include "solver/policy_iteration.h"
#include "solver/value_iteration.h"

namespace mmrl::bench {

namespace {

template <class Model>
solver::ValueIterationResult Solve(Model& mdp, const ExperimentConfig& config) {
  const PlannerConfig& planner = config.planner;
  if (config.decisions.at_state_changes) {  // the semi-MDP of holds (solver/held_actions.h)
    mdp.held = solver::MakeHeldActions(mdp.StayProbabilities(), planner.vi.discount, config.decisions.max_hold);
  }
  if (planner.method == "policy-iteration") return solver::PolicyIteration(mdp, planner.vi);
  return solver::ValueIteration(mdp, planner.vi, TbbExecutor());  // blocks share the modules' workers
}

}  // namespace

core::ModuleMap ModuleAssignment(const ExperimentConfig& config) {
  return core::ModuleMap::OnePerBehaviour(config.spec.opponent.behaviours);
}

SeedPlan ExplorationSeeds(const ExperimentConfig& config, int learn_seed) {
  return {core::SplitMix64(config.seed ^ 0x6578706C6F7265ULL), 0, static_cast<std::uint64_t>(learn_seed)};  // "explore"
}

core::Experience Explore(const ExperimentConfig& config, const EpisodeRange& range, int threads, bool progress) {
  const sim::TrialSpec spec = config.ExplorationSpec();
  const core::CellLayout cells = spec.camera.Layout();
  const int actions = spec.Actions().Size();
  const core::ModuleMap modules = ModuleAssignment(config);
  const int episodes = range.count;
  if (episodes <= 0) return core::Experience(cells, actions, modules);
  // A fixed partition into blocks (not threads): each block's counts are merged in block order.
  const int blocks = std::min(episodes, 64);
  std::vector<core::Experience> partial(static_cast<std::size_t>(blocks), core::Experience(cells, actions, modules));
  const SeedPlan seeds = ExplorationSeeds(config, range.learn_seed);
  Progress bar(range.first == 0 ? "explore" : "explore held-out", episodes, progress);
  ParallelFor(blocks, threads, [&](int b) {
    core::Experience& mine = partial[b];
    // Exploration holds its random actions hold_steps, or until the state changes as the agents do.
    core::RandomAgent agent(actions, {config.explore.hold_steps, config.Decisions().change_cap});
    sim::TrialOptions options;
    options.on_transition = [&mine](const core::Observation& from, int a, const core::Observation& to) {
      mine.Add(from, a, to);
    };
    const int first = static_cast<int>(static_cast<long>(episodes) * b / blocks);
    const int last = static_cast<int>(static_cast<long>(episodes) * (b + 1) / blocks);
    for (int e = first; e < last; ++e) {
      sim::RunTrial(spec, agent, seeds.Seed(static_cast<std::uint64_t>(range.first + e)), options);
      bar.Add();
    }
  });
  core::Experience all = std::move(partial[0]);
  for (int b = 1; b < blocks; ++b) all.Merge(partial[b]);
  return all;
}

solver::FactoredMdp ModuleModel(const core::Experience& experience, const ExperimentConfig& config,
                                const std::string& module) {
  const core::CellLayout& cells = experience.Cells();
  const core::CategoricalModel ball(experience.Ball(), cells, config.model.prior);
  const core::CategoricalModel heading(experience.Heading(), config.model.prior);
  const core::RewardModel reward(experience, config.model);
  if (module == "pooled") {
    return core::BuildFactoredMdp(ball, core::CategoricalModel(experience.PooledOpponent(), cells, config.model.prior),
                                  reward, cells, &heading);
  }
  for (int m = 0; m < experience.Modules(); ++m) {
    if (experience.Map().Name(m) == module) {
      return core::BuildFactoredMdp(ball, core::CategoricalModel(experience.Opponent(m), cells, config.model.prior),
                                    reward, cells, &heading);
    }
  }
  std::string names = "pooled";
  for (const auto& n : experience.Map().Names()) names += ", " + n;
  throw std::invalid_argument("unknown module '" + module + "', expected one of " + names);
}

std::shared_ptr<const core::LearnedSystem> Plan(const core::Experience& experience, const ExperimentConfig& config,
                                                int threads, std::vector<PlanStats>* stats) {
  const core::CellLayout& cells = experience.Cells();
  auto system = std::make_shared<core::LearnedSystem>();
  system->cells = cells;
  system->gate = config.gate;
  system->map = experience.Map();
  // The evaluation trials' switching structure: what the filter gate conditions on.
  system->gate_context = core::GateContext::UniformDraws(system->map, config.spec.SwitchSteps());
  system->decision_steps = config.eval.decision_steps;
  system->change_cap = config.Decisions().change_cap;
  const auto ball = std::make_shared<const core::CategoricalModel>(experience.Ball(), cells, config.model.prior);
  system->ball = ball;
  const auto heading = std::make_shared<const core::CategoricalModel>(experience.Heading(), config.model.prior);
  system->heading = heading;
  const core::RewardModel reward(experience, config.model);

  const int M = experience.Modules();
  system->modules.resize(static_cast<std::size_t>(M));
  for (int m = 0; m < M; ++m) {
    system->modules[m].name = system->map.Name(m);
    system->modules[m].opponent =
        std::make_shared<const core::CategoricalModel>(experience.Opponent(m), cells, config.model.prior);
  }
  system->pooled.name = "pooled";
  system->pooled.opponent =
      std::make_shared<const core::CategoricalModel>(experience.PooledOpponent(), cells, config.model.prior);

  std::vector<PlanStats> local(static_cast<std::size_t>(M) + 1);
  // Modules are planned in parallel; each builds its joint matrices, solves, and drops them.
  ParallelFor(M + 1, threads, [&](int i) {
    core::PlannedModule& module = i < M ? system->modules[i] : system->pooled;
    const auto start = std::chrono::steady_clock::now();
    long nonzeros = 0;
    solver::ValueIterationResult vi;
    if (config.planner.form == "explicit") {
      solver::SparseMdp mdp = core::BuildJointMdp(*ball, *module.opponent, reward, cells, heading.get());
      nonzeros = mdp.NonZeros();
      vi = Solve(mdp, config);
    } else {
      solver::FactoredMdp mdp = core::BuildFactoredMdp(*ball, *module.opponent, reward, cells, heading.get());
      nonzeros = mdp.NonZeros();
      vi = Solve(mdp, config);
    }
    module.Q = std::move(vi.Q);
    module.iterations = vi.iterations;
    module.converged = vi.converged;
    local[i] = {module.name, config.planner.form, config.planner.method, vi.iterations, vi.sweeps, vi.converged,
                vi.residual, vi.error_bound, nonzeros,
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()};
  });
  if (stats) *stats = std::move(local);
  return system;
}

}  // namespace mmrl::bench
