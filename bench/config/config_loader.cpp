#include "bench/config/config_loader.h"

#include <yaml-cpp/yaml.h>

#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "bench/config/config_error.h"

namespace mmrl::bench {

ConfigSchema MakeSchema(ExperimentConfig& c) {
  ConfigSchema s;
  s.Add("name", &c.name);
  s.Add("seed", &c.seed);
  auto& t = c.spec;
  s.Add("field.width", &t.field.width);
  s.Add("field.length", &t.field.length);
  s.Add("field.wall_thickness", &t.field.wall_thickness);
  s.Add("robot.half_length", &t.robot.half_length);
  s.Add("robot.half_width", &t.robot.half_width);
  s.Add("robot.density", &t.robot.density);
  s.Add("robot.wheel_base", &t.robot.wheel_base);
  s.Add("robot.max_wheel_force", &t.robot.max_wheel_force);
  s.Add("robot.linear_damping", &t.robot.linear_damping);
  s.Add("robot.angular_damping", &t.robot.angular_damping);
  s.Add("robot.catch_depth", &t.robot.catch_depth);
  s.Add("robot.catch_half_width", &t.robot.catch_half_width);
  s.Add("robot.wheel_levels", &t.robot.wheel_levels);
  s.Add("ball.radius", &t.ball.radius);
  s.Add("ball.density", &t.ball.density);
  s.Add("ball.linear_damping", &t.ball.linear_damping);
  s.Add("ball.restitution", &t.ball.restitution);
  s.Add("opponent.half_size", &t.opponent.half_size);
  s.Add("opponent.density", &t.opponent.density);
  s.Add("opponent.speed", &t.opponent.speed);
  s.Add("opponent.switch_period", &t.opponent.switch_period);
  s.Add("opponent.behaviours", &t.opponent.behaviours);
  s.Add("camera.sectors", &t.camera.sectors);
  s.Add("camera.mirror_scale", &t.camera.mirror_scale);
  s.Add("camera.ring_edges", &t.camera.ring_edges);
  s.Add("episode.control_period", &t.episode.control_period);
  s.Add("episode.substeps", &t.episode.substeps);
  s.Add("episode.max_steps", &t.episode.max_steps);
  s.Add("episode.velocity_iterations", &t.episode.velocity_iterations);
  s.Add("episode.position_iterations", &t.episode.position_iterations);
  s.Add("spawn.robot_y_min", &t.spawn.robot_y_min);
  s.Add("spawn.robot_y_max", &t.spawn.robot_y_max);
  s.Add("spawn.opponent_y_min", &t.spawn.opponent_y_min);
  s.Add("spawn.opponent_y_max", &t.spawn.opponent_y_max);
  s.Add("spawn.ball_y_min", &t.spawn.ball_y_min);
  s.Add("spawn.ball_y_max", &t.spawn.ball_y_max);
  s.Add("spawn.heading_spread", &t.spawn.heading_spread);
  s.Add("spawn.min_gap", &t.spawn.min_gap);
  s.Add("explore.episodes", &c.explore.episodes);
  s.Add("explore.max_steps", &c.explore.max_steps);
  s.Add("explore.hold_steps", &c.explore.hold_steps);
  s.Add("explore.spawn_anywhere", &c.explore.spawn_anywhere);
  s.Add("model.prior", &c.model.prior);
  s.Add("model.reward_catch", &c.model.reward_catch);
  s.Add("model.reward_collision", &c.model.reward_collision);
  s.Add("model.reward_step", &c.model.reward_step);
  s.Add("planner.discount", &c.planner.discount);
  s.Add("planner.tolerance", &c.planner.tolerance);
  s.Add("planner.max_iterations", &c.planner.max_iterations);
  s.Add("gate.lambda", &c.gate.lambda);
  s.Add("gate.window", &c.gate.window);
  s.Add("eval.trials", &c.eval.trials);
  s.Add("eval.agents", &c.eval.agents);
  return s;
}

ExperimentConfig ParseExperimentConfig(const std::string& yaml_text, const std::string& file,
                                       const std::vector<std::string>& overrides) {
  ExperimentConfig config;
  ConfigSchema schema = MakeSchema(config);
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::ParserException& e) {
    throw ConfigError(fmt::format("{}:{}:{}: YAML syntax error: {}", file, e.mark.line + 1, e.mark.column + 1, e.msg));
  }
  schema.Apply(root, file);
  for (const auto& o : overrides) schema.ApplyOverride(o);
  try {
    config.Validate();
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    const std::string key = msg.substr(0, msg.find(':'));
    Location where = schema.Where(key);
    if (where.file.empty()) where.file = file + " (default value)";
    throw ConfigError(where.Prefix() + msg);
  }
  return config;
}

ExperimentConfig LoadExperimentConfig(const std::string& path, const std::vector<std::string>& overrides) {
  std::ifstream in(path);
  if (!in) throw ConfigError(fmt::format("{}: cannot open the config file", path));
  std::stringstream text;
  text << in.rdbuf();
  return ParseExperimentConfig(text.str(), path, overrides);
}

}  // namespace mmrl::bench
