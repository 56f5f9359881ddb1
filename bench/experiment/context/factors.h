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

}  // namespace mmrl::bench::context
