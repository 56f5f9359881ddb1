// The previous decision as context: its action (the robot's own motion lags its commands, with a
// speed time constant of about 15 control steps, so the current action alone predicts the robot's
// motion poorly) and the opponent's cell at its start (a second-order law: where the opponent came
// from, which a moving opponent's direction shows). Both are 0 at an episode's first decision.
#include "bench/experiment/context/factors.h"

namespace mmrl::bench::context {

int PreviousActionLevels(const ContextDesign& design) { return design.actions + 1; }

int PreviousActionValue(const DecisionView& decision, const ContextDesign&) { return decision.previous_action + 1; }

int PreviousCellLevels(const ContextDesign& design) { return design.cells + 1; }

int PreviousCellValue(const DecisionView& decision, const ContextDesign&) { return decision.previous_cell + 1; }

}  // namespace mmrl::bench::context
