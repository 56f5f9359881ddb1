// The omni-directional camera (Fig. 3b, 4a): an object's centroid seen from the robot as an
// egocentric bearing and an image radius. A hyperbolic-style mirror compresses distance,
// r = d / (d + mirror_scale) in [0, 1); rings split r at ring_edges, and an object beyond the
// last edge is "not seen". Sector 0 is centred straight ahead; sectors go counter-clockwise.
#pragma once

#include "core/cells.h"
#include "sim/sim_config.h"

namespace mmrl::sim {

/// One object in the image.
struct ImagePoint {
  double bearing = 0.0;       ///< rad in (-pi, pi], counter-clockwise from the heading
  double image_radius = 0.0;  ///< mirror image radius in [0, 1)
  int cell = 0;               ///< CellLayout cell, or NotSeen()
};

/// Sector of `bearing` (rad, counter-clockwise from the heading) among `sectors` equal sectors,
/// sector 0 centred on the heading.
int BearingSector(double bearing, int sectors);

/// Where the camera stands: the robot's position and the cosine and sine of its heading, taken
/// once for every object seen in one image.
struct Viewpoint {
  Viewpoint(double rx, double ry, double theta);
  double x, y, cos_theta, sin_theta;
};

/// Maps field positions to image points and cells.
class OmniCamera {
 public:
  explicit OmniCamera(const CameraConfig& config);
  /// Image point of an object at (x, y) for a robot at (rx, ry) with heading `theta` (rad).
  ImagePoint See(double rx, double ry, double theta, double x, double y) const { return See(Viewpoint(rx, ry, theta), x, y); }
  /// The same, from a viewpoint shared by the objects of one image (the same numbers).
  ImagePoint See(const Viewpoint& at, double x, double y) const;
  /// The cell layout (sectors x rings).
  const core::CellLayout& Layout() const { return layout_; }

 private:
  CameraConfig config_;
  core::CellLayout layout_;
};

}  // namespace mmrl::sim
