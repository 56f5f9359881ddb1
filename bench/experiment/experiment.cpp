#include "bench/experiment/experiment.h"

#include <chrono>
#include <memory>
#include <tuple>
#include <utility>

#include <fmt/format.h>

#include "bench/experiment/agent_registry.h"
#include "bench/experiment/provenance.h"
#include "bench/experiment/resources.h"
#include "bench/runner/batch_runner.h"
#include "bench/runner/threads.h"

namespace mmrl::bench {
namespace {

using Clock = std::chrono::steady_clock;
double Since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// The first successful trial of a gated agent (within the first 400) in which the gate changed
// module (the most telling one for Fig. 6), else the first successful one, else trial 0; traced.
std::pair<int, sim::TrialResult> TraceFigureTrial(const AgentRun& multi, const sim::TrialSpec& spec,
                                                  const core::Agent& agent, const SeedPlan& seeds) {
  sim::TrialOptions traced;
  traced.record_trace = true;
  auto run = [&](int i) {
    auto fresh = agent.Fresh();
    return sim::RunTrial(spec, *fresh, seeds.Seed(i), traced);
  };
  int first_success = -1;
  sim::TrialResult first_trace;
  for (int i = 0; i < static_cast<int>(multi.trials.size()) && i < 400; ++i) {
    if (!multi.trials[i].Success()) continue;
    sim::TrialResult r = run(i);
    const bool long_enough = r.trace.size() > 40;
    for (std::size_t k = 1; long_enough && k < r.trace.size(); ++k) {
      if (r.trace[k].module != r.trace[k - 1].module) return {i, std::move(r)};
    }
    if (first_success < 0) {
      first_success = i;
      first_trace = std::move(r);
    }
  }
  if (first_success >= 0) return {first_success, std::move(first_trace)};
  return {0, run(0)};
}

}  // namespace

SeedPlan EvaluationSeeds(const ExperimentConfig& config, int learn_seed) {
  return {config.seed, 0, static_cast<std::uint64_t>(learn_seed)};
}

namespace {

// One learning seed, start to end.
LearnSeedResult RunLearnSeed(const ExperimentConfig& config, int k, const RunOptions& options, ExperimentResult& out) {
  LearnSeedResult seed;
  seed.index = k;
  auto t = Clock::now();
  const core::Experience experience = Explore(config, EpisodeRange::Fitted(config, k), options.threads, options.progress);
  const core::Experience heldout = Explore(config, EpisodeRange::HeldOut(config, k), options.threads, options.progress);
  seed.explore_seconds = Since(t);
  seed.transitions = experience.Transitions();
  seed.heldout_transitions = heldout.Transitions();
  for (int m = 0; m < experience.Modules(); ++m) seed.module_transitions.push_back(experience.Opponent(m).Total());

  t = Clock::now();
  const auto system = Plan(experience, config, options.threads, &seed.plans);
  seed.plan_seconds = Since(t);
  if (heldout.Transitions() > 0) seed.cross_logloss = CrossLogLoss(heldout, *system);

  t = Clock::now();
  const SeedPlan seeds = EvaluationSeeds(config, k);
  AgentContext context{&config.spec, system, nullptr};
  const int behaviours = static_cast<int>(config.spec.opponent.behaviours.size());
  // Agents that replay the gate's runs go after the gate; results stay in eval.agents order.
  std::vector<std::size_t> order;
  for (int pass = 0; pass < 2; ++pass) {
    for (std::size_t i = 0; i < config.eval.agents.size(); ++i) {
      if (FindAgent(config.eval.agents[i])->needs_gate_runs == (pass == 1)) order.push_back(i);
    }
  }
  seed.agents.resize(config.eval.agents.size());
  for (const std::size_t i : order) {
    const std::string& name = config.eval.agents[i];
    const auto agent = MakeAgent(name, context);
    BatchOptions batch;
    batch.threads = options.threads;
    batch.progress = options.progress;
    batch.brief = true;
    batch.label = config.learn.seeds > 1 ? fmt::format("seed {} evaluate {}", k, name) : "evaluate " + name;
    const auto t_agent = Clock::now();
    AgentRun run{name, RunBatch(config.spec, *agent, seeds, config.eval.trials, batch), 0.0, std::nullopt};
    run.seconds = Since(t_agent);
    if (name == "multi-module") {
      context.gate_runs = std::make_shared<const std::vector<core::ModuleRun>>(ModuleRuns(run.trials));
    }
    if (!ModuleRuns(run.trials).empty()) run.diagnostics = Diagnose(run.trials, *system, behaviours);
    if (k == 0 && out.figure_agent.empty() && FindAgent(name)->reads_gate) {
      out.figure_agent = name;
      std::tie(out.figure_trial, out.figure) = TraceFigureTrial(run, config.spec, *agent, seeds);
    }
    for (auto& trial : run.trials) std::vector<sim::StepBrief>().swap(trial.brief);  // diagnosed: drop
    seed.agents[i] = std::move(run);
  }
  seed.eval_seconds = Since(t);
  return seed;
}

}  // namespace

ExperimentResult RunExperiment(const ExperimentConfig& config, const std::string& config_path, const RunOptions& options) {
  const auto start = Clock::now();
  ExperimentResult out;
  out.config = config;
  out.config_path = config_path;
  out.config_dump = CanonicalDump(config);
  out.config_hash = HashText(out.config_dump);
  out.revision = BuildRevision();
  out.threads = EffectiveThreads(options.threads);
  CheckResources(config, MachineResources(), out.threads);
  const core::ModuleMap map = ModuleAssignment(config);
  out.modules = map.Names();
  out.module_of_behaviour = map.OfBehaviour();

  for (int k = 0; k < config.learn.seeds; ++k) {
    if (options.progress && config.learn.seeds > 1) fmt::print(stderr, "learning seed {} of {}\n", k + 1, config.learn.seeds);
    out.seeds.push_back(RunLearnSeed(config, k, options, out));
    out.explore_seconds += out.seeds.back().explore_seconds;
    out.plan_seconds += out.seeds.back().plan_seconds;
    out.eval_seconds += out.seeds.back().eval_seconds;
  }
  out.total_seconds = Since(start);
  return out;
}

}  // namespace mmrl::bench
