// The reference rung of the ladder: the opponent's true motion on the field (the sign of its
// world-x displacement, core::Observation::opponent_motion), which a stopped, a pinned and a
// moving opponent differ in by construction. No camera gives it and no learner may use it: its
// ceiling says how much of the gap to a perfect filter is the sensing's and how much the
// behaviours' own (a pinned "left" moves as a "stop" does).
#include "bench/experiment/context/factors.h"

namespace mmrl::bench::context {

int OpponentMotionLevels(const ContextDesign&) { return 3; }

int OpponentMotionValue(const DecisionView& decision, const ContextDesign&) {
  return decision.from.opponent_motion + 1;
}

}  // namespace mmrl::bench::context
