#include "bench/experiment/learning.h"

#include <algorithm>
#include <chrono>

#include "bench/runner/batch_runner.h"
#include "bench/runner/parallel_for.h"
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
solver::ValueIterationResult Solve(Model& mdp, const ExperimentConfig& config, const Eigen::VectorXd& V0 = {}) {
  const PlannerConfig& planner = config.planner;
  if (config.decisions.at_state_changes) {  // the semi-MDP of holds (solver/held_actions.h)
    mdp.held = solver::MakeHeldActions(mdp.StayProbabilities(), planner.vi.discount, config.decisions.max_hold);
  }
  if (PlanMethodNamed(planner.method).kind == MethodKind::kPolicyIteration) {
    return solver::PolicyIteration(mdp, planner.vi);
  }
  return solver::ValueIteration(mdp, planner.vi, TbbExecutor(), V0);  // blocks share the modules' workers
}

}  // namespace

core::ModuleMap ModuleAssignment(const ExperimentConfig& config) {
  return core::ModuleMap::OnePerBehaviour(config.spec.opponent.behaviours);
}

SeedPlan ExplorationSeeds(const ExperimentConfig& config, int learn_seed) {
  return {core::SplitMix64(config.seed ^ 0x6578706C6F7265ULL), 0, static_cast<std::uint64_t>(learn_seed)};  // "explore"
}

core::Experience Explore(const ExperimentConfig& config, const EpisodeRange& range, int threads, bool progress,
                         core::TransitionStream* stream) {
  const sim::TrialSpec spec = config.ExplorationSpec();
  const core::CellLayout cells = spec.camera.Layout();
  const int actions = spec.Actions().Size();
  const core::ModuleMap modules = ModuleAssignment(config);
  const int episodes = range.count;
  if (episodes <= 0) return core::Experience(cells, actions, modules);
  // A fixed partition into blocks (not threads): each block's counts are merged in block order.
  const int blocks = std::min(episodes, 64);
  std::vector<core::Experience> partial(static_cast<std::size_t>(blocks), core::Experience(cells, actions, modules));
  std::vector<core::TransitionStream> streams(stream ? static_cast<std::size_t>(blocks) : 0);
  const SeedPlan seeds = ExplorationSeeds(config, range.learn_seed);
  Progress bar(range.first == 0 ? "explore" : "explore held-out", episodes, progress);
  ParallelFor(blocks, threads, [&](int b) {
    core::Experience& mine = partial[b];
    // Exploration holds its random actions hold_steps, or until the state changes as the agents do.
    core::RandomAgent agent(actions, {config.explore.hold_steps, config.Decisions().max_hold});
    sim::TrialOptions options;
    core::TransitionStream* order = stream ? &streams[static_cast<std::size_t>(b)] : nullptr;
    options.on_transition = [&mine, &cells, order](const core::Observation& from, int a, const core::Observation& to) {
      mine.Add(from, a, to);
      if (order) order->Add(core::ContextOf(cells, from), a, to.opp_cell, from.true_behaviour);
    };
    const int first = static_cast<int>(static_cast<long>(episodes) * b / blocks);
    const int last = static_cast<int>(static_cast<long>(episodes) * (b + 1) / blocks);
    for (int e = first; e < last; ++e) {
      sim::RunTrial(spec, agent, seeds.Seed(static_cast<std::uint64_t>(range.first + e)), options);
      if (order) order->EndEpisode();
      bar.Add();
    }
  });
  core::Experience all = std::move(partial[0]);
  for (int b = 1; b < blocks; ++b) all.Merge(partial[b]);
  for (const auto& part : streams) stream->Append(part);  // block order is episode order
  return all;
}

