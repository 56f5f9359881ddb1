#include "bench/config/config_loader.h"

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>

#include <fmt/format.h>

namespace mmrl::bench {

std::string ReadConfigFile(const std::string& path) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) throw ConfigError(fmt::format("{}: cannot open the config file", path));
  if (std::filesystem::is_directory(status)) {
    throw ConfigError(fmt::format("{}: is a directory, expected a YAML config file", path));
  }
  if (!std::filesystem::is_regular_file(status)) {
    throw ConfigError(fmt::format("{}: is not a regular file, expected a YAML config file", path));
  }
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  if (!in && !in.eof()) throw ConfigError(fmt::format("{}: cannot read the config file", path));
  return text.str();
}

void ApplyConfigText(ConfigSchema& schema, const std::string& yaml_text, const std::string& file,
                     const std::vector<std::string>& overrides) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::ParserException& e) {
    throw ConfigError(fmt::format("{}:{}:{}: YAML syntax error: {}", file, e.mark.line + 1, e.mark.column + 1, e.msg));
  }
  schema.Apply(root, file);
  for (const auto& o : overrides) schema.ApplyOverride(o);
}

ConfigError ErrorAtKey(const ConfigSchema& schema, const ParameterError& error, const std::string& file) {
  for (const auto& key : error.Parameters()) {
    const Location where = schema.Where(key);
    if (!where.file.empty()) return ConfigError(where.Prefix() + error.what());
  }
  return ConfigError(fmt::format("{} (default value): {}", file, error.what()));
}

}  // namespace mmrl::bench
