// The discrete state space of section 3.1: each object (ball, opponent) is one cell of the
// omni-directional image, sectors x rings, plus "not seen" and one absorbing terminal cell
// (ball: caught; opponent: collided). A state is the pair (ball cell, opponent cell); with the
// heading factor on (camera.heading_sectors H > 1) it is the triple (ball cell, heading sector,
// opponent cell), the heading sector being the bearing sector of a fixed landmark (the far goal's
// centre) in the image. H = 1 is the paper's state space, index for index.
#pragma once

#include <stdexcept>
#include <string>

namespace mmrl::core {

/// Layout of one object's cells: seen cells first, then "not seen", then the terminal cell.
struct CellLayout {
  int sectors = 8;   ///< bearing sectors around the robot, >= 1
  int rings = 3;     ///< image-radius rings, >= 1
  int headings = 1;  ///< heading sectors (the landmark's bearing sector), >= 1; 1: no heading factor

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

  /// The opponent model's contexts: (heading sector, opponent cell) pairs, c = h * Count() + o.
  /// The opponent model is P(o' | c, a); with H = 1, c = o.
  int Contexts() const { return headings * Count(); }
  int Context(int heading, int opp_cell) const { return heading * Count() + opp_cell; }
  /// States of the planner: ball cells x contexts, s = b * Contexts() + h * Count() + o.
  int States() const { return Count() * Contexts(); }
  int State(int ball_cell, int heading, int opp_cell) const {
    return ball_cell * Contexts() + Context(heading, opp_cell);
  }
  /// True when the ball is caught or the opponent touched in state s.
  bool IsTerminalState(int s) const { return s / Contexts() == Terminal() || s % Count() == Terminal(); }
  /// Heading sector of the mirror image: a landmark on the field's centre line keeps it, so its
  /// bearing flips sign (the sector map of MirrorSector over `headings` sectors).
  int MirrorHeading(int h) const { return (headings - h) % headings; }

  /// Throws std::invalid_argument unless sectors, rings and headings are >= 1.
  void Validate() const {
    if (sectors < 1 || rings < 1 || headings < 1) {
      throw std::invalid_argument("CellLayout: sectors, rings and headings must be >= 1, got " +
                                  std::to_string(sectors) + " x " + std::to_string(rings) + " x " +
                                  std::to_string(headings));
    }
  }
};

/// Joint state index s = b * opponent_cells + o (row-major, as the benchmark MDP format of gen_mdp.py).
inline int JointState(int ball_cell, int opp_cell, int opponent_cells) { return ball_cell * opponent_cells + opp_cell; }

/// State of the mirror image: both objects' cells and the heading sector mirrored (see
/// CellLayout::MirrorCell and MirrorHeading).
inline int MirrorJointState(const CellLayout& cells, int s) {
  const int n = cells.Count(), c = s % cells.Contexts();
  return cells.State(cells.MirrorCell(s / cells.Contexts()), cells.MirrorHeading(c / n), cells.MirrorCell(c % n));
}

}  // namespace mmrl::core
