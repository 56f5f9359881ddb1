// Fuzz target: the YAML config loader with overrides. The input is a config's text; lines after
// a line "#overrides" are key=value overrides. Beyond "no crash": every failure is a ConfigError
// (a message for the user, never another exception), and a config that loads dumps (CanonicalDump)
// and reloads to the same dump.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "bench/config/config_error.h"
#include "bench/experiment/experiment_config.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  std::string yaml = input;
  std::vector<std::string> overrides;
  if (const std::size_t at = input.find("\n#overrides\n"); at != std::string::npos) {
    yaml = input.substr(0, at + 1);
    std::istringstream rest(input.substr(at + 12));
    for (std::string line; std::getline(rest, line);) {
      if (!line.empty()) overrides.push_back(line);
    }
  }
  mmrl::bench::ExperimentConfig config;
  try {
    config = mmrl::bench::ParseExperimentConfig(yaml, "fuzz.yaml", overrides);
  } catch (const mmrl::bench::ConfigError&) {
    return 0;  // refused with a message: what bad input should get
  }
  const std::string dump = mmrl::bench::CanonicalDump(config);
  std::string again;
  try {
    again = mmrl::bench::CanonicalDump(mmrl::bench::ParseExperimentConfig(dump, "dump.yaml"));
  } catch (const mmrl::bench::ConfigError& e) {
    std::fprintf(stderr, "a loaded config's dump does not load: %s\n%s", e.what(), dump.c_str());
    std::abort();
  }
  if (again != dump) {
    std::fprintf(stderr, "dump and reload differ:\n%s\n---\n%s", dump.c_str(), again.c_str());
    std::abort();
  }
  return 0;
}
