// The omni-directional camera (Fig. 3b, 4a): an object's centroid seen from the robot as an
// egocentric bearing and an image radius. A hyperbolic-style mirror compresses distance,
// r = d / (d + mirror_scale) in [0, 1); rings split r at ring_edges, and an object beyond the
// last edge is "not seen". Sector 0 is centred straight ahead; sectors go counter-clockwise.
#pragma once

#include <cmath>
#include <vector>

#include "core/agent.h"
#include "core/cells.h"
#include "sim/sim_config.h"

namespace mmrl::sim {

/// One object in the image.
struct ImagePoint {
  core::Direction direction;              ///< where it is, in the robot's frame
  double offset_x = 0.0, offset_y = 0.0;  ///< where it is from the robot, in the field's frame (m)
  int cell = 0;                           ///< CellLayout cell, or NotSeen()
  /// rad in [-pi, pi], counter-clockwise from the heading.
  double Bearing() const { return direction.Radians(); }
};

/// Sector of `bearing` (rad, counter-clockwise from the heading) among `sectors` equal sectors,
/// sector 0 centred on the heading.
int BearingSector(double bearing, int sectors);

/// BearingSector(atan2(y, x), sectors), the same integer, mostly without the arc tangent: a cheap
/// approximate angle names a sector, and two cross products with that sector's edges confirm
/// that (x, y) lies inside it by more than 1e-9 rad (a million times any rounding of atan2 or of
/// BearingSector's arithmetic); only a direction that close to an edge (or (0, 0), or not finite)
/// takes the arc tangent and BearingSector itself.
class SectorFinder {
 public:
  /// `sectors` >= 1.
  explicit SectorFinder(int sectors);
  int Of(double x, double y) const;
  int Sectors() const { return sectors_; }

 private:
  int sectors_;
  double width_, inverse_width_;
  std::vector<double> edge_x_, edge_y_;  // sectors + 1 unit vectors: sector k lies between edges k and k + 1
};

/// Where the camera stands: the robot's position and the cosine and sine of its heading, taken
/// once for every object seen in one image.
struct Viewpoint {
  Viewpoint(double rx, double ry, double theta)
      : x(rx), y(ry), cos_theta(std::cos(theta)), sin_theta(std::sin(theta)) {}
  double x, y, cos_theta, sin_theta;
};

/// Maps field positions to image points and cells.
class OmniCamera {
 public:
  explicit OmniCamera(const CameraConfig& config);
  /// Image point of an object at (x, y) for a robot at (rx, ry) with heading `theta` (rad).
  ImagePoint See(double rx, double ry, double theta, double x, double y) const {
    return See(Viewpoint(rx, ry, theta), x, y);
  }
  /// The same, from a viewpoint shared by the objects of one image (the same numbers).
  ImagePoint See(const Viewpoint& at, double x, double y) const;
  /// Only the direction See(at, x, y) gives (no ring, no cell): for a landmark whose bearing is
  /// all that is used.
  static core::Direction Toward(const Viewpoint& at, double x, double y);
  /// The mirror image radius r = d / (d + mirror_scale) in [0, 1) of a point See() gave, d its
  /// distance (std::hypot). See() itself reads the ring from the squared distance where that is
  /// clear by a wide margin, and from this r otherwise: the same ring either way.
  double ImageRadius(const ImagePoint& p) const;
  /// The cell layout (sectors x rings).
  const core::CellLayout& Layout() const { return layout_; }

 private:
  int RingOfRadius(double image_radius) const;  // -1: beyond the last edge

  CameraConfig config_;
  core::CellLayout layout_;
  SectorFinder sectors_;
  // Per ring edge e: the squared distances below which r < e surely holds and above which r >= e
  // surely does (D^2 (1 -+ 2 delta), D = e s / (1 - e) the edge's distance, delta = 1e-9 / (1 - e)
  // for r's sensitivity to d near the edge); between them the exact radius decides (always, for
  // an edge within 1e-6 of 1).
  std::vector<double> sure_inside_, sure_outside_;
};

}  // namespace mmrl::sim
