// The ball's move as context: the robot's own motion changes where everything sits in its image,
// so the ball's cell change says how the robot moved (turned: the sector; approached or backed
// off: the ring), which the opponent's cell change also carries. Coarse on purpose: the signs of
// the sector's change (the shorter way round) and the ring's, 3 x 3 values, and one more for a
// ball not seen (or caught) at the decision's start or end; the exact pair of cells would
// multiply the contexts by the cells squared.
#include "bench/experiment/context/factors.h"

namespace mmrl::bench::context {

namespace {

int Sign(int v) { return (v > 0) - (v < 0); }

}  // namespace

int BallMoveLevels(const ContextDesign&) { return 10; }

int BallMoveValue(const DecisionView& decision, const ContextDesign& design) {
  const int seen = design.sectors * ((design.cells - 2) / design.sectors);  // sectors x rings
  const int b0 = decision.from.ball_cell, b1 = decision.to.ball_cell;
  if (b0 >= seen || b1 >= seen) return 0;
  const int n = design.sectors;
  int turn = ((b1 % n - b0 % n) % n + n) % n;  // sectors counter-clockwise, in [0, n)
  if (2 * turn > n) turn -= n;                 // the shorter way round (half-way counts as counter-clockwise)
  return 1 + 3 * (Sign(turn) + 1) + (Sign(b1 / n - b0 / n) + 1);
}

}  // namespace mmrl::bench::context
