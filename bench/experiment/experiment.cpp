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
std::pair<int, sim::TrialResult> TraceFigureTrial(
    const AgentRun& multi, const ExperimentConfig& config, int k, const LearnedSeed& learned,
    const std::shared_ptr<const std::vector<core::ModuleRun>>& gate_runs) {
  auto run = [&](int i) { return TraceTrial(config, k, learned, multi.name, gate_runs, i); };
  int first_success = -1;
  sim::TrialResult first_trace;
  for (int i = 0; i < static_cast<int>(multi.trials.size()) && i < 400; ++i) {
    if (!multi.trials[i].Success()) continue;
    sim::TrialResult r = run(i);
    const bool long_enough = r.trace.size() > 40;
    for (std::size_t j = 1; long_enough && j < r.trace.size(); ++j) {
      if (r.trace[j].module != r.trace[j - 1].module) return {i, std::move(r)};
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

namespace {

// One learning seed, start to end.
LearnSeedResult RunLearnSeed(const ExperimentConfig& config, int k, const RunOptions& options, ExperimentResult& out) {
  LearnSeedResult seed;
  seed.index = k;
  const ExploredSeed explored = ExploreSeed(config, k, options);
  seed.explore_seconds = explored.seconds;
  seed.explored_transitions = explored.fitted->Transitions();
  seed.heldout_transitions = explored.heldout->Transitions();
  for (int m = 0; m < explored.fitted->Modules(); ++m)
    seed.module_transitions.push_back(explored.fitted->Opponent(m).Total());

  LearnedSeed learned = LearnSeed(explored, config, options);
  seed.plan_seconds = learned.seconds;
  seed.plans = learned.plans;
  seed.cross_logloss = learned.cross_logloss;
  if (learned.self) seed.self_assignment = SelfRecord(*learned.self);

  const auto t = Clock::now();
  std::shared_ptr<const std::vector<core::ModuleRun>> gate_runs;
  seed.agents.resize(config.eval.agents.size());
  const AgentRun* baseline = nullptr;  // the adaptive budget's baseline, run first
  for (const std::size_t i : EvaluationOrder(config)) {
    const std::string& name = config.eval.agents[i];
    AgentRun run = EvaluateAgent(config, k, learned, name, gate_runs, options, baseline);
    if (k == 0 && out.figure_agent.empty() && FindAgent(name)->reads_gate) {
      out.figure_agent = name;
      std::tie(out.figure_trial, out.figure) = TraceFigureTrial(run, config, k, learned, gate_runs);
    }
    seed.agents[i] = std::move(run);
    if (config.eval.adaptive.enabled && name == config.eval.adaptive.baseline) baseline = &seed.agents[i];
  }
  seed.eval_seconds = Since(t);
  return seed;
}

}  // namespace

void TraceFigure(const ExperimentConfig& config, const LearnedSeed& learned, const std::vector<AgentRun>& agents,
                 const RunOptions& options, ExperimentResult& out) {
  for (const std::size_t i : EvaluationOrder(config)) {
    const std::string& name = config.eval.agents[i];
    if (!FindAgent(name)->reads_gate || i >= agents.size()) continue;
    std::shared_ptr<const std::vector<core::ModuleRun>> gate_runs;  // what a replaying control replays
    if (FindAgent(name)->needs_gate_runs) EvaluateAgent(config, 0, learned, GateRunsSource().name, gate_runs, options);
    out.figure_agent = name;
    std::tie(out.figure_trial, out.figure) = TraceFigureTrial(agents[i], config, 0, learned, gate_runs);
    return;
  }
}

ExperimentResult RunExperiment(const ExperimentConfig& config, const std::string& config_path,
                               const RunOptions& options) {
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
    if (options.progress && config.learn.seeds > 1)
      fmt::print(stderr, "learning seed {} of {}\n", k + 1, config.learn.seeds);
    out.seeds.push_back(RunLearnSeed(config, k, options, out));
    out.explore_seconds += out.seeds.back().explore_seconds;
    out.plan_seconds += out.seeds.back().plan_seconds;
    out.eval_seconds += out.seeds.back().eval_seconds;
  }
  out.total_seconds = Since(start);
  return out;
}

}  // namespace mmrl::bench
