// Baseline policies by name, for `mmrl trials --policy NAME`.
#pragma once

#include <memory>
#include <string>

#include "core/agent.h"
#include "sim/sim_config.h"

namespace mmrl::bench {

/// "random" or "chaser"; ConfigError naming --policy for anything else.
std::unique_ptr<core::Agent> MakeBaselineAgent(const std::string& policy, const sim::TrialSpec& spec);

}  // namespace mmrl::bench