solver::FactoredMdp ModuleModel(const core::Experience& experience, const ExperimentConfig& config,
                                const std::string& module) {
  const core::CellLayout& cells = experience.Cells();
  const core::CategoricalModel ball(experience.Ball(), cells, config.model.prior);
  const core::ContextModel context(experience, config.model.prior);
  const core::RewardModel reward(experience, config.model);
  if (module == "pooled") {
    return core::BuildFactoredMdp(ball, core::CategoricalModel(experience.PooledOpponent(), cells, config.model.prior),
                                  reward, cells, &context);
  }
  for (int m = 0; m < experience.Modules(); ++m) {
    if (experience.Map().Name(m) == module) {
      return core::BuildFactoredMdp(ball, core::CategoricalModel(experience.Opponent(m), cells, config.model.prior),
                                    reward, cells, &context);
    }
  }
  std::string names = "pooled";
  for (const auto& n : experience.Map().Names()) names += ", " + n;
  throw std::invalid_argument("unknown module '" + module + "', expected one of " + names);
}

std::shared_ptr<const core::LearnedSystem> Plan(const core::Experience& experience, const ExperimentConfig& config,
                                                int threads, std::vector<records::PlanRecord>* stats,
                                                const core::GateContext* gate_context, bool plan_pooled) {
  const core::CellLayout& cells = experience.Cells();
  auto system = std::make_shared<core::LearnedSystem>();
  system->cells = cells;
  system->map = experience.Map();
  // The evaluation trials' switching structure: what the filter gate conditions on.
  system->gate_context =
      gate_context ? *gate_context : core::GateContext::UniformDraws(system->map, config.spec.SwitchSteps());
  system->max_hold = config.Decisions().max_hold;
  const auto ball = std::make_shared<const core::CategoricalModel>(experience.Ball(), cells, config.model.prior);
  system->ball = ball;
  const auto context = std::make_shared<const core::ContextModel>(experience, config.model.prior);
  system->context = context;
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

  std::vector<records::PlanRecord> local(static_cast<std::size_t>(M) + (plan_pooled ? 1 : 0));
  // Builds module i's model (i == M: the pooled one), solves it from V0, and keeps its Q; returns V.
  const auto plan = [&](int i, const Eigen::VectorXd& V0) {
    core::PlannedModule& module = i < M ? system->modules[i] : system->pooled;
    const auto start = std::chrono::steady_clock::now();
    long nonzeros = 0, states = 0;
    solver::ValueIterationResult vi;
    if (ModelFormNamed(config.planner.form).joint) {
      solver::SparseMdp mdp = core::BuildJointMdp(*ball, *module.opponent, reward, cells, context.get());
      nonzeros = mdp.NonZeros();
      states = mdp.States();
      vi = Solve(mdp, config, V0);
    } else {
      solver::FactoredMdp mdp = core::BuildFactoredMdp(*ball, *module.opponent, reward, cells, context.get());
      nonzeros = mdp.NonZeros();
      states = mdp.States();
      vi = Solve(mdp, config, V0);
    }
    module.Q = std::move(vi.Q);
    module.iterations = vi.iterations;
    module.converged = vi.converged;
    const records::PlanRecord record{module.name,
                                     config.planner.form,
                                     config.planner.method,
                                     vi.iterations,
                                     vi.sweeps,
                                     vi.converged,
                                     vi.residual,
                                     vi.error_bound,
                                     nonzeros,
                                     std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(),
                                     states};
    if (static_cast<std::size_t>(i) < local.size()) local[static_cast<std::size_t>(i)] = record;
    return std::move(vi.V);
  };
  Eigen::VectorXd start;  // empty: every module from 0
  if (config.planner.warm_start) {
    // The pooled model first, on every thread (its sweep's blocks), then each module from its
    // values. Without plan_pooled it is planned for its values only (not kept in the stats).
    WithThreads(threads, [&] { start = plan(M, {}); });
    if (!plan_pooled) {  // as if never planned: only its values were wanted
      system->pooled.Q.resize(0, 0);
      system->pooled.iterations = 0;
      system->pooled.converged = false;
    }
  }
  // Modules are planned in parallel; each builds its model, solves, and drops it.
  const int jobs = config.planner.warm_start ? M : static_cast<int>(local.size());
  ParallelFor(jobs, threads, [&](int i) { plan(i, start); });
  if (stats) *stats = std::move(local);
  return system;
}

}  // namespace mmrl::bench

