#include "bench/experiment/experiment.h"

#include <chrono>
#include <cstdio>
#include <memory>
#include <tuple>
#include <utility>

#include <fmt/format.h>

#include "bench/runner/batch_runner.h"
#include "bench/config/config_loader.h"
#include "core/baseline_agents.h"
#include "core/learned_agents.h"

#ifndef MMRL_SOURCE_DIR
#define MMRL_SOURCE_DIR "."
#endif

namespace mmrl::bench {
namespace {

using Clock = std::chrono::steady_clock;
double Since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

std::unique_ptr<core::Agent> MakeAgent(const std::string& name, const std::shared_ptr<const core::LearnedSystem>& system,
                                       int actions) {
  if (name == "multi-module") return std::make_unique<core::ModuleAgent>(system, core::AgentKind::kMultiModule);
  if (name == "one-module") return std::make_unique<core::ModuleAgent>(system, core::AgentKind::kOneModule);
  if (name == "oracle") return std::make_unique<core::ModuleAgent>(system, core::AgentKind::kOracle);
  return std::make_unique<core::RandomAgent>(actions);
}

// The first successful multi-module trial (within the first 400) in which the gate changed module
// (the most telling one for Fig. 6), else the first successful one, else trial 0; traced.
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

long AgentRun::Successes() const {
  long n = 0;
  for (const auto& t : trials) n += t.Success();
  return n;
}

const AgentRun* ExperimentResult::Agent(const std::string& name) const {
  for (const auto& a : agents) {
    if (a.name == name) return &a;
  }
  return nullptr;
}

SeedPlan EvaluationSeeds(const ExperimentConfig& config) { return {config.seed, 0, 0}; }

std::uint64_t HashText(const std::string& text) {
  Fnv1a h;
  h.Bytes(text.data(), text.size());
  return h.Value();
}

std::string SourceRevision() {
  const std::string cmd = fmt::format("git -C '{}' describe --always --dirty --abbrev=12 2>/dev/null", MMRL_SOURCE_DIR);
  std::string out;
  if (FILE* p = popen(cmd.c_str(), "r")) {
    char buf[128];
    while (fgets(buf, sizeof buf, p)) out += buf;
    pclose(p);
  }
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  return out.empty() ? "unknown" : out;
}

ExperimentResult RunExperiment(const ExperimentConfig& config, const std::string& config_path, const RunOptions& options) {
  const auto start = Clock::now();
  ExperimentResult out;
  out.config = config;
  out.config_path = config_path;
  ExperimentConfig copy = config;
  out.config_dump = MakeSchema(copy).Dump();
  out.config_hash = HashText(out.config_dump);
  out.revision = SourceRevision();
  out.threads = options.threads;
  out.behaviours = config.spec.opponent.behaviours;

  auto t = Clock::now();
  const core::Experience experience = Explore(config, options.threads, options.progress);
  out.explore_seconds = Since(t);
  out.transitions = experience.Transitions();
  for (int m = 0; m < experience.Modules(); ++m) out.module_transitions.push_back(experience.Opponent(m).Total());

  t = Clock::now();
  const auto system = Plan(experience, config, options.threads, &out.plans);
  out.plan_seconds = Since(t);

  t = Clock::now();
  const SeedPlan seeds = EvaluationSeeds(config);
  const int actions = config.spec.Actions().Size();
  for (const auto& name : config.eval.agents) {
    const auto agent = MakeAgent(name, system, actions);
    BatchOptions batch;
    batch.threads = options.threads;
    batch.progress = options.progress;
    batch.label = "evaluate " + name;
    const auto t_agent = Clock::now();
    out.agents.push_back({name, RunBatch(config.spec, *agent, seeds, config.eval.trials, batch), 0.0});
    out.agents.back().seconds = Since(t_agent);
    if (name == "multi-module") {
      std::tie(out.figure_trial, out.figure) = TraceFigureTrial(out.agents.back(), config.spec, *agent, seeds);
    }
  }
  out.eval_seconds = Since(t);
  out.total_seconds = Since(start);
  return out;
}

}  // namespace mmrl::bench
