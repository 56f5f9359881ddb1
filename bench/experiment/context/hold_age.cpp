// The age of the hold as context: how many decisions in a row before this one had its action.
// Exploration holds each random action explore.hold_steps (8) control steps and the robot's speed
// follows a command with a time constant of about 15 steps, so the robot's own motion, which moves
// the opponent in the image, depends on how long the action has been held. Ages of 7 or more are
// one value (with the paper's hold of 8 steps, a hold's last step is age 7).
#include <algorithm>

#include "bench/experiment/context/factors.h"

namespace mmrl::bench::context {

namespace {
constexpr int kAges = 8;
}  // namespace

int HoldAgeLevels(const ContextDesign&) { return kAges; }

int HoldAgeValue(const DecisionView& decision, const ContextDesign&) {
  return std::clamp(decision.hold_age, 0, kAges - 1);
}

}  // namespace mmrl::bench::context
