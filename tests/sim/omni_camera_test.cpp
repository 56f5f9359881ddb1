#include "sim/omni_camera.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <utility>
#include <vector>

namespace mmrl::sim {
namespace {

constexpr double kPi = std::numbers::pi;

// Default camera: 8 sectors of 45 degrees, r = d / (d + 0.5), ring edges 0.4, 0.6, 0.75, 0.9,
// i.e. distance edges 0.333, 0.75, 1.5 and 4.5 m.
TEST(OmniCamera, KnownPositionsMapToSectorAndRing) {
  const OmniCamera cam(CameraConfig{});
  const auto& L = cam.Layout();
  EXPECT_EQ(cam.See(0, 0, 0, 0.2, 0.0).cell, L.Cell(0, 0));   // ahead, 0.2 m
  EXPECT_EQ(cam.See(0, 0, 0, 0.0, 0.5).cell, L.Cell(2, 1));   // left (90 deg), 0.5 m
  EXPECT_EQ(cam.See(0, 0, 0, -1.0, 0.0).cell, L.Cell(4, 2));  // behind, 1 m
  EXPECT_EQ(cam.See(0, 0, 0, 0.0, -2.0).cell, L.Cell(6, 3));  // right (-90 deg), 2 m
  EXPECT_EQ(cam.See(0, 0, 0, 0.7, 0.7).cell, L.Cell(1, 2));   // 45 deg, 0.99 m
  EXPECT_EQ(cam.See(0, 0, 0, 5.0, 0.0).cell, L.NotSeen());    // beyond 4.5 m
}

TEST(OmniCamera, BearingIsEgocentric) {
  const OmniCamera cam(CameraConfig{});
  // Robot at (1, 1) facing +y: a point further along +y is straight ahead.
  const ImagePoint p = cam.See(1.0, 1.0, 0.5 * kPi, 1.0, 2.0);
  EXPECT_NEAR(p.Bearing(), 0.0, 1e-12);
  EXPECT_EQ(p.cell, cam.Layout().Cell(0, 2));
  // A point at +x is then to the right (negative bearing, sector 6).
  const ImagePoint q = cam.See(1.0, 1.0, 0.5 * kPi, 2.0, 1.0);
  EXPECT_NEAR(q.Bearing(), -0.5 * kPi, 1e-12);
  EXPECT_EQ(q.cell, cam.Layout().Cell(6, 2));
}

TEST(OmniCamera, SectorBoundariesAreCentredOnTheHeading) {
  const OmniCamera cam(CameraConfig{});
  const double edge = kPi / 8;  // half a sector
  EXPECT_EQ(cam.See(0, 0, 0, std::cos(edge - 1e-6), std::sin(edge - 1e-6)).cell, cam.Layout().Cell(0, 2));
  EXPECT_EQ(cam.See(0, 0, 0, std::cos(edge + 1e-6), std::sin(edge + 1e-6)).cell, cam.Layout().Cell(1, 2));
  EXPECT_EQ(cam.See(0, 0, 0, std::cos(-edge - 1e-6), std::sin(-edge - 1e-6)).cell, cam.Layout().Cell(7, 2));
}

TEST(OmniCamera, MirrorCompressesDistance) {
  const OmniCamera cam(CameraConfig{});
  const double r1 = cam.ImageRadius(cam.See(0, 0, 0, 1.0, 0.0));
  const double r2 = cam.ImageRadius(cam.See(0, 0, 0, 2.0, 0.0));
  const double r3 = cam.ImageRadius(cam.See(0, 0, 0, 3.0, 0.0));
  EXPECT_NEAR(r1, 1.0 / 1.5, 1e-12);
  EXPECT_GT(r2 - r1, r3 - r2);  // equal steps in distance shrink in the image
}

TEST(CellLayout, IndexesSeenThenNotSeenThenTerminal) {
  const core::CellLayout L{8, 4};
  EXPECT_EQ(L.Seen(), 32);
  EXPECT_EQ(L.NotSeen(), 32);
  EXPECT_EQ(L.Terminal(), 33);
  EXPECT_EQ(L.Count(), 34);
  EXPECT_EQ(L.Cell(7, 3), 31);
  EXPECT_THROW((core::CellLayout{0, 3}.Validate()), std::invalid_argument);
}

}  // namespace
}  // namespace mmrl::sim

