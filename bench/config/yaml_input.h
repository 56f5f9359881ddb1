// Every YAML file mmrl reads (configs, sweep files, an MDP folder's meta.json) goes through here
// first, so a hostile or careless file is refused before it costs anything: a size cap on the
// text, exactly one document, only the tags plain YAML gives values, and a cap on the nodes the
// document holds once aliases are expanded (an alias bomb is a few lines that expand to billions).
// Internal to bench/config: the only user of yaml-cpp.
#pragma once

#include <cstddef>
#include <string>

#include <yaml-cpp/yaml.h>

#include "bench/config/config_error.h"

namespace mmrl::bench {

/// The largest YAML file read (configs are a few kB).
inline constexpr std::size_t kMaxYamlBytes = 1 << 20;
/// The most nodes a document may expand to, and how deep it may nest.
inline constexpr long kMaxYamlNodes = 100000;
inline constexpr int kMaxYamlDepth = 64;

/// Parses `text` (called `file` in messages) as one YAML document; ConfigError naming file, line
/// and what was expected otherwise. An empty text is a Null node.
YAML::Node LoadYaml(const std::string& text, const std::string& file);

}  // namespace mmrl::bench
