// Reads an ExperimentConfig from a YAML file plus "key=value" overrides, checking everything
// before any work starts: syntax, unknown keys, types and ranges all become ConfigErrors that
// name file, line, column and key.
#pragma once

#include <string>
#include <vector>

#include "bench/config/config_schema.h"
#include "bench/experiment/experiment_config.h"

namespace mmrl::bench {

/// The schema binding every dotted key to a field of `config`.
ConfigSchema MakeSchema(ExperimentConfig& config);

/// Parses YAML text (`file` names it in errors), applies overrides, validates.
ExperimentConfig ParseExperimentConfig(const std::string& yaml_text, const std::string& file,
                                       const std::vector<std::string>& overrides = {});

/// Loads and validates the config file at `path`.
ExperimentConfig LoadExperimentConfig(const std::string& path, const std::vector<std::string>& overrides = {});

}  // namespace mmrl::bench
