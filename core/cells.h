// The discrete state space of section 3.1: each object (ball, opponent) is one cell of the
// omni-directional image, sectors x rings, plus "not seen" and one absorbing terminal cell
// (ball: caught; opponent: collided). A state is the pair (ball cell, opponent cell); with context
// factors (core/context.h: the heading sector when camera.heading_sectors > 1) it is the triple
// (ball cell, context value, opponent cell). Without factors it is the paper's state space, index
// for index.
#pragma once

#include <utility>
#include <vector>

#include "core/context.h"

namespace mmrl::core {

/// Layout of one object's cells: seen cells first, then "not seen", then the terminal cell; and
/// the opponent model's context factors, which the planner's state carries between the two.
struct CellLayout {
  int sectors = 8;  ///< bearing sectors around the robot, >= 1
  int rings = 3;    ///< image-radius rings, >= 1

  CellLayout() = default;
  /// `context`: the opponent model's state factors in order (none: the paper's state).
  CellLayout(int sectors_, int rings_, std::vector<StateFactor> context = {})
      : sectors(sectors_), rings(rings_), context_(std::move(context)) {
    for (const StateFactor& f : context_) levels_ *= f.levels;
  }

  /// Number of cells where the object is seen.
  int Seen() const { return sectors * rings; }
  /// Index of "not seen" (beyond the mirror's visible radius).
  int NotSeen() const { return Seen(); }
  /// Index of the absorbing terminal cell (ball caught / opponent collided).
  int Terminal() const { return Seen() + 1; }
  /// Total number of cells.
  int Count() const { return Seen() + 2; }
  /// Cell of sector `sector` (0 = straight ahead, counter-clockwise) and ring `ring` (0 = nearest).
  int Cell(int sector, int ring) const { return ring * sectors + sector; }

  /// Sector of the mirror image (the reflection across the heading, bearing b -> -b): sector 0
  /// is centred ahead, so k -> (sectors - k) mod sectors, for odd and even counts alike. Exact
  /// except on a sector edge, where the half-open intervals [edge, next edge) point one way.
  int MirrorSector(int sector) const { return (sectors - sector) % sectors; }
  /// Cell of the mirror image: seen cells keep their ring and mirror their sector; "not seen"
  /// and the terminal cell map to themselves.
  int MirrorCell(int cell) const {
    if (cell >= Seen()) return cell;
    return Cell(MirrorSector(cell % sectors), cell / sectors);
  }

  /// The opponent model's context factors, in order (core/context.h).
  const std::vector<StateFactor>& ContextFactors() const { return context_; }
  /// Values of the context, the product of its factors' levels (1 without factors).
  int ContextLevels() const { return levels_; }
  /// The context value of an observation: the mixed-radix number of its factors' levels, the first
  /// factor the most significant (0 without factors; the heading sector with the heading alone).
  int ContextValue(const Observation& o) const;
  /// The level of factor `f` in context value `c`.
  int FactorLevel(int c, int f) const;
  /// The context value of the mirror image: every factor's level mirrored.
  int MirrorContext(int c) const;

  /// The opponent model's contexts: (context value, opponent cell) pairs, x = c * Count() + o.
  /// The opponent model is P(o' | x, a); without context factors, x = o.
  int Contexts() const { return levels_ * Count(); }
  int Context(int context_value, int opp_cell) const { return context_value * Count() + opp_cell; }
  /// States of the planner: ball cells x contexts, s = b * Contexts() + c * Count() + o.
  int States() const { return Count() * Contexts(); }
  int State(int ball_cell, int context_value, int opp_cell) const {
    return ball_cell * Contexts() + Context(context_value, opp_cell);
  }
  /// True when the ball is caught or the opponent touched in state s.
  bool IsTerminalState(int s) const { return s / Contexts() == Terminal() || s % Count() == Terminal(); }

  /// Throws std::invalid_argument unless sectors and rings are >= 1 and every context factor is
  /// registered with >= 2 levels.
  void Validate() const;

 private:
  std::vector<StateFactor> context_;
  int levels_ = 1;
};

/// Joint state index s = b * opponent_cells + o (row-major, as the benchmark MDP format of gen_mdp.py).
inline int JointState(int ball_cell, int opp_cell, int opponent_cells) { return ball_cell * opponent_cells + opp_cell; }

/// State of the mirror image: both objects' cells and the context mirrored (see
/// CellLayout::MirrorCell and MirrorContext).
inline int MirrorJointState(const CellLayout& cells, int s) {
  const int n = cells.Count(), x = s % cells.Contexts();
  return cells.State(cells.MirrorCell(s / cells.Contexts()), cells.MirrorContext(x / n), cells.MirrorCell(x % n));
}

}  // namespace mmrl::core
