#include "bench/experiment/experiment_config.h"

#include <algorithm>
#include <numbers>
#include <string>

#include <fmt/format.h>

#include "bench/config/config_loader.h"
#include "bench/experiment/agent_registry.h"
#include "sim/spawn.h"

namespace mmrl::bench {

sim::TrialSpec ExperimentConfig::ExplorationSpec() const {
  sim::TrialSpec s = spec;
  s.episode.max_steps = explore.max_steps;
  if (explore.spawn_anywhere) {
    const double L = s.field.length;
    s.spawn.robot_y_min = s.spawn.opponent_y_min = s.spawn.ball_y_min = 0.0;
    s.spawn.robot_y_max = s.spawn.opponent_y_max = s.spawn.ball_y_max = L;
    s.spawn.heading_spread = std::numbers::pi;
    s.synthetic.random_start = true;  // the synthetic world's "anywhere": the ball at any ring
  }
  if (explore.heading_spread >= 0.0) s.spawn.heading_spread = explore.heading_spread;
  if (explore.opponent_side_margin >= 0.0) s.spawn.opponent_side_margin = explore.opponent_side_margin;
  return s;
}

void ExperimentConfig::Validate() const {
  CheckFields(*this);
  spec.Validate();
  // The exploration's own spawn (other bands, heading spread, margin) must work too: its errors
  // name the explore.* keys that made it, beside the spawn.* ones.
  try {
    ExplorationSpec().Validate();
  } catch (const ParameterError& e) {
    std::vector<std::string> keys = {"explore.opponent_side_margin", "explore.heading_spread",
                                     "explore.spawn_anywhere"};
    keys.insert(keys.end(), e.Parameters().begin(), e.Parameters().end());
    throw ParameterError(keys, "in exploration episodes: " + e.Problem());
  }
  const auto& behaviours = spec.opponent.behaviours;
  for (const auto& agent : eval.agents) {  // a fixed-module control needs its module in this run
    const AgentEntry* e = FindAgent(agent);
    if (e && !e->needs_module.empty() &&
        std::find(behaviours.begin(), behaviours.end(), e->needs_module) == behaviours.end()) {
      throw ParameterError(
          std::vector<std::string>{"eval.agents", "opponent.behaviours"},
          "agent '" + agent + "' needs a module '" + e->needs_module + "', but opponent.behaviours does not list it");
    }
  }
  const auto has = [&](const std::string& agent) {
    return std::find(eval.agents.begin(), eval.agents.end(), agent) != eval.agents.end();
  };
  const std::string& source = GateRunsSource().name;
  for (const auto& agent : eval.agents) {
    const AgentEntry* e = FindAgent(agent);
    if (e && e->needs_self && learn.assignment != "self") {  // its modules are learned only then
      throw ParameterError(std::vector<std::string>{"eval.agents", "learn.assignment"},
                           "agent '" + agent + "' acts with self-assigned modules: set learn.assignment: self");
    }
    // a replaying control replays the gate's own module runs
    if (e && e->needs_gate_runs && !has(source)) {
      throw ParameterError("eval.agents", "agent '" + agent + "' replays the module runs of '" + source +
                                              "', so eval.agents must list '" + source + "' too");
    }
  }
  if (eval.adaptive.enabled) {  // the baseline runs in full, once per learning seed, before the gated agents
    const AgentEntry* b = FindAgent(eval.adaptive.baseline);
    if (!has(eval.adaptive.baseline.c_str())) {
      throw ParameterError(std::vector<std::string>{"eval.adaptive.baseline", "eval.agents"},
                           "the adaptive baseline '" + eval.adaptive.baseline + "' must be one of eval.agents");
    }
    if (b == nullptr || b->reads_gate || b->needs_gate_runs) {
      throw ParameterError("eval.adaptive.baseline", "the adaptive baseline '" + eval.adaptive.baseline +
                                                         "' depends on the gate; choose an agent that does not "
                                                         "(one-module, oracle, fixed-<behaviour>, random)");
    }
    if (eval.adaptive.block > eval.trials) {
      throw ParameterError(std::vector<std::string>{"eval.adaptive.block", "eval.trials"},
                           "eval.adaptive.block (" + std::to_string(eval.adaptive.block) +
                               ") must not exceed eval.trials (" + std::to_string(eval.trials) + ")");
    }
  }
  if (learn.assignment == "self" && learn.self.criterion == "heldout" && explore.episodes < learn.self.heldout_every) {
    throw ParameterError(std::vector<std::string>{"learn.self.heldout_every", "explore.episodes"},
                         "learn.self.criterion: heldout holds out every " + std::to_string(learn.self.heldout_every) +
                             "th exploration episode, and explore.episodes is " + std::to_string(explore.episodes) +
                             ": none would be held out");
  }
  if (planner.warm_start && PlanMethodNamed(planner.method).kind != MethodKind::kValueIteration) {
    throw ParameterError(std::vector<std::string>{"planner.warm_start", "planner.method"},
                         "planner.warm_start starts value iteration from the pooled model's values; planner.method " +
                             planner.method + " does not iterate from a start: set planner.method: value-iteration");
  }
  if (decisions.at_state_changes && eval.decision_steps != 1) {
    throw ParameterError(
        std::vector<std::string>{"eval.decision_steps", "decisions.at_state_changes"},
        "with decisions at state changes the agents decide when the state changes: eval.decision_steps "
        "must be 1, got " +
            std::to_string(eval.decision_steps));
  }
  if (decisions.at_state_changes && !PlanMethodNamed(planner.method).plans_holds) {
    throw ParameterError(
        std::vector<std::string>{"planner.method", "decisions.at_state_changes"},
        "decisions at state changes (a semi-MDP) are planned by value-iteration only, got '" + planner.method + "'");
  }
  ValidateWithin("planner", [&] { planner.vi.Validate(); });
}

ExperimentConfig ParseExperimentConfig(const std::string& yaml_text, const std::string& file,
                                       const std::vector<std::string>& overrides) {
  return ParseConfig<ExperimentConfig>(yaml_text, file, overrides);
}

ExperimentConfig LoadExperimentConfig(const std::string& path, const std::vector<std::string>& overrides) {
  return LoadConfig<ExperimentConfig>(path, overrides);
}

std::span<const RetiredSetting> ExperimentConfig::Retired() {
  static constexpr RetiredSetting kRetired[] = {
      {"synthetic.enabled: false", "world: field"},  // 0.1.0: the world became a registered name (sim/world.h)
      {"synthetic.enabled: true", "world: synthetic"},
  };
  return kRetired;
}

std::string CanonicalDump(const ExperimentConfig& config) {
  ExperimentConfig copy = config;
  return BuildSchema(copy).Dump();
}

ConfigError LocateError(const std::string& path, const std::vector<std::string>& overrides, const ParameterError& e) {
  ExperimentConfig config;
  ConfigSchema schema = BuildSchema(config);
  ApplyConfigText(schema, ReadConfigFile(path), path, overrides);
  return ErrorAtKey(schema, e, path);
}

std::vector<SettingSource> SettingSources(const std::string& path, const std::vector<std::string>& overrides) {
  ExperimentConfig config;
  ConfigSchema schema = BuildSchema(config);
  ApplyConfigText(schema, ReadConfigFile(path), path, overrides);
  std::vector<SettingSource> out;
  for (const auto& key : schema.Keys()) out.push_back({key, schema.Value(key), schema.Source(key)});
  return out;
}

}  // namespace mmrl::bench
