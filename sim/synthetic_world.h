// The synthetic world (world: synthetic): a discrete stand-in for the Box2D field, run through
// the very same explore, fit, plan, gate, evaluate and diagnostics path, so a broken gate or
// diagnostic cannot hide behind the simulator. Its per-step KL between behaviours is known in
// closed form (SyntheticKl), so the identifiability ceiling is checked against it too. The rules
// are in sim_config.h (SyntheticConfig).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/agent.h"
#include "sim/sim_config.h"

namespace mmrl::sim {

struct TrialResult;
struct TrialOptions;

/// Throws ParameterError naming the key when the synthetic world cannot run these settings
/// (fewer than 3 sectors, fewer actions than sectors + 1, a behaviour other than stop, left, right,
/// fast-left and fast-right, or a fast one with fewer than 5 sectors).
void ValidateSynthetic(const TrialSpec& spec);

/// One episode in the synthetic world: the contract of RunTrial (sim/trial.h). Registered as "synthetic" (sim/world.h).
TrialResult RunSyntheticTrial(const TrialSpec& spec, core::Agent& agent, std::uint64_t seed,
                              const TrialOptions& options);

/// The opponent's sector step under behaviour `name`: its probabilities of moving -2, -1, 0, +1,
/// +2 sectors (counter-clockwise positive) per control step.
std::vector<double> SyntheticMoveLaw(const SyntheticConfig& config, const std::string& name);

/// KL(P_i || P_j) per step between the move laws of behaviours `i` and `j`, nats: the same in
/// every state and for every action (a catch only renames the sector it lands in as the terminal
/// cell, which leaves a KL unchanged). Needs at least 3 sectors (with 2, -1 and +1 coincide), 5
/// with a fast behaviour.
double SyntheticKl(const SyntheticConfig& config, const std::string& i, const std::string& j);

}  // namespace mmrl::sim
