#include "bench/experiment/stages.h"

#include <algorithm>
#include <chrono>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

#include "bench/experiment/agent_registry.h"
#include "bench/runner/batch_runner.h"

namespace mmrl::bench {
namespace {

using Clock = std::chrono::steady_clock;
double Since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

}  // namespace

SeedPlan EvaluationSeeds(const ExperimentConfig& config, int learn_seed) {
  return {config.seed, 0, static_cast<std::uint64_t>(learn_seed)};
}

ExploredSeed ExploreSeed(const ExperimentConfig& config, int k, const RunOptions& options) {
  const auto t = Clock::now();
  ExploredSeed out;
  std::shared_ptr<core::TransitionStream> stream;
  if (config.learn.assignment == "self") stream = std::make_shared<core::TransitionStream>();
  out.fitted = std::make_shared<const core::Experience>(
      Explore(config, EpisodeRange::Fitted(config, k), options.threads, options.progress, stream.get()));
  out.stream = std::move(stream);
  out.heldout = std::make_shared<const core::Experience>(
      Explore(config, EpisodeRange::HeldOut(config, k), options.threads, options.progress));
  out.seconds = Since(t);
  return out;
}

LearnedSeed LearnSeed(const ExploredSeed& explored, const ExperimentConfig& config, const RunOptions& options) {
  const auto t = Clock::now();
  LearnedSeed out;
  out.system = Plan(*explored.fitted, config, options.threads, &out.plans);
  if (explored.heldout->Transitions() > 0) out.cross_logloss = CrossLogLoss(*explored.heldout, *out.system);
  if (config.learn.assignment == "self") {
    if (!explored.stream)
      throw std::invalid_argument("LearnSeed: learn.assignment self needs the exploration's stream");
    out.self = LearnSelfAssigned(*explored.fitted, *explored.stream, config, options.threads);
  }
  out.seconds = Since(t);
  return out;
}

namespace {

// The agent's context: both learned systems, and this point's evaluation settings.
AgentContext ContextFor(const ExperimentConfig& config, const LearnedSeed& learned,
                        std::shared_ptr<const std::vector<core::ModuleRun>> gate_runs) {
  return {&config.spec, learned.system, std::move(gate_runs), learned.self ? learned.self->system : nullptr,
          config.Acting()};
}

}  // namespace

sim::TrialResult TraceTrial(const ExperimentConfig& config, int k, const LearnedSeed& learned, const std::string& name,
                            const std::shared_ptr<const std::vector<core::ModuleRun>>& gate_runs, int trial) {
  const auto agent = MakeAgent(name, ContextFor(config, learned, gate_runs));
  sim::TrialOptions traced;
  traced.record_trace = true;
  return sim::RunTrial(config.spec, *agent, EvaluationSeeds(config, k).Seed(static_cast<std::uint64_t>(trial)), traced);
}

bool Adaptive(const ExperimentConfig& config, const std::string& name) {
  if (!config.eval.adaptive.enabled || !DependsOnGate(name)) return false;
  const AgentEntry* entry = FindAgent(name);
  if (entry && entry->needs_gate_runs) return false;  // a control replaying the gate's runs: all of them
  if (ProvidesGateRuns(name)) {  // the source of those runs runs in full when a listed agent replays them
    for (const auto& other : config.eval.agents) {
      const AgentEntry* e = FindAgent(other);
      if (e && e->needs_gate_runs) return false;
    }
  }
  return true;
}

AgentRun EvaluateAgent(const ExperimentConfig& config, int k, const LearnedSeed& learned, const std::string& name,
                       std::shared_ptr<const std::vector<core::ModuleRun>>& gate_runs, const RunOptions& options,
                       const AgentRun* baseline) {
  // The learned system may come from another sweep point with other evaluation settings (gate.*,
  // eval.decision_steps): the agent acts with this point's.
  const AgentContext context = ContextFor(config, learned, gate_runs);
  const AgentEntry* entry = FindAgent(name);
  const bool self = entry && entry->needs_self;
  const std::shared_ptr<const core::LearnedSystem> system = self ? context.self_system : context.system;
  const auto agent = MakeAgent(name, context);
  BatchOptions batch;
  batch.threads = options.threads;
  batch.progress = options.progress;
  batch.brief = true;
  const std::string label = config.learn.seeds > 1 ? fmt::format("seed {} evaluate {}", k, name) : "evaluate " + name;
  batch.label = label;
  const auto t = Clock::now();
  AgentRun run{name, {}, 0.0, std::nullopt, std::nullopt};
  const SeedPlan seeds = EvaluationSeeds(config, k);
  if (!Adaptive(config, name)) {
    run.trials = RunBatch(config.spec, *agent, seeds, config.eval.trials, batch);
  } else {
    const AdaptiveConfig& rule = config.eval.adaptive;
    if (baseline == nullptr || baseline->name != rule.baseline ||
        baseline->trials.size() != static_cast<std::size_t>(config.eval.trials)) {
      throw std::invalid_argument("EvaluateAgent: adaptive agent '" + name + "' needs the whole run of its baseline '" +
                                  rule.baseline + "' on learning seed " + std::to_string(k));
    }
    SequentialStop stop{rule.baseline, rule.alpha, rule.block, 0, 1.0, 0, 0, false};
    PairedEProcess e;
    while (run.trials.size() < static_cast<std::size_t>(config.eval.trials) && !stop.decided) {
      batch.first = static_cast<int>(run.trials.size());
      const int count = std::min(rule.block, config.eval.trials - batch.first);
      batch.label =
          fmt::format("{} (adaptive: trials {}-{}, E = {:.3g})", label, batch.first, batch.first + count - 1, e.E());
      std::vector<sim::TrialResult> block = RunBatch(config.spec, *agent, seeds, count, batch);
      for (auto& trial : block) {
        e.Add(trial.Success(), baseline->trials[run.trials.size()].Success());
        run.trials.push_back(std::move(trial));
      }
      stop.decided = e.Decided(rule.alpha);  // looked at after whole blocks only
    }
    stop.trials = static_cast<int>(run.trials.size());
    stop.e_value = e.E();
    stop.agent_wins = e.AgentWins();
    stop.baseline_wins = e.BaselineWins();
    run.stop = stop;
  }
  run.seconds = Since(t);
  auto runs = std::make_shared<const std::vector<core::ModuleRun>>(ModuleRuns(run.trials));
  if (!runs->empty()) {
    const int behaviours = static_cast<int>(config.spec.opponent.behaviours.size());
    run.diagnostics = Diagnose(run.trials, *system, behaviours);
    // Self-assigned modules differ in number from seed to seed: the confusion's columns become the
    // majority behaviour of the module in control, the same B columns on every seed.
    if (self)
      run.diagnostics->confusion = ByMajority(run.diagnostics->confusion, learned.self->quality.majority, behaviours);
  }
  if (ProvidesGateRuns(name)) gate_runs = std::move(runs);
  for (auto& trial : run.trials) std::vector<sim::StepBrief>().swap(trial.brief);  // diagnosed: drop
  return run;
}

std::vector<std::size_t> EvaluationOrder(const std::vector<std::string>& agents, const std::string& first) {
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < agents.size(); ++i) {
    if (agents[i] == first) order.push_back(i);
  }
  for (int pass = 0; pass < 2; ++pass) {
    for (std::size_t i = 0; i < agents.size(); ++i) {
      const AgentEntry* entry = FindAgent(agents[i]);
      if (agents[i] != first && (entry && entry->needs_gate_runs) == (pass == 1)) order.push_back(i);
    }
  }
  return order;
}

std::vector<std::size_t> EvaluationOrder(const ExperimentConfig& config) {
  return EvaluationOrder(config.eval.agents, config.eval.adaptive.enabled ? config.eval.adaptive.baseline : "");
}

}  // namespace mmrl::bench
