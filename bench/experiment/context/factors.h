// The context factors' functions, one pair per factor, each defined in its own file beside this
// one and registered by one row in bench/experiment/context_factors.cpp.
#pragma once

#include "bench/experiment/context_factor.h"

namespace mmrl::bench::context {

/// heading.cpp: the landmark's bearing sector at the decision's start (the heading in the state).
int HeadingLevels(const ContextDesign& design);
int HeadingValue(const DecisionView& decision, const ContextDesign& design);

/// heading_change.cpp: the landmark's bearing sector at the decision's end (after `heading`: h -> h');
/// its levels are the heading's (HeadingLevels).
int HeadingChangeValue(const DecisionView& decision, const ContextDesign& design);

/// previous.cpp: the previous decision's action (0 at the episode's first, else action + 1).
int PreviousActionLevels(const ContextDesign& design);
int PreviousActionValue(const DecisionView& decision, const ContextDesign& design);
/// previous.cpp: the opponent's cell at the previous decision's start (0 at the first, else cell + 1):
/// with the current cell, a second-order law of the opponent's cell.
int PreviousCellLevels(const ContextDesign& design);
int PreviousCellValue(const DecisionView& decision, const ContextDesign& design);

/// hold_age.cpp: the age of the exploration's hold, the decisions in a row before this one with its
/// action (0: the action just changed), 7 meaning 7 or more: the robot's speed after a new command.
int HoldAgeLevels(const ContextDesign& design);
int HoldAgeValue(const DecisionView& decision, const ContextDesign& design);

/// ball_move.cpp: the ball's move across the decision, from its start cell to its end cell: the
/// signs of its sector's and its ring's change (3 x 3), or 0 when it is not seen (or caught) at
/// either end. What the robot's own motion does to the image, read from the other object.
int BallMoveLevels(const ContextDesign& design);
int BallMoveValue(const DecisionView& decision, const ContextDesign& design);

/// opponent_motion.cpp, a reference (truth): the sign of the opponent's world-x displacement on
/// the decision's first control step (Observation::opponent_motion): 0 towards -x, 1 still, 2 +x.
int OpponentMotionLevels(const ContextDesign& design);
int OpponentMotionValue(const DecisionView& decision, const ContextDesign& design);

}  // namespace mmrl::bench::context
