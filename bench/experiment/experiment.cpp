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

SeedPlan EvaluationSeeds(const ExperimentConfig& config) { return {config.seed, 0, 0}; }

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

  auto t = Clock::now();
  const core::Experience experience = Explore(config, options.threads, options.progress);
  out.explore_seconds = Since(t);
  out.transitions = experience.Transitions();
  for (int m = 0; m < experience.Modules(); ++m) out.module_transitions.push_back(experience.Opponent(m).Total());
  out.modules = experience.Map().Names();
  out.module_of_behaviour = experience.Map().OfBehaviour();

  t = Clock::now();
  const auto system = Plan(experience, config, options.threads, &out.plans);
  out.plan_seconds = Since(t);

  t = Clock::now();
  const SeedPlan seeds = EvaluationSeeds(config);
  const AgentContext context{&config.spec, system};
  for (const auto& name : config.eval.agents) {
    const auto agent = MakeAgent(name, context);
    BatchOptions batch;
    batch.threads = options.threads;
    batch.progress = options.progress;
    batch.label = "evaluate " + name;
    const auto t_agent = Clock::now();
    out.agents.push_back({name, RunBatch(config.spec, *agent, seeds, config.eval.trials, batch), 0.0});
    out.agents.back().seconds = Since(t_agent);
    if (out.figure_agent.empty() && FindAgent(name)->reads_gate) {
      out.figure_agent = name;
      std::tie(out.figure_trial, out.figure) = TraceFigureTrial(out.agents.back(), config.spec, *agent, seeds);
    }
  }
  out.eval_seconds = Since(t);
  out.total_seconds = Since(start);
  return out;
}

}  // namespace mmrl::bench