namespace mmrl::sim {
namespace {

// SectorFinder gives BearingSector(atan2(y, x)) exactly: on random directions at every scale, on
// directions at, just inside and just outside every sector edge (where the fast path must step
// aside), on the axes, at the branch cut behind the robot and at (0, 0). (Non-finite positions
// never reach the camera: a trial stops at the first non-finite step.)
TEST(SectorFinder, EqualsBearingSectorOfTheArcTangentEverywhere) {
  std::mt19937_64 rng(2026);
  std::uniform_real_distribution<double> angle(-kPi, kPi), scale_exp(-6.0, 3.0);
  for (const int sectors : {1, 2, 3, 4, 5, 8, 12, 16, 360}) {
    const SectorFinder finder(sectors);
    const auto check = [&](double x, double y) {
      ASSERT_EQ(finder.Of(x, y), BearingSector(std::atan2(y, x), sectors))
          << sectors << " sectors, x " << x << " y " << y;
    };
    for (int i = 0; i < 20000; ++i) {
      const double a = angle(rng), r = std::pow(10.0, scale_exp(rng));
      check(r * std::cos(a), r * std::sin(a));
    }
    const double width = 2.0 * kPi / sectors;
    for (int k = 0; k <= sectors; ++k) {
      for (const double off : {0.0, 1e-15, -1e-15, 1e-12, -1e-12, 1e-9, -1e-9, 2e-9, -2e-9, 1e-6, -1e-6}) {
        const double a = (k - 0.5) * width + off;
        check(std::cos(a), std::sin(a));
        check(3.7 * std::cos(a), 3.7 * std::sin(a));
      }
    }
    for (const auto& [x, y] : std::vector<std::pair<double, double>>{{1, 0},
                                                                     {0, 1},
                                                                     {-1, 0},
                                                                     {0, -1},
                                                                     {-1, 1e-300},
                                                                     {-1, -1e-300},
                                                                     {-1, -0.0},
                                                                     {0, 0},
                                                                     {-0.0, 0.0},
                                                                     {-0.0, -0.0},
                                                                     {0.0, -0.0},
                                                                     {1e-300, 1e-300}}) {
      check(x, y);
    }
  }
}

}  // namespace
}  // namespace mmrl::sim

namespace mmrl::sim {
namespace {

// The ring See() reads off the squared distance is the ring of the exact image radius
// (the first edge e with hypot(dx, dy) / (hypot + s) < e, computed here from the inputs): on random
// distances at every scale, at each edge's distance, within 1e-15 to 1e-6 of it and right at the
// fast path's thresholds on both sides, with unsorted edges, an edge within 1e-6 of 1 (always
// exact), mirror scales far from the default and extreme ones (the fast path must step aside).
TEST(OmniCamera, RingFromTheSquaredDistanceIsTheRingOfTheExactRadius) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> angle(-kPi, kPi), scale_exp(-4.0, 2.5);
  for (const auto& [edges, scale] : std::vector<std::pair<std::vector<double>, double>>{
           {{0.4, 0.6, 0.75, 0.9}, 0.5},
           {{0.1, 0.5, 0.9999995}, 3.0},
           {{0.3, 0.4, 0.5, 0.6, 0.7, 0.75, 0.8, 0.9}, 0.05},
           {{0.75, 0.4, 0.9, 0.6}, 0.5},  // unsorted: still the first edge passed, in order
           {{0.4, 0.6, 0.75, 0.9}, 1e-160},
           {{0.5}, 0x1p512},
           {{1e-200, 0.5}, 1e308}}) {
    CameraConfig config;
    config.ring_edges = edges;
    config.mirror_scale = scale;
    const OmniCamera cam(config);
    const auto& L = cam.Layout();
    const auto check = [&](double d, double a) {
      const double x = d * std::cos(a), y = d * std::sin(a);
      const ImagePoint p = cam.See(0.0, 0.0, 0.0, x, y);
      ASSERT_EQ(p.offset_x, x);
      ASSERT_EQ(p.offset_y, y);
      const double h = std::hypot(x, y), r = h / (h + scale);
      int ring = -1;
      for (std::size_t i = 0; i < edges.size(); ++i) {
        if (r < edges[i]) {
          ring = static_cast<int>(i);
          break;
        }
      }
      if (ring < 0) {
        ASSERT_EQ(p.cell, L.NotSeen()) << "scale " << scale << " d " << d;
      } else {
        ASSERT_NE(p.cell, L.NotSeen()) << "scale " << scale << " d " << d;
        ASSERT_EQ(p.cell / L.sectors, ring)
            << "scale " << scale << " d " << d << " r " << r;  // ring * sectors + sector
      }
    };
    for (int i = 0; i < 20000 && !HasFatalFailure(); ++i) check(scale * std::pow(10.0, scale_exp(rng)), angle(rng));
    for (const double e : edges) {
      const double D = e * scale / (1.0 - e), t = 1e-9 / (1.0 - e);
      for (const double rel : {0.0, 1e-15, -1e-15, 1e-12, -1e-12, 1e-9, -1e-9, 3e-9, -3e-9, 1e-6, -1e-6, t * 0.999,
                               -t * 0.999, t * 1.001, -t * 1.001}) {
        for (const double a : {0.0, 0.3, 1.0, 2.5}) {
          check(D * (1.0 + rel), a);
          if (HasFatalFailure()) return;
        }
      }
    }
  }
  // Non-finite positions are never seen (a trial stops before they reach the camera; here the
  // fast path must just not call them inside a ring).
  const OmniCamera cam(CameraConfig{});
  EXPECT_EQ(cam.See(0, 0, 0, INFINITY, 0.0).cell, cam.Layout().NotSeen());
}

}  // namespace
}  // namespace mmrl::sim
