// The discrete state space of section 3.1: each object (ball, opponent) is one cell of the
// omni-directional image, sectors x rings, plus "not seen" and one absorbing terminal cell
// (ball: caught; opponent: collided). A state is the pair (ball cell, opponent cell).
#pragma once

#include <stdexcept>
#include <string>

namespace mmrl::core {

/// Layout of one object's cells: seen cells first, then "not seen", then the terminal cell.
struct CellLayout {
  int sectors = 8;  ///< bearing sectors around the robot, >= 1
  int rings = 3;    ///< image-radius rings, >= 1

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

  /// Throws std::invalid_argument unless sectors and rings are >= 1.
  void Validate() const {
    if (sectors < 1 || rings < 1) {
      throw std::invalid_argument("CellLayout: sectors and rings must be >= 1, got " +
                                  std::to_string(sectors) + " x " + std::to_string(rings));
    }
  }
};

/// Joint state index s = b * opponent_cells + o (row-major, as the benchmark MDP format of gen_mdp.py).
inline int JointState(int ball_cell, int opp_cell, int opponent_cells) {
  return ball_cell * opponent_cells + opp_cell;
}

/// Joint state of the mirror image: both objects' cells mirrored (see CellLayout::MirrorCell).
inline int MirrorJointState(const CellLayout& cells, int s) {
  const int n = cells.Count();
  return JointState(cells.MirrorCell(s / n), cells.MirrorCell(s % n), n);
}

}  // namespace mmrl::core
