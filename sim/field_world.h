// The paper's world: a Box2D field with the robot, the ball and the opponent, seen through the
// omni-directional camera (sim/omni_camera.h). Registered as "field" (sim/world.h).
#pragma once

#include <cstdint>

#include "core/agent.h"
#include "sim/sim_config.h"

namespace mmrl::sim {

struct TrialResult;
struct TrialOptions;

/// One episode on the field: the contract of RunTrial (sim/trial.h).
TrialResult RunFieldTrial(const TrialSpec& spec, core::Agent& agent, std::uint64_t seed, const TrialOptions& options);

}  // namespace mmrl::sim
