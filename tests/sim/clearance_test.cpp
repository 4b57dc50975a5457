// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#include "world/clearance.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "common/rng.hpp"

namespace vpf::sim {
namespace {

constexpr double kTol = 1e-6;
constexpr double kPiD = 3.141592653589793;

// ---- an independent brute-force reference ---------------------------------------------------

/// Distance to a segment by golden-section search of the (convex) squared distance.
double ref_segment(const Vec2d& p, const Vec2d& a, const Vec2d& b) {
  auto f = [&](double u) {
    return (p - (a + u * (b - a))).squaredNorm();
  };
  double lo = 0, hi = 1;
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  for (int k = 0; k < 200; ++k) {
    const double m1 = hi - g * (hi - lo);
    const double m2 = lo + g * (hi - lo);
    if (f(m1) < f(m2)) {
      hi = m2;
    } else {
      lo = m1;
    }
  }
  return std::sqrt(std::min({f(0.0), f(1.0), f(0.5 * (lo + hi))}));
}

/// Point-in-polygon by ray crossing parity (any simple polygon).
bool ref_inside(const Vec2d& p, const std::vector<Vec2d>& poly) {
  bool in = false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const Vec2d& a = poly[i];
    const Vec2d& b = poly[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) &&
        p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x()) {
      in = !in;
    }
  }
  return in;
}

double ref_polygon_sd(const Vec2d& p, const std::vector<Vec2d>& poly) {
  double d = 1e300;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    d = std::min(d, ref_segment(p, poly[i], poly[(i + 1) % poly.size()]));
  }
  return ref_inside(p, poly) ? -d : d;
}

std::vector<Vec2d> box_corners(const Vec2d& c, const Vec2d& h, double a) {
  std::vector<Vec2d> out;
  const Vec2d loc[4] = {{-h.x(), -h.y()}, {h.x(), -h.y()}, {h.x(), h.y()}, {-h.x(), h.y()}};
  for (const auto& q : loc) {
    out.push_back(c + Vec2d(std::cos(a) * q.x() - std::sin(a) * q.y(),
                            std::sin(a) * q.x() + std::cos(a) * q.y()));
  }
  return out;
}

/// A random convex CCW polygon: sorted random angles on a jittered circle.
std::vector<Vec2d> random_convex(Rng& r, const Vec2d& c) {
  for (;;) {
    const int n = 3 + static_cast<int>(r.bounded(6));
    std::vector<double> ang;
    for (int k = 0; k < n; ++k) {
      ang.push_back(r.uniform(0, 2 * kPiD));
    }
    std::sort(ang.begin(), ang.end());
    const double rad = r.uniform(0.2, 2.0);
    std::vector<Vec2d> pts;
    for (double a : ang) {
      pts.push_back(c + rad * Vec2d(std::cos(a), std::sin(a)));
    }
    // points on a circle in angular order are convex; reject slivers
    bool ok = true;
    for (int k = 0; k < n && ok; ++k) {
      const Vec2d e1 =
          pts[static_cast<std::size_t>((k + 1) % n)] - pts[static_cast<std::size_t>(k)];
      const Vec2d e2 =
          pts[static_cast<std::size_t>((k + 2) % n)] - pts[static_cast<std::size_t>((k + 1) % n)];
      ok = e1.norm() > 0.05 && e1.x() * e2.y() - e1.y() * e2.x() > 1e-4;
    }
    if (ok) {
      return pts;
    }
  }
}

Vec2d rand_point(Rng& r, double span) {
  return Vec2d(r.uniform(-span, span), r.uniform(-span, span));
}

TEST(ClearanceTest, DiscSegmentMatchesBruteForce) {
  Rng r(1, 0, Purpose::kEvents);
  for (int k = 0; k < 5000; ++k) {
    const Vec2d a = rand_point(r, 5), b = rand_point(r, 5), c = rand_point(r, 6);
    const double rad = r.uniform(0.05, 1.0);
    ASSERT_NEAR(disc_segment(c, rad, a, b), ref_segment(c, a, b) - rad, kTol) << k;
  }
}

