#include "app/config_commands.h"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>

#include <fmt/format.h>

#include "app/cli_checks.h"
#include "bench/config/config_error.h"
#include "bench/config/config_schema.h"
#include "bench/experiment/agent_registry.h"
#include "bench/experiment/experiment.h"
#include "bench/experiment/resources.h"
#include "bench/runner/batch_runner.h"
#include "bench/runner/progress.h"
#include "bench/runner/threads.h"

namespace mmrl::app {

CLI::App* AddCheckCommand(CLI::App& app, CheckRequest& request) {
  auto* check = app.add_subcommand("check",
                                   "Validate a config (and key=value overrides) without running anything;\n"
                                   "print every setting with where its value came from");
  check->add_option("config", request.config, "YAML config file")->required();
  check->add_option("overrides", request.overrides, "dotted key=value overrides, e.g. opponent.speed=0.5");
  return check;
}

CLI::App* AddKeysCommand(CLI::App& app, KeysRequest& request) {
  auto* keys = app.add_subcommand("keys", "List every config key with its default, unit, allowed range and meaning");
  keys->add_flag("--markdown", request.markdown, "print a Markdown table");
  return keys;
}

CLI::App* AddTrialsCommand(CLI::App& app, TrialsRequest& request) {
  auto* run_trials = app.add_subcommand("trials",
                                        "Run a batch of trials of an agent that needs no learning\n"
                                        "(random, chaser) and print its outcomes and result hash");
  run_trials->add_option("config", request.config, "YAML config file")->required();
  run_trials->add_option("overrides", request.overrides, "dotted key=value overrides, e.g. eval.trials=500");
  run_trials->add_option("--policy", request.policy, "agent: random or chaser")->capture_default_str();
  run_trials->add_option("--trials,-n", request.trials, "number of trials (default: eval.trials from the config)")
      ->check(PositiveNumber());
  run_trials->add_option("--threads,-j", request.threads, "worker threads (0 = all cores)")->check(ThreadCount());
  run_trials->add_flag("--json", request.json, "print a machine-readable summary on stdout");
  return run_trials;
}

int TrialsCommand(const TrialsRequest& request, Cluster*) {
  const std::string& path = request.config;
  const std::string& policy = request.policy;
  const int trials = request.trials, threads = request.threads;
  const bool json = request.json;
  std::vector<std::string> overrides = request.overrides;
  if (trials > 0) overrides.push_back(fmt::format("eval.trials={}", trials));  // checked as the config's own value is
  const bench::ExperimentConfig config = bench::LoadExperimentConfig(path, overrides);
  try {
    bench::CheckTrialBatch(config, bench::MachineResources());
  } catch (const ParameterError& e) {
    throw bench::LocateError(path, overrides, e);
  }
  const bench::AgentEntry* entry = bench::FindAgent(policy);
  if (entry == nullptr || entry->needs_learning) {
    std::string usable;
    for (const auto& e : bench::Agents()) {
      if (!e.needs_learning) usable += (usable.empty() ? "" : ", ") + e.name;
    }
    throw bench::ConfigError(fmt::format("--policy: {} '{}', expected one of {} (learned agents run with `mmrl run`)",
                                         entry ? "needs learning:" : "unknown policy", policy, usable));
  }
  const auto agent = bench::MakeAgent(policy, {&config.spec, nullptr, nullptr, nullptr, config.Acting()});
  const int n = config.eval.trials;
  bench::BatchOptions options;
  options.threads = threads;
  options.progress = bench::StderrIsTerminal();
  options.label = "trials " + policy;
  const auto start = std::chrono::steady_clock::now();
  const auto results = bench::RunBatch(config.spec, *agent, bench::EvaluationSeeds(config), n, options);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  const sim::OutcomeCounts counts = sim::CountOutcomes(results);
  long steps = 0;
  for (const auto& r : results) steps += r.steps;
  const double rate = static_cast<double>(counts.caught) / n;
  const std::uint64_t hash = bench::HashResults(results);
  const int used = bench::EffectiveThreads(threads);
  if (json) {
    std::string outcomes;
    for (const sim::Outcome o : sim::kOutcomes) {
      outcomes += fmt::format("{}\"{}\": {}", outcomes.empty() ? "" : ", ", sim::OutcomeName(o), counts.Of(o));
    }
    fmt::print(
        "{{\"config\": \"{}\", \"policy\": \"{}\", \"seed\": {}, \"trials\": {}, \"successes\": {}, \"rate\": {:.6f}, "
        "\"outcomes\": {{{}}}, \"mean_steps\": {:.3f}, \"threads\": {}, \"seconds\": {:.3f}, \"hash\": \"{:016x}\"}}\n",
        path, policy, config.seed, n, counts.caught, rate, outcomes, static_cast<double>(steps) / n, used, secs, hash);
  } else {
    fmt::print("{} trials of '{}' on {} (seed {}): {} caught ({:.1f}%), {} collided, {} timed out, {} invalid\n", n,
               policy, path, config.seed, counts.caught, 100.0 * rate, counts.collided, counts.timeout, counts.invalid);
    fmt::print("mean steps {:.1f}, {:.2f} s ({:.0f} trials/s on {} threads), result hash {:016x}\n",
               static_cast<double>(steps) / n, secs, n / secs, used, hash);
  }
  return 0;
}

int CheckCommand(const CheckRequest& request, Cluster*) {
  const std::string& path = request.config;
  const std::vector<std::string>& overrides = request.overrides;
  const bench::ExperimentConfig config = bench::LoadExperimentConfig(path, overrides);  // as `run` would
  try {
    bench::CheckResources(config, bench::MachineResources(), bench::EffectiveThreads(0));
  } catch (const ParameterError& e) {
    throw bench::LocateError(path, overrides, e);
  }
  const auto settings = bench::SettingSources(path, overrides);
  std::size_t width = 0;
  for (const auto& s : settings) width = std::max(width, s.key.size() + s.value.size() + 3);
  for (const auto& s : settings) {
    const std::string kv = s.key + " = " + s.value;
    fmt::print("{:<{}}  # {}\n", kv, width, s.source);
  }
  fmt::print("{}: OK ({} settings)\n", path, settings.size());
  return 0;
}

int KeysCommand(const KeysRequest& request, Cluster*) {
  const bool markdown = request.markdown;
  bench::ExperimentConfig defaults;
  const auto docs = bench::BuildSchema(defaults).Docs();
  if (markdown) fmt::print("| key | default | unit | allowed | meaning |\n|---|---|---|---|---|\n");
  for (const auto& d : docs) {
    if (markdown) {
      fmt::print("| `{}` | `{}` | {} | {} | {} |\n", d.key, d.default_value, d.unit, d.range, d.doc);
    } else {
      fmt::print("{} = {}{}{}\n    {}\n", d.key, d.default_value, d.unit.empty() ? "" : " " + d.unit,
                 d.range.empty() ? "" : "   (" + d.range + ")", d.doc);
    }
  }
  return 0;
}

}  // namespace mmrl::app
