// The worlds a trial runs in. Each world is one file (its Run function: spec, agent, seed ->
// TrialResult, the contract of RunTrial in sim/trial.h) and one row of the table in
// sim/world_registry.cpp; the config's `world` key names the row. The Box2D field ("field") and
// the discrete positive control ("synthetic") are the two registered today; docs/extending.md
// says how to add one.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "core/agent.h"

namespace mmrl::sim {

struct TrialSpec;
struct TrialResult;
struct TrialOptions;

/// One registered world.
struct WorldRow {
  const char* name;  ///< the `world` key's value
  const char* doc;   ///< one line for `mmrl keys` and docs
  /// One episode of `agent` (reset at its start) in a fresh world.
  TrialResult (*run)(const TrialSpec& spec, core::Agent& agent, std::uint64_t seed, const TrialOptions& options);
  /// Throws ParameterError naming the key when the world cannot run `spec` (nullptr: any spec
  /// TrialSpec::Validate accepts).
  void (*validate)(const TrialSpec& spec);
};

/// The world registered as `name`, or nullptr.
const WorldRow* FindWorld(const std::string& name);
/// Whether `name` is a registered world.
bool IsKnownWorld(const std::string& name);
/// The registered worlds' names, "field, synthetic".
std::string KnownWorldNames();
/// The help of the `world` key: every registered world with its one line.
const char* WorldDoc();
/// (name, doc) of every registered world, in table order.
std::vector<std::pair<std::string, std::string>> RegisteredWorlds();

}  // namespace mmrl::sim
