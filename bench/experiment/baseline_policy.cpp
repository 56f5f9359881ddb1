#include "bench/experiment/baseline_policy.h"

#include <fmt/format.h>

#include "bench/config/config_error.h"
#include "core/baseline_agents.h"

namespace mmrl::bench {

std::unique_ptr<core::Agent> MakeBaselineAgent(const std::string& policy, const sim::TrialSpec& spec) {
  if (policy == "random") return std::make_unique<core::RandomAgent>(spec.Actions().Size());
  if (policy == "chaser") return std::make_unique<core::ChaserAgent>(spec.Actions());
  throw ConfigError(fmt::format("--policy: unknown policy '{}', expected random or chaser", policy));
}

}  // namespace mmrl::bench
