// Shared scenario builders for tests: worlds with bodies placed by hand.
#pragma once

#include "sim/sim_config.h"
#include "sim/soccer_world.h"

namespace mmrl::test {

/// Default spec (the paper's field) with the given control settings.
sim::TrialSpec DefaultSpec();

/// A spawn with the robot at (x, y) heading `theta`, ball and opponent far away in corners.
sim::Spawn RobotAlone(double x, double y, double theta);

/// Steps `world` for `seconds` with `command`, the opponent driven at `opp_velocity`.
void Drive(sim::SoccerWorld& world, const sim::TrialSpec& spec, core::WheelCommand command, double seconds,
           sim::Vec2 opp_velocity = {});

}  // namespace mmrl::test