namespace mmrl::bench {

records::SelfAssignmentRecord SelfRecord(const SelfLearned& learned) {
  records::SelfAssignmentRecord r;
  const core::AssignmentQuality& q = learned.quality;
  r.modules = learned.assignment.modules;
  r.behaviours = q.behaviours;
  r.transitions = learned.transitions;
  for (const auto n : q.transitions) r.module_transitions.push_back(static_cast<double>(n));
  r.majority = q.majority;
  r.purity = q.purity;
  r.purity_overall = q.purity_overall;
  r.ari = q.ari;
  r.score_by_modules = learned.assignment.score_by_modules;
  r.proposals = learned.assignment.proposals;
  r.iterations = learned.assignment.iterations;
  r.truth_gain = learned.truth.score;
  r.truth_evidence_gain = learned.truth.evidence;
  r.criterion = learned.assignment.criterion;
  r.heldout_transitions = learned.truth.heldout_steps;  // held out for the truth's gains on either criterion
  r.truth_heldout_gain = learned.truth.heldout;
  r.truth_heldout_labelled_gain = learned.truth.heldout_labelled;
  r.plans = learned.plans;
  r.seconds = learned.seconds;
  return r;
}

SelfLearned LearnSelfAssigned(const core::Experience& experience, const core::TransitionStream& stream,
                              const ExperimentConfig& config, int threads) {
  const auto start = std::chrono::steady_clock::now();
  SelfLearned out;
  const core::CellLayout& cells = experience.Cells();
  WithThreads(threads, [&] {
    out.assignment = core::AssignModules(stream, cells, experience.Ball().Actions(), config.model.prior,
                                         config.learn.self, TbbExecutor());
  });
  const int behaviours = static_cast<int>(config.spec.opponent.behaviours.size());
  out.quality = core::ScoreAssignment(out.assignment.label, out.assignment.modules, stream, behaviours);
  out.truth = core::TruthScoreGain(stream, cells, experience.Ball().Actions(), config.model.prior, config.learn.self,
                                   behaviours);
  out.transitions = stream.Steps();
  // For reports and diagnostics only: each behaviour's module is the one most of its steps went to.
  std::vector<std::vector<std::uint64_t>> held(
      static_cast<std::size_t>(behaviours),
      std::vector<std::uint64_t>(static_cast<std::size_t>(out.assignment.modules), 0));
  const auto& truth = stream.Behaviours();
  for (std::size_t i = 0; i < truth.size(); ++i)
    ++held[static_cast<std::size_t>(truth[i])][static_cast<std::size_t>(out.assignment.label[i])];
  std::vector<int> of(static_cast<std::size_t>(behaviours), 0);
  for (int b = 0; b < behaviours; ++b) {
    const auto& row = held[static_cast<std::size_t>(b)];
    of[static_cast<std::size_t>(b)] = static_cast<int>(std::max_element(row.begin(), row.end()) - row.begin());
  }
  std::vector<std::string> names;
  for (int m = 0; m < out.assignment.modules; ++m) names.push_back("self-" + std::to_string(m + 1));
  const core::ModuleMap map = core::ModuleMap::Learned(names, of);
  std::vector<core::TransitionCounts> counts = std::move(out.assignment.counts);
  out.assignment.counts.clear();
  std::vector<std::int8_t>().swap(out.assignment.label);
  const core::Experience self = experience.WithOpponents(map, std::move(counts));
  // The learner knows neither the map nor which module a redraw picks: every module alike.
  const core::GateContext context{config.spec.SwitchSteps(), {}};
  out.system = Plan(self, config, threads, &out.plans, &context, false);  // one-module: the supervised system's
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace mmrl::bench
