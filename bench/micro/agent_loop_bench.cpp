// Every learned agent's trial loop against bare physics of the same worlds through the same
// motions (as trial_bench.cpp does for the chaser): a fixed module, one pooled module, the gate of
// eq. 3 with and without its per-step diagnostics (the brief the report's gate diagnostics read),
// the likelihood gate, the filter gate, QMDP on the filter's belief, the shuffled-gate control
// (replaying the module runs of multi-module's own trials here) and exploration (the random agent
// holding its actions, every transition recorded into the experience counts, on the exploration
// spec). The learned system is the paper's (configs/paper.yaml, learning seed 0, 1500 exploration
// episodes to keep the set-up short: the loop's cost does not depend on how well the models fit).
// Target: every loop >= 0.9 of bare physics.
#include <benchmark/benchmark.h>

#include <memory>
#include <string>
#include <vector>

#include "bench/experiment/agent_registry.h"
#include "bench/experiment/diagnostics.h"
#include "bench/experiment/experiment_config.h"
#include "bench/experiment/learning.h"
#include "bench/experiment/stages.h"
#include "bench/micro/bare_physics.h"
#include "bench/micro/ratio_main.h"
#include "core/baseline_agents.h"
#include "core/experience.h"
#include "sim/trial.h"

namespace {

using namespace mmrl;

constexpr int kTrials = 64;

const bench::ExperimentConfig& Config() {
  static const bench::ExperimentConfig config =
      bench::LoadExperimentConfig(MMRL_SOURCE_DIR "/configs/paper.yaml", {"explore.episodes=1500", "learn.seeds=1"});
  return config;
}

const bench::LearnedSeed& Learned() {
  static const bench::LearnedSeed learned = [] {
    const bench::RunOptions options{0, false};
    return bench::LearnSeed(bench::ExploreSeed(Config(), 0, options), Config(), options);
  }();
  return learned;
}

// multi-module's module runs over the benchmark's trials: what shuffled-gate replays.
std::shared_ptr<const std::vector<core::ModuleRun>> GateRuns() {
  static const auto runs = [] {
    const bench::AgentContext context{&Config().spec, Learned().system, nullptr, nullptr, Config().Acting()};
    const auto multi = bench::MakeAgent("multi-module", context);
    sim::TrialOptions options;
    options.record_brief = true;
    std::vector<sim::TrialResult> trials;
    for (int i = 0; i < kTrials; ++i) trials.push_back(sim::RunTrial(Config().spec, *multi, i, options));
    return std::make_shared<const std::vector<core::ModuleRun>>(bench::ModuleRuns(trials));
  }();
  return runs;
}

std::unique_ptr<core::Agent> Make(const std::string& name) {
  if (name == "exploration") {
    return std::make_unique<core::RandomAgent>(
        Config().spec.Actions().Size(), core::DecisionRule{Config().explore.hold_steps, Config().Decisions().max_hold});
  }
  const bench::AgentEntry* entry = bench::FindAgent(name);
  const bench::AgentContext context{&Config().spec, Learned().system,
                                    entry && entry->needs_gate_runs ? GateRuns() : nullptr, nullptr,
                                    Config().Acting()};
  return bench::MakeAgent(name, context);
}

// The agent's trials, `brief` recording the per-step diagnostics, `record` every transition into
// experience counts (as exploration does); returns the control steps.
long AgentLoop(const sim::TrialSpec& spec, core::Agent& agent, bool brief, core::Experience* record) {
  sim::TrialOptions options;
  options.record_brief = brief;
  if (record != nullptr) {
    options.on_transition = [record](const core::Observation& from, int a, const core::Observation& to) {
      record->Add(from, a, to);
    };
  }
  long steps = 0;
  for (int i = 0; i < kTrials; ++i) {
    const auto r = sim::RunTrial(spec, agent, i, options);
    steps += r.steps;
    benchmark::DoNotOptimize(r.final_ball_distance);
  }
  return steps;
}

// Agent `name`'s loop (candidate) against bare stepping of the worlds it drove (baseline).
void LoopVsBare(benchmark::State& state, const std::string& name, bool brief) {
  const bool exploring = name == "exploration";
  const sim::TrialSpec spec = exploring ? Config().ExplorationSpec() : Config().spec;
  const auto agent = Make(name);
  const auto replays = micro::RecordReplays(spec, *agent, kTrials);
  core::Experience experience(spec.camera.Layout(), spec.Actions().Size(), bench::ModuleAssignment(Config()));
  core::Experience* record = exploring ? &experience : nullptr;
  micro::PairedRatio(
      state, [&] { return AgentLoop(spec, *agent, brief, record); }, [&] { return micro::BarePhysics(spec, replays); });
}

struct Case {
  std::string agent;
  bool brief;
  std::string benchmark, label;
};

const std::vector<Case>& Cases() {
  static const std::vector<Case> cases = [] {
    std::vector<Case> out;
    for (const auto& [agent, brief] : std::vector<std::pair<std::string, bool>>{{"fixed-stop", false},
                                                                                {"one-module", false},
                                                                                {"multi-module", false},
                                                                                {"multi-module", true},
                                                                                {"likelihood-gate", false},
                                                                                {"filter-gate", false},
                                                                                {"filter-qmdp", false},
                                                                                {"shuffled-gate", false},
                                                                                {"exploration", false}}) {
      std::string id = agent;
      for (char& c : id) c = c == '-' ? '_' : c;
      out.push_back({agent, brief, "BM_Ratio_" + id + (brief ? "_Brief" : "") + "_LoopVsBarePhysics",
                     agent + (brief ? " (with diagnostics)" : "") + " loop / bare physics"});
    }
    return out;
  }();
  return cases;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<micro::Target> targets;
  for (const Case& c : Cases()) {
    benchmark::RegisterBenchmark(c.benchmark.c_str(), [c](benchmark::State& state) {
      LoopVsBare(state, c.agent, c.brief);
    })->Unit(benchmark::kMillisecond);
    targets.push_back({c.benchmark, c.label, 0.90});
  }
  return micro::RunWithTargets(argc, argv, targets);
}
