#include "sim/omni_camera.h"

#include <cmath>
#include <numbers>

namespace mmrl::sim {

OmniCamera::OmniCamera(const CameraConfig& config) : config_(config), layout_(config.Layout()) {
  layout_.Validate();
}

Viewpoint::Viewpoint(double rx, double ry, double theta) : x(rx), y(ry), cos_theta(std::cos(theta)), sin_theta(std::sin(theta)) {}

ImagePoint OmniCamera::See(const Viewpoint& at, double x, double y) const {
  const double dx = x - at.x;
  const double dy = y - at.y;
  const double c = at.cos_theta, s = at.sin_theta;
  const double local_x = c * dx + s * dy;
  const double local_y = -s * dx + c * dy;
  ImagePoint p;
  p.bearing = std::atan2(local_y, local_x);
  const double d = std::hypot(dx, dy);
  p.image_radius = d / (d + config_.mirror_scale);

  int ring = -1;
  for (int i = 0; i < static_cast<int>(config_.ring_edges.size()); ++i) {
    if (p.image_radius < config_.ring_edges[i]) {
      ring = i;
      break;
    }
  }
  if (ring < 0) {
    p.cell = layout_.NotSeen();
    return p;
  }
  p.cell = layout_.Cell(BearingSector(p.bearing, layout_.sectors), ring);
  return p;
}

int BearingSector(double bearing, int sectors) {
  const double width = 2.0 * std::numbers::pi / sectors;
  double a = bearing + 0.5 * width;  // sector 0 is centred on the heading
  if (a < 0.0) a += 2.0 * std::numbers::pi;
  int sector = static_cast<int>(a / width);
  if (sector >= sectors) sector = 0;
  return sector;
}

}  // namespace mmrl::sim
