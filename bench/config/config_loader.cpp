#include "bench/config/config_loader.h"

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>

#include <fmt/format.h>

#include "bench/config/yaml_input.h"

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
  if (std::filesystem::file_size(path, ec) > kMaxYamlBytes) {
    throw ConfigError(fmt::format("{}: {} bytes; a config is at most {} (a few kB is usual): is this the right file?",
                                  path, std::filesystem::file_size(path, ec), kMaxYamlBytes));
  }
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  if (!in && !in.eof()) throw ConfigError(fmt::format("{}: cannot read the config file", path));
  return text.str();
}

void ApplyConfigText(ConfigSchema& schema, const std::string& yaml_text, const std::string& file,
                     const std::vector<std::string>& overrides) {
  const YAML::Node root = LoadYaml(yaml_text, file);
  if (root.IsMap() && root["base"].IsDefined() && root["sweep"].IsDefined()) {
    throw ConfigError(fmt::format(
        "{}: a sweep file (it has base: and sweep:), not a config: run it with `mmrl sweep {}`", file, file));
  }
  schema.Apply(root, file);
  for (const auto& o : overrides) schema.ApplyOverride(o);
}

ConfigError ErrorAtKey(const ConfigSchema& schema, const ParameterError& error, const std::string& file) {
  // Placed where the first of its keys was set; when several were set, each is named with its
  // place, so a value given on the command line is not blamed on a line of the file.
  std::vector<std::pair<std::string, Location>> set;
  for (const auto& key : error.Parameters()) {
    const Location where = schema.Where(key);
    if (!where.file.empty()) set.emplace_back(key, where);
  }
  if (set.empty()) return ConfigError(fmt::format("{} (default value): {}", file, error.what()));
  std::string message = set.front().second.Prefix() + error.what();
  if (set.size() > 1) {
    std::string places;
    for (const auto& [key, where] : set) {
      places += (places.empty() ? "" : ", ") + key +
                (where.line > 0 ? fmt::format(" at {}:{}", where.file, where.line) : " on the " + where.file);
    }
    message += " [set: " + places + "]";
  }
  return ConfigError(message);
}

}  // namespace mmrl::bench
