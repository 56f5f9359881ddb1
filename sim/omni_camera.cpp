#include "sim/omni_camera.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace mmrl::sim {

OmniCamera::OmniCamera(const CameraConfig& config)
    : config_(config), layout_(config.Layout()), sectors_((layout_.Validate(), layout_.sectors)) {
  for (const double e : config_.ring_edges) {
    // r = d / (d + s) is below e exactly when d < D. A relative change delta in d moves r by
    // delta (1 - e) relatively, so delta (1 - e) = 1e-9 keeps every test a million times wider
    // than the roundings of hypot, the division and dx^2 + dy^2 (each below 1e-15).
    // Edges within 1e-6 of 1 (r hardly moves with d there) always take the exact radius, as do
    // edge distances and mirror scales so extreme that D^2 would round in subnormal steps or
    // overflow, or d + s could overflow in the exact rule (2^+-450: far outside any field).
    const double D = e * config_.mirror_scale / (1.0 - e);
    const double delta = 1e-9 / (1.0 - e);
    const bool usable = e > 0.0 && e <= 1.0 - 1e-6 && std::isfinite(D) && D >= 0x1p-450 && D <= 0x1p450 &&
                        config_.mirror_scale <= 0x1p450;
    sure_inside_.push_back(usable ? D * D * (1.0 - 2.0 * delta) : -1.0);  // -1 / +inf: always exact
    sure_outside_.push_back(usable ? D * D * (1.0 + 2.0 * delta) : INFINITY);
  }
}

int OmniCamera::RingOfRadius(double image_radius) const {
  for (int i = 0; i < static_cast<int>(config_.ring_edges.size()); ++i) {
    if (image_radius < config_.ring_edges[i]) return i;
  }
  return -1;
}

double OmniCamera::ImageRadius(const ImagePoint& p) const {
  const double d = std::hypot(p.offset_x, p.offset_y);
  return d / (d + config_.mirror_scale);
}

core::Direction OmniCamera::Toward(const Viewpoint& at, double x, double y) {
  const double dx = x - at.x;
  const double dy = y - at.y;
  const double c = at.cos_theta, s = at.sin_theta;
  return {c * dx + s * dy, -s * dx + c * dy};
}

ImagePoint OmniCamera::See(const Viewpoint& at, double x, double y) const {
  const double dx = x - at.x;
  const double dy = y - at.y;
  ImagePoint p;
  p.direction = Toward(at, x, y);
  p.offset_x = dx;
  p.offset_y = dy;
  const double local_x = p.direction.x, local_y = p.direction.y;
  // The first edge with r < e, as RingOfRadius(ImageRadius(p)) finds it: edges surely passed or
  // surely not are read off the squared distance; the first one too close to call (or a
  // non-finite distance) hands the whole decision to the exact radius.
  const double q = dx * dx + dy * dy;
  const int edges = static_cast<int>(sure_inside_.size());
  int ring = -1;
  for (int i = 0; i < edges; ++i) {
    if (q < sure_inside_[static_cast<std::size_t>(i)]) {
      ring = i;
      break;
    }
    if (!(q > sure_outside_[static_cast<std::size_t>(i)])) {
      ring = RingOfRadius(ImageRadius(p));
      break;
    }
  }
  if (ring < 0) {
    p.cell = layout_.NotSeen();
    return p;
  }
  p.cell = layout_.Cell(sectors_.Of(local_x, local_y), ring);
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

namespace mmrl::sim {
namespace {

// atan2(y, x) within about 1e-5 rad (a minimax polynomial in min / max on [0, 1], then the
// octant): it only names the candidate sector, which the edge test then confirms or refuses.
double ApproxAtan2(double y, double x) {
  const double ax = std::abs(x), ay = std::abs(y);
  const double hi = std::max(ax, ay), lo = std::min(ax, ay);
  if (!(hi > 0.0)) return 0.0;
  const double a = lo / hi, s = a * a;
  double r = ((-0.0464964749 * s + 0.15931422) * s - 0.327622764) * s * a + a;
  if (ay > ax) r = 0.5 * std::numbers::pi - r;
  if (x < 0.0) r = std::numbers::pi - r;
  return y < 0.0 ? -r : r;
}

constexpr double kEdgeMargin = 1e-9;  // rad: far above the rounding of atan2 and of BearingSector

}  // namespace

SectorFinder::SectorFinder(int sectors)
    : sectors_(sectors), width_(2.0 * std::numbers::pi / sectors), inverse_width_(sectors / (2.0 * std::numbers::pi)) {
  const double width = width_;
  for (int k = 0; k <= sectors; ++k) {  // edge k at (k - 1/2) width: sector k spans [(k - 1/2) w, (k + 1/2) w)
    edge_x_.push_back(std::cos((k - 0.5) * width));
    edge_y_.push_back(std::sin((k - 0.5) * width));
  }
}

int SectorFinder::Of(double x, double y) const {
  // The candidate: BearingSector's formula with a multiplication for its division (a candidate
  // only, so its rounding does not matter), kept in range.
  double a = ApproxAtan2(y, x) + 0.5 * width_;
  if (a < 0.0) a += 2.0 * std::numbers::pi;
  if (!(a >= 0.0 && a < 8.0)) return BearingSector(std::atan2(y, x), sectors_);  // not finite: as before
  int k = static_cast<int>(a * inverse_width_);
  if (k >= sectors_) k = 0;
  const double k0x = edge_x_[static_cast<std::size_t>(k)], k0y = edge_y_[static_cast<std::size_t>(k)];
  const double k1x = edge_x_[static_cast<std::size_t>(k) + 1], k1y = edge_y_[static_cast<std::size_t>(k) + 1];
  // cross(e, v) = |v| sin(angle from e to v); |v| <= |x| + |y|. Inside the wedge (narrower than
  // pi for 3 or more sectors, a half-plane for 2) by the margin from both edges: sector k. With
  // one sector the two edges coincide behind the robot and the test never passes: atan2 decides.
  const double margin = kEdgeMargin * (std::abs(x) + std::abs(y));
  if (k0x * y - k0y * x > margin && x * k1y - y * k1x > margin) return k;
  return BearingSector(std::atan2(y, x), sectors_);
}

}  // namespace mmrl::sim