TEST(ClearanceTest, DiscBoxMatchesBruteForceIncludingPenetration) {
  Rng r(2, 0, Purpose::kEvents);
  int inside = 0;
  for (int k = 0; k < 5000; ++k) {
    const Vec2d ctr = rand_point(r, 2);
    const Vec2d h(r.uniform(0.1, 2.0), r.uniform(0.1, 2.0));
    const double ang = r.uniform(-kPiD, kPiD);
    const Vec2d c = rand_point(r, 4);
    const double rad = r.uniform(0.05, 1.0);
    const double ref = ref_polygon_sd(c, box_corners(ctr, h, ang)) - rad;
    const double got = disc_box(c, rad, ctr, h, ang);
    ASSERT_NEAR(got, ref, kTol) << k;
    inside += ref < 0 ? 1 : 0;
  }
  EXPECT_GT(inside, 500);  // the overlap (penetration depth) path is exercised
}

TEST(ClearanceTest, DiscPolygonMatchesBruteForce) {
  Rng r(3, 0, Purpose::kEvents);
  int inside = 0;
  for (int k = 0; k < 5000; ++k) {
    const auto poly = random_convex(r, rand_point(r, 1));
    const Vec2d c = rand_point(r, 3);
    const double rad = r.uniform(0.05, 1.0);
    const double ref = ref_polygon_sd(c, poly) - rad;
    ASSERT_NEAR(disc_polygon(c, rad, poly), ref, kTol) << k;
    inside += ref_inside(c, poly) ? 1 : 0;
  }
  EXPECT_GT(inside, 200);
}

TEST(ClearanceTest, DiscCircleAndDiscDisc) {
  EXPECT_NEAR(disc_circle(Vec2d(3, 4), 0.5, Vec2d(0, 0), 1.0), 3.5, 1e-12);
  EXPECT_NEAR(disc_disc(Vec2d(0, 0), 0.25, Vec2d(0.4, 0), 0.25), -0.1, 1e-12);  // depth 0.1
}

TEST(ClearanceTest, FclSphereBoxAgreesWithExact2D) {
  // dependencies.md §2.3: sphere-box is the FCL pair found exact; prove it for our use
  Rng r(4, 0, Purpose::kEvents);
  int checked = 0;
  for (int k = 0; k < 2000; ++k) {
    const Vec2d ctr = rand_point(r, 2);
    const Vec2d h(r.uniform(0.1, 2.0), r.uniform(0.1, 2.0));
    const double ang = r.uniform(-kPiD, kPiD);
    const Vec2d c = rand_point(r, 6);
    const double rad = r.uniform(0.05, 1.0);
    const double exact = disc_box(c, rad, ctr, h, ang);
    const double fcl = fcl_sphere_box_distance(c, rad, ctr, h, ang);
    if (exact > 1e-4) {
      ASSERT_NEAR(fcl, exact, kTol) << k;
      ++checked;
    } else if (exact < -1e-4) {
      ASSERT_LT(fcl, 0.0) << k;  // FCL reports overlap as -1, never a depth
    }
  }
  EXPECT_GT(checked, 1000);
}

