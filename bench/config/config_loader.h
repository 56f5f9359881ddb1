// Reads any settings struct with a Fields() list and a Validate() from a YAML file plus
// "key=value" overrides, checking everything before any work starts: syntax, unknown keys, types
// and ranges all become ConfigErrors that name file, line, column and key.
#pragma once

#include <string>
#include <vector>

#include "bench/config/config_error.h"
#include "bench/config/config_schema.h"
#include "common/params.h"

namespace mmrl::bench {

/// The text of the config file at `path`; ConfigError when it is missing, is not a regular file
/// (a directory, a device) or cannot be read.
std::string ReadConfigFile(const std::string& path);

/// Applies YAML text (called `file` in messages), then the key=value overrides, to `schema`.
void ApplyConfigText(ConfigSchema& schema, const std::string& yaml_text, const std::string& file,
                     const std::vector<std::string>& overrides);

/// The ConfigError for a failed validation: placed where the first of its parameters that the
/// file or command line set was written, else marked as a default value of `file`.
ConfigError ErrorAtKey(const ConfigSchema& schema, const ParameterError& error, const std::string& file);

/// Parses and validates a C from YAML text.
template <class C>
C ParseConfig(const std::string& yaml_text, const std::string& file, const std::vector<std::string>& overrides = {}) {
  C config;
  ConfigSchema schema = BuildSchema(config);
  ApplyConfigText(schema, yaml_text, file, overrides);
  try {
    config.Validate();
  } catch (const ParameterError& e) {
    throw ErrorAtKey(schema, e, file);
  }
  return config;
}

/// Loads and validates a C from the file at `path`.
template <class C>
C LoadConfig(const std::string& path, const std::vector<std::string>& overrides = {}) {
  return ParseConfig<C>(ReadConfigFile(path), path, overrides);
}

}  // namespace mmrl::bench
