#include "tests/support/scenarios.h"

#include <cmath>

namespace mmrl::test {

sim::TrialSpec DefaultSpec() { return sim::TrialSpec{}; }

sim::Spawn RobotAlone(double x, double y, double theta) {
  sim::Spawn s;
  s.robot = {x, y, theta};
  s.ball = {0.2, 3.8};
  s.opponent = {2.7, 3.7};
  return s;
}

void Drive(sim::SoccerWorld& world, const sim::TrialSpec& spec, core::WheelCommand command, double seconds,
           sim::Vec2 opp_velocity) {
  const double dt = spec.episode.control_period / spec.episode.substeps;
  const int n = static_cast<int>(std::lround(seconds / dt));
  for (int i = 0; i < n; ++i) world.Step(command, opp_velocity, dt);
}

}  // namespace mmrl::test