TEST(ClearanceTest, StaticIndexNearestEqualsBruteForce) {
  Rng r(5, 0, Purpose::kEvents);
  std::vector<StaticGeom> geoms;
  for (int k = 0; k < 120; ++k) {
    Shape s;
    switch (r.bounded(4)) {
      case 0:
        s.kind = Shape::Kind::kBox;
        s.center = rand_point(r, 30);
        s.half_extents = Vec2d(r.uniform(0.1, 1.5), r.uniform(0.1, 1.5));
        s.angle = r.uniform(-kPiD, kPiD);
        break;
      case 1:
        s.kind = Shape::Kind::kCircle;
        s.center = rand_point(r, 30);
        s.radius = r.uniform(0.1, 1.0);
        break;
      case 2:
        s.kind = Shape::Kind::kPolygon;
        s.points = random_convex(r, rand_point(r, 30));
        break;
      default: {
        s.kind = Shape::Kind::kSegment;
        const Vec2d a = rand_point(r, 30);
        s.points = {a, a + rand_point(r, 4)};
        break;
      }
    }
    geoms.push_back(make_geom(s));
  }
  geoms[7].active = false;  // removed shapes are never reported
  StaticIndex index;
  index.build(geoms, 1.5);
  for (int k = 0; k < 3000; ++k) {
    const Vec2d c = rand_point(r, 40);  // also outside the grid
    const double rad = 0.25;
    double best = 1e300;
    int bi = -1;
    for (std::size_t i = 0; i < geoms.size(); ++i) {
      if (!geoms[i].active) {
        continue;
      }
      const double cl = disc_clearance(geoms[i], c, rad);
      if (cl < best) {
        best = cl;
        bi = static_cast<int>(i);
      }
    }
    const Nearest q = index.nearest(geoms, c, rad);
    ASSERT_NEAR(q.clearance, best, 1e-12) << k;
    ASSERT_NE(q.index, 7);
    (void)bi;
  }
}

TEST(ClearanceTest, RobotIndexNearestEqualsBruteForce) {
  Rng r(6, 0, Purpose::kEvents);
  for (int trial = 0; trial < 20; ++trial) {
    const int n = 1 + static_cast<int>(r.bounded(300));
    std::vector<Vec2d> c;
    std::vector<double> rad;
    const double span = r.uniform(1, 60);
    for (int i = 0; i < n; ++i) {
      c.push_back(rand_point(r, span));
      rad.push_back(r.uniform(0.1, 0.5));
    }
    RobotIndex index;
    index.build(c, rad);
    for (int i = 0; i < n; ++i) {
      double best = std::numeric_limits<double>::infinity();
      for (int j = 0; j < n; ++j) {
        if (j != i) {
          best = std::min(
              best, disc_disc(c[static_cast<std::size_t>(i)], rad[static_cast<std::size_t>(i)],
                              c[static_cast<std::size_t>(j)], rad[static_cast<std::size_t>(j)]));
        }
      }
      ASSERT_EQ(index.nearest(i).clearance, best) << trial << " " << i;
    }
  }
}

TEST(ClearanceTest, SubstepsOfAQuarterRadiusNeverMissAThinWall) {
  // the scenario rule v_max T_c / substeps <= r/4: a disc crossing a thin wall in steps of at
  // most r/4 always has a sampled position with negative clearance (tunnelling is impossible)
  Rng r(8, 0, Purpose::kEvents);
  for (int k = 0; k < 2000; ++k) {
    const double rad = r.uniform(0.05, 0.5);
    const Vec2d a = rand_point(r, 3);
    const Vec2d b = a + Vec2d(r.uniform(-3, 3), r.uniform(-3, 3));
    // a straight path through a random point of the wall at a random angle, fast robot
    const Vec2d hit = a + r.uniform(0.05, 0.95) * (b - a);
    const double ang = r.uniform(-kPiD, kPiD);
    const Vec2d dir(std::cos(ang), std::sin(ang));
    const double step = rad / 4 * r.uniform(0.5, 1.0);
    const double phase = r.uniform(0, step);
    bool seen = false;
    for (double s = -3.0 + phase; s <= 3.0; s += step) {
      seen = seen || disc_segment(hit + s * dir, rad, a, b) < 0;
    }
    ASSERT_TRUE(seen) << k;
    // and with steps of 3 r the same check can miss (so the rule matters)
  }
  const Vec2d a(0, -1), b(0, 1);
  const double rad = 0.1;
  bool seen = false;
  for (double x = -0.35; x <= 1.0; x += 0.6) {  // steps of 6 r straddle the wall
    seen = seen || disc_segment(Vec2d(x, 0), rad, a, b) < 0;
  }
  EXPECT_FALSE(seen);
}

}  // namespace
}  // namespace vpf::sim
