// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#include "world/fast_scan.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "shapes.hpp"
#include "world/world.hpp"

namespace vpf::sim {
namespace {

using test::box;
using test::circle;

constexpr double kPiD = 3.141592653589793;
constexpr double kInf = std::numeric_limits<double>::infinity();
using Real = long double;

RobotSpec robot(const std::string& name, double x, double y, double th, double r = 0.25) {
  RobotSpec spec;
  spec.name = name;
  spec.start = Pose2d{x, y, th};
  spec.params.radius = r;
  return spec;
}

// ---- brute-force reference: every shape against the ray, long double, other formulas -----

struct RefHit {
  Real t = std::numeric_limits<Real>::infinity();
  vpf::HitClass hit = vpf::HitClass::kNone;
  int robot = -1;
  int geom = -1;
};

/// Entry parameter of the ray o + t d into the disc (c, r); +inf when it starts inside.
Real ref_disc(Real ox, Real oy, Real dx, Real dy, Real cx, Real cy, Real r) {
  const Real wx = ox - cx;
  const Real wy = oy - cy;
  const Real c = wx * wx + wy * wy - r * r;
  if (c <= 0) {
    return std::numeric_limits<Real>::infinity();
  }
  const Real b = dx * wx + dy * wy;
  const Real disc = b * b - c;
  if (disc < 0) {
    return std::numeric_limits<Real>::infinity();
  }
  const Real t = -b - std::sqrt(disc);
  return t >= 0 ? t : std::numeric_limits<Real>::infinity();
}

/// Ray against a two-sided segment [a, b] by solving the 2x2 system for (t, s).
Real ref_segment(Real ox, Real oy, Real dx, Real dy, const Vec2d& a, const Vec2d& b) {
  const Real ex = Real(b.x()) - Real(a.x());
  const Real ey = Real(b.y()) - Real(a.y());
  const Real det = -dx * ey + dy * ex;  // det [d, -e]
  if (det == 0) {
    return std::numeric_limits<Real>::infinity();
  }
  const Real rx = Real(a.x()) - ox;
  const Real ry = Real(a.y()) - oy;
  const Real t = (-rx * ey + ry * ex) / det;
  const Real s = (dx * ry - dy * rx) / det;
  return (t >= 0 && s >= 0 && s <= 1) ? t : std::numeric_limits<Real>::infinity();
}

/// Ray against a convex CCW polygon (Cyrus-Beck clipping); +inf when it starts inside.
Real ref_convex(Real ox, Real oy, Real dx, Real dy, const std::vector<Vec2d>& p) {
  const std::size_t n = p.size();
  Real lower = 0;
  Real upper = std::numeric_limits<Real>::infinity();
  bool entered = false;
  for (std::size_t i = 0; i < n; ++i) {
    const Real ax = Real(p[i].x());
    const Real ay = Real(p[i].y());
    const Real ex = Real(p[(i + 1) % n].x()) - ax;
    const Real ey = Real(p[(i + 1) % n].y()) - ay;
    // outward normal (ey, -ex); inside: normal . (x - a) < 0
    const Real num = ey * (ax - ox) - ex * (ay - oy);
    const Real den = ey * dx - ex * dy;
    if (den == 0) {
      if (num < 0) {
        return std::numeric_limits<Real>::infinity();
      }
    } else if (den < 0) {
      if (num / den > lower) {
        lower = num / den;
        entered = true;
      }
    } else {
      upper = std::min(upper, num / den);
    }
  }
  return (entered && lower <= upper) ? lower : std::numeric_limits<Real>::infinity();
}

std::vector<Vec2d> box_corners(const StaticGeom& g) {
  std::vector<Vec2d> p;
  const double c = std::cos(g.angle);
  const double s = std::sin(g.angle);
  for (const auto& q : {Vec2d(-1, -1), Vec2d(1, -1), Vec2d(1, 1), Vec2d(-1, 1)}) {
    const Vec2d l(q.x() * g.half.x(), q.y() * g.half.y());
    p.push_back(g.center + Vec2d(c * l.x() - s * l.y(), s * l.x() + c * l.y()));
  }
  return p;
}

/// Box in its own frame: the slab method; +inf when the ray starts inside.
Real ref_box(Real ox, Real oy, Real dx, Real dy, const StaticGeom& g) {
  const Real c = std::cos(Real(g.angle));
  const Real s = std::sin(Real(g.angle));
  const Real wx = ox - Real(g.center.x());
  const Real wy = oy - Real(g.center.y());
  const Real lo[2] = {c * wx + s * wy, -s * wx + c * wy};
  const Real ld[2] = {c * dx + s * dy, -s * dx + c * dy};
  const Real h[2] = {Real(g.half.x()), Real(g.half.y())};
  if (std::abs(lo[0]) < h[0] && std::abs(lo[1]) < h[1]) {
    return std::numeric_limits<Real>::infinity();
  }
  Real tmin = 0;
  Real tmax = std::numeric_limits<Real>::infinity();
  for (int k = 0; k < 2; ++k) {
    if (ld[k] == 0) {
      if (std::abs(lo[k]) > h[k]) {
        return std::numeric_limits<Real>::infinity();
      }
      continue;
    }
    Real t1 = (-h[k] - lo[k]) / ld[k];
    Real t2 = (h[k] - lo[k]) / ld[k];
    if (t1 > t2) {
      std::swap(t1, t2);
    }
    tmin = std::max(tmin, t1);
    tmax = std::min(tmax, t2);
  }
  return tmin <= tmax ? tmin : std::numeric_limits<Real>::infinity();
}

RefHit ref_cast(const World& w, const Vec2d& o, double angle_W, double max_range, int ignore) {
  const Real ox = Real(o.x());
  const Real oy = Real(o.y());
  const Real dx = std::cos(Real(angle_W));
  const Real dy = std::sin(Real(angle_W));
  RefHit best;
  const auto& geoms = w.geoms();
  for (std::size_t i = 0; i < geoms.size(); ++i) {
    const StaticGeom& g = geoms[i];
    if (!g.active) {
      continue;
    }
    Real t = std::numeric_limits<Real>::infinity();
    switch (g.kind) {
      case Shape::Kind::kBox:
        t = ref_box(ox, oy, dx, dy, g);
        break;
      case Shape::Kind::kCircle:
        t = ref_disc(ox, oy, dx, dy, Real(g.center.x()), Real(g.center.y()), Real(g.radius));
        break;
      case Shape::Kind::kPolygon:
        t = ref_convex(ox, oy, dx, dy, g.points);
        break;
      case Shape::Kind::kSegment:
        t = ref_segment(ox, oy, dx, dy, g.points[0], g.points[1]);
        break;
    }
    if (t < best.t) {
      best = RefHit{t, vpf::HitClass::kStatic, -1, static_cast<int>(i)};
    }
  }
  for (int i = 0; i < w.robot_count(); ++i) {
    if (i == ignore) {
      continue;
    }
    const Vec2d c = w.robot_pose(i).position();
    const Real t = ref_disc(ox, oy, dx, dy, Real(c.x()), Real(c.y()), Real(w.robot_radius(i)));
    if (t < best.t) {
      best = RefHit{t, vpf::HitClass::kRobot, i, -1};
    }
  }
  if (!(best.t <= Real(max_range))) {
    best = RefHit{};
  }
  return best;
}

/// World-frame directions where a ray's hit is ill-conditioned: polygon vertices, segment
/// ends, and the tangents of circles and robot discs, seen from o (sorted).
std::vector<double> critical_angles(const World& w, const Vec2d& o, int ignore) {
  std::vector<double> a;
  auto vertex = [&](const Vec2d& p) {
    a.push_back(std::atan2(p.y() - o.y(), p.x() - o.x()));
  };
  auto disc = [&](const Vec2d& c, double r) {
    const Vec2d s = c - o;
    const double d = s.norm();
    if (d > r) {
      const double phi = std::atan2(s.y(), s.x());
      const double half = std::asin(r / d);
      a.push_back(std::remainder(phi - half, 2 * kPiD));
      a.push_back(std::remainder(phi + half, 2 * kPiD));
    }
  };
  for (const auto& g : w.geoms()) {
    if (!g.active) {
      continue;
    }
    if (g.kind == Shape::Kind::kCircle) {
      disc(g.center, g.radius);
    } else if (g.kind == Shape::Kind::kBox) {
      for (const auto& p : box_corners(g)) {
        vertex(p);
      }
    } else {
      for (const auto& p : g.points) {
        vertex(p);
      }
    }
  }
  for (int i = 0; i < w.robot_count(); ++i) {
    if (i != ignore) {
      disc(w.robot_pose(i).position(), w.robot_radius(i));
    }
  }
  std::sort(a.begin(), a.end());
  return a;
}

/// Angular distance from the world angle x to the nearest critical angle [rad].
double near_critical(const std::vector<double>& crit, double x) {
  if (crit.empty()) {
    return kInf;
  }
  x = std::remainder(x, 2 * kPiD);
  const auto it = std::lower_bound(crit.begin(), crit.end(), x);
  double d = kInf;
  auto dist = [&](double c) {
    return std::abs(std::remainder(x - c, 2 * kPiD));
  };
  if (it != crit.end()) {
    d = std::min(d, dist(*it));
  }
  if (it != crit.begin()) {
    d = std::min(d, dist(*(it - 1)));
  }
  d = std::min({d, dist(crit.front()), dist(crit.back())});
  return d;
}

// ---- random worlds --------------------------------------------------------------------------

Scenario random_scenario(std::mt19937_64& gen) {
  std::uniform_real_distribution<double> u01(0, 1);
  auto uni = [&](double a, double b) {
    return a + (b - a) * u01(gen);
  };
  Scenario s;
  s.world_min = Vec2d(uni(-3, 3), uni(-3, 3));
  s.world_max = s.world_min + Vec2d(uni(6, 20), uni(6, 20));
  s.boundary_walls = u01(gen) < 0.85;
  auto pos = [&]() {
    return Vec2d(uni(s.world_min.x(), s.world_max.x()), uni(s.world_min.y(), s.world_max.y()));
  };
  const int n = 5 + static_cast<int>(u01(gen) * 35);
  for (int k = 0; k < n; ++k) {
    Shape sh;
    const double kind = u01(gen);
    const Vec2d c = pos();
    if (kind < 0.2) {
      sh = box(c.x(), c.y(), uni(0.05, 1.2), uni(0.05, 1.2));
    } else if (kind < 0.45) {
      sh = box(c.x(), c.y(), uni(0.05, 1.2), uni(0.05, 1.2), uni(-kPiD, kPiD));
    } else if (kind < 0.65) {
      // vertices on a circle, sorted, with gaps large enough for Box2D's weld distance
      sh.kind = Shape::Kind::kPolygon;
      const int nv = 3 + static_cast<int>(u01(gen) * 6);
      const double rho = uni(0.2, 1.5);
      std::vector<double> ang;
      for (;;) {
        ang.clear();
        for (int v = 0; v < nv; ++v) {
          ang.push_back(uni(-kPiD, kPiD));
        }
        std::sort(ang.begin(), ang.end());
        bool ok = ang.front() + 2 * kPiD - ang.back() > 0.2;
        for (int v = 1; v < nv; ++v) {
          ok = ok && ang[static_cast<std::size_t>(v)] - ang[static_cast<std::size_t>(v - 1)] > 0.2;
        }
        if (ok) {
          break;
        }
      }
      for (double a : ang) {
        sh.points.push_back(c + rho * Vec2d(std::cos(a), std::sin(a)));
      }
    } else if (kind < 0.85) {
      sh = circle(c.x(), c.y(), uni(0.05, 1.0));
    } else {
      sh.kind = Shape::Kind::kSegment;
      const double a = uni(-kPiD, kPiD);
      const double half = uni(0.1, 3.0);
      const Vec2d e(half * std::cos(a), half * std::sin(a));
      sh.points = {c - e, c + e};
    }
    s.obstacles.push_back({"o" + std::to_string(k), sh});
  }
  // robots anywhere (some overlap obstacles or each other: rays from inside are part of it)
  const int nr = static_cast<int>(u01(gen) * 13);
  for (int k = 0; k < nr; ++k) {
    const Vec2d c = pos();
    s.robots.push_back(
        robot("r" + std::to_string(k), c.x(), c.y(), uni(-kPiD, kPiD), uni(0.1, 0.45)));
  }
  return s;
}

struct RayCase {
  Vec2d origin{0, 0};
  double heading = 0;
  std::vector<double> angles;
  double max_range = 5;
  int ignore = -1;
};

RayCase random_case(const World& w, const Scenario& s, std::mt19937_64& gen) {
  std::uniform_real_distribution<double> u01(0, 1);
  auto uni = [&](double a, double b) {
    return a + (b - a) * u01(gen);
  };
  RayCase c;
  c.heading = uni(-4, 4);
  c.max_range = uni(0.3, 14);
  if (w.robot_count() > 0 && u01(gen) < 0.6) {
    // a robot's laser: from its centre or a mount inside its body, own disc ignored
    c.ignore = static_cast<int>(u01(gen) * w.robot_count()) % w.robot_count();
    const double r = w.robot_radius(c.ignore) * 0.9 * u01(gen);
    const double a = uni(-kPiD, kPiD);
    c.origin = w.robot_pose(c.ignore).position() + r * Vec2d(std::cos(a), std::sin(a));
  } else {
    c.origin = Vec2d(uni(s.world_min.x() - 1, s.world_max.x() + 1),
                     uni(s.world_min.y() - 1, s.world_max.y() + 1));
    c.ignore = w.robot_count() > 0 && u01(gen) < 0.3
                   ? static_cast<int>(u01(gen) * w.robot_count()) % w.robot_count()
                   : -1;
  }
  const int sizes[] = {1, 7, 64, 360, 1024};
  const double pick = u01(gen);
  const int n =
      pick < 0.7 ? sizes[static_cast<int>(u01(gen) * 5) % 5] : 1 + static_cast<int>(u01(gen) * 300);
  const double centre = uni(-kPiD, kPiD);
  const double mode = u01(gen);
  c.angles.resize(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    double a = 0;
    if (mode < 0.6) {
      // a 360-degree laser, possibly centred off the robot heading (beyond (-pi, pi])
      a = centre - kPiD + (k + 0.5) * 2 * kPiD / n;
    } else {
      a = centre + uni(-0.5, 0.5) * uni(0.2, 2 * kPiD - 1e-6);
    }
    c.angles[static_cast<std::size_t>(k)] = a;
  }
  if (mode >= 0.6 && u01(gen) < 0.8) {
    std::sort(c.angles.begin(), c.angles.end());  // else: unsorted input
  }
  return c;
}

struct Stats {
  long rays = 0, hits = 0, excused_exact = 0, excused_box2d = 0;
  double max_err_exact = 0, max_rel_err_box2d = 0;
};

/// Compares every ray of one scan with the reference and with World::cast.
::testing::AssertionResult check_scan(const World& w, FastScanner& fs, const RayCase& c, Stats& st,
                                      bool with_box2d = true) {
  const auto n = static_cast<int>(c.angles.size());
  std::vector<double> range(c.angles.size());
  std::vector<vpf::HitClass> hit(c.angles.size());
  std::vector<std::int32_t> id(c.angles.size()), geom(c.angles.size());
  fs.scan(c.origin, c.heading, c.angles.data(), n, c.max_range, c.ignore,
          FastScanOut{range.data(), hit.data(), id.data(), geom.data()});
  const std::vector<double> crit = critical_angles(w, c.origin, c.ignore);
  for (int k = 0; k < n; ++k) {
    const auto uk = static_cast<std::size_t>(k);
    const double aw = c.heading + c.angles[uk];
    const RefHit ref = ref_cast(w, c.origin, aw, c.max_range, c.ignore);
    const double tref = static_cast<double>(ref.t);
    const double vertex_gap = near_critical(crit, aw);
    ++st.rays;
    st.hits += ref.hit != vpf::HitClass::kNone ? 1 : 0;
    std::ostringstream where;
    where.precision(17);
    where << "ray " << k << " of " << n << " from (" << c.origin.x() << ", " << c.origin.y()
          << ") heading " << c.heading << " angle " << c.angles[uk] << " max " << c.max_range
          << " ignore " << c.ignore << ": fast " << range[uk] << " (class "
          << static_cast<int>(hit[uk]) << ", robot " << id[uk] << ", geom " << geom[uk]
          << "), exact " << tref << " (class " << static_cast<int>(ref.hit) << ", robot "
          << ref.robot << ", geom " << ref.geom << ")";
    // exact reference: 1e-6 m, same class and robot; rays through a vertex excused
    if (vertex_gap < 1e-9 || std::abs(tref - c.max_range) < 1e-9) {
      ++st.excused_exact;
    } else {
      if (hit[uk] != ref.hit || id[uk] != ref.robot) {
        return ::testing::AssertionFailure() << "class/robot differ: " << where.str();
      }
      if (ref.hit != vpf::HitClass::kNone) {
        const double err = std::abs(range[uk] - tref);
        st.max_err_exact = std::max(st.max_err_exact, err);
        if (!(err <= 1e-6)) {
          return ::testing::AssertionFailure() << "range differs: " << where.str();
        }
      } else if (range[uk] != kInf) {
        return ::testing::AssertionFailure() << "expected +inf: " << where.str();
      }
    }
    if (!with_box2d) {
      continue;
    }
    // Box2D (float): 1e-3 relative to the range; rays within 1e-6 rad of a vertex or tangent
    // and hits within the tolerance of max_range excused
    const RayHit b = w.cast(c.origin, Vec2d(std::cos(aw), std::sin(aw)), c.max_range, c.ignore);
    const double tol = 1e-3 * tref + 1e-4;
    if (!b.valid) {
      return ::testing::AssertionFailure() << "Box2D ray invalid: " << where.str();
    }
    if (vertex_gap < 1e-6 || std::abs(tref - c.max_range) < 1e-3 * c.max_range) {
      ++st.excused_box2d;
      continue;
    }
    if (b.hit != hit[uk] || b.robot != id[uk]) {
      return ::testing::AssertionFailure()
             << "Box2D class/robot " << static_cast<int>(b.hit) << "/" << b.robot << " range "
             << b.range << " differ: " << where.str();
    }
    if (b.hit != vpf::HitClass::kNone) {
      const double err = std::abs(b.range - range[uk]);
      st.max_rel_err_box2d = std::max(st.max_rel_err_box2d, err / tol);
      if (!(err <= tol)) {
        return ::testing::AssertionFailure()
               << "Box2D range " << b.range << " differs: " << where.str();
      }
    }
  }
  return ::testing::AssertionSuccess();
}

void set_robots(const World& w, FastScanner& fs) {
  std::vector<Vec2d> c;
  std::vector<double> r;
  for (int i = 0; i < w.robot_count(); ++i) {
    c.push_back(w.robot_pose(i).position());
    r.push_back(w.robot_radius(i));
  }
  fs.set_robots(c, r);
}

TEST(FastScanTest, FastAtan2IsWithinItsStatedError) {
  std::mt19937_64 gen(3);
  std::uniform_real_distribution<double> u(-1, 1);
  double worst = 0;
  for (int k = 0; k < 200000; ++k) {
    const double y = u(gen) * std::pow(10.0, 3 * u(gen));
    const double x = u(gen) * std::pow(10.0, 3 * u(gen));
    worst = std::max(worst, std::abs(fast_atan2(y, x) - std::atan2(y, x)));
  }
  for (const auto& p : {Vec2d(1, 0), Vec2d(0, 1), Vec2d(-1, 0), Vec2d(0, -1), Vec2d(1, 1),
                        Vec2d(-1, -1), Vec2d(-1, 1e-300), Vec2d(-1, -1e-300)}) {
    worst = std::max(worst, std::abs(fast_atan2(p.y(), p.x()) - std::atan2(p.y(), p.x())));
  }
  EXPECT_LT(worst, 2e-6);
  EXPECT_GT(worst, 0.0);  // it is an approximation: the margin in fast_scan.cpp matters
}

TEST(FastScanTest, MatchesExactReferenceAndBox2DOnRandomWorlds) {
  std::mt19937_64 gen(20261212);
  Stats st;
  int poses = 0;
  for (int world = 0; world < 40; ++world) {
    const Scenario s = random_scenario(gen);
    const World w(s);
    FastScanner fs;
    // small and default cells: the grid must not change any result
    fs.set_static(w.geoms(), world % 2 == 0 ? 2.0 : 0.37);
    set_robots(w, fs);
    for (int pose = 0; pose < 75; ++pose, ++poses) {
      const RayCase c = random_case(w, s, gen);
      ASSERT_TRUE(check_scan(w, fs, c, st)) << "world " << world << " pose " << pose;
    }
  }
  // the comparison saw real geometry (not mostly empty rays) and excused only a sliver
  EXPECT_EQ(poses, 3000);
  EXPECT_GT(st.rays, 500000);
  EXPECT_GT(st.hits, st.rays / 2);
  EXPECT_LT(st.excused_exact, st.rays / 10000 + 1);
  EXPECT_LT(st.excused_box2d, st.rays / 500);
  std::printf(
      "fast scan: %ld rays (%ld hits), max |fast - exact| %.3g m, max |Box2D - fast| "
      "/ tolerance %.3g, excused %ld (exact) %ld (Box2D)\n",
      st.rays, st.hits, st.max_err_exact, st.max_rel_err_box2d, st.excused_exact, st.excused_box2d);
}

TEST(FastScanTest, RaysGrazingAVertexOrATangentAreNotLostByTheAngularCulling) {
  // the angular interval of a shape comes from an approximate atan2 plus a margin: rays just
  // inside a silhouette vertex or a circle's tangent must still be tested (and hit)
  std::mt19937_64 gen(11);
  std::uniform_real_distribution<double> u01(0, 1);
  Stats st;
  for (int world = 0; world < 20; ++world) {
    const Scenario s = random_scenario(gen);
    const World w(s);
    FastScanner fs;
    fs.set_static(w.geoms());
    set_robots(w, fs);
    for (int pose = 0; pose < 20; ++pose) {
      RayCase c = random_case(w, s, gen);
      c.angles.clear();
      for (double a : critical_angles(w, c.origin, c.ignore)) {
        for (double d : {3e-9, 1e-7, 1e-6, 5e-6, 2e-5}) {
          c.angles.push_back(a - c.heading - d);
          c.angles.push_back(a - c.heading + d);
        }
      }
      if (c.angles.size() > static_cast<std::size_t>(kMaxRays)) {
        c.angles.resize(static_cast<std::size_t>(kMaxRays));
      }
      std::sort(c.angles.begin(), c.angles.end());
      ASSERT_TRUE(check_scan(w, fs, c, st, false)) << "world " << world << " pose " << pose;
    }
  }
  EXPECT_GT(st.hits, 20000);
  EXPECT_EQ(st.excused_exact, 0);
}

TEST(FastScanTest, NoisyRayAnglesAreCastExactlyToo) {
  // one laser, then many scans with its angles jittered (the rotated-unit-vector path,
  // including offsets at its 0.05 rad limit and beyond, which re-bases the cache)
  std::mt19937_64 gen(21);
  Stats st;
  for (int world = 0; world < 4; ++world) {
    const Scenario s = random_scenario(gen);
    const World w(s);
    FastScanner fs;
    fs.set_static(w.geoms());
    set_robots(w, fs);
    RayCase base = random_case(w, s, gen);
    base.angles.resize(360);
    for (int k = 0; k < 360; ++k) {
      base.angles[static_cast<std::size_t>(k)] = -kPiD + (k + 0.5) * 2 * kPiD / 360;
    }
    ASSERT_TRUE(check_scan(w, fs, base, st));
    for (int pose = 0; pose < 40; ++pose) {
      const double sigma = pose % 10 == 9 ? 0.06 : 0.003 * (1 + pose % 5);
      std::normal_distribution<double> jitter(0.0, sigma);
      RayCase c = random_case(w, s, gen);
      c.angles = base.angles;
      for (double& a : c.angles) {
        a += jitter(gen);
      }
      ASSERT_TRUE(check_scan(w, fs, c, st)) << "world " << world << " pose " << pose;
    }
  }
  EXPECT_GT(st.hits, 20000);
}

TEST(FastScanTest, FollowsObstaclesThatAppearMoveAndDisappear) {
  std::mt19937_64 gen(77);
  Scenario s = random_scenario(gen);
  World w(s);
  FastScanner fs;
  fs.set_static(w.geoms());
  set_robots(w, fs);
  Stats st;
  for (int event = 0; event < 30; ++event) {
    std::uniform_real_distribution<double> u01(0, 1);
    const Vec2d p(s.world_min.x() + u01(gen) * (s.world_max.x() - s.world_min.x()),
                  s.world_min.y() + u01(gen) * (s.world_max.y() - s.world_min.y()));
    const std::string name = "o" + std::to_string(static_cast<int>(u01(gen) * 5));
    const int before = static_cast<int>(w.geoms().size());
    if (event % 3 == 0) {
      ASSERT_TRUE(w.add_obstacle("new" + std::to_string(event), box(p.x(), p.y(), 0.5, 0.3, 0.4)));
      ASSERT_TRUE(fs.update_static(w.geoms(), before));
    } else {
      // every named obstacle keeps its geom index: find it by the shape World reports
      const Shape* sh = w.obstacle_shape(name);
      if (sh == nullptr) {
        continue;
      }
      const StaticGeom old = make_geom(*sh);
      int index = -1;
      for (std::size_t i = 0; i < w.geoms().size(); ++i) {
        const StaticGeom& g = w.geoms()[i];
        if (g.active && g.kind == old.kind && (g.center - old.center).norm() < 1e-12 &&
            (g.aabb_max - old.aabb_max).norm() < 1e-12) {
          index = static_cast<int>(i);
        }
      }
      ASSERT_GE(index, 0);
      if (event % 3 == 1) {
        ASSERT_TRUE(w.move_obstacle(name, p));
      } else {
        ASSERT_TRUE(w.remove_obstacle(name));
      }
      ASSERT_TRUE(fs.update_static(w.geoms(), index));
    }
    for (int pose = 0; pose < 10; ++pose) {
      const RayCase c = random_case(w, s, gen);
      ASSERT_TRUE(check_scan(w, fs, c, st)) << "after event " << event;
    }
  }
  EXPECT_GT(st.rays, 10000);
  EXPECT_FALSE(fs.update_static(w.geoms(), static_cast<int>(w.geoms().size())));
  EXPECT_FALSE(fs.update_static(w.geoms(), -1));
}

// ---- hand-made cases with known answers -----------------------------------------------------

Scenario room() {
  Scenario s;
  s.world_min = Vec2d(0, 0);
  s.world_max = Vec2d(10, 10);
  return s;
}

struct One {
  double range = 0;
  vpf::HitClass hit = vpf::HitClass::kNone;
  std::int32_t robot = -1;
};

std::vector<One> scan_all(FastScanner& fs, const Vec2d& o, double heading,
                          const std::vector<double>& angles, double max_range, int ignore) {
  std::vector<double> range(angles.size());
  std::vector<vpf::HitClass> hit(angles.size());
  std::vector<std::int32_t> id(angles.size());
  fs.scan(o, heading, angles.data(), static_cast<int>(angles.size()), max_range, ignore,
          FastScanOut{range.data(), hit.data(), id.data(), nullptr});
  std::vector<One> out;
  for (std::size_t k = 0; k < angles.size(); ++k) {
    out.push_back(One{range[k], hit[k], id[k]});
  }
  return out;
}

TEST(FastScanTest, ClosestOfTwoBoxesAndWallsFromInside) {
  Scenario s = room();
  s.obstacles.push_back({"far", box(7.5, 5, 0.5, 0.5)});
  s.obstacles.push_back({"near", box(3.5, 5, 0.5, 0.5)});
  World w(s);
  FastScanner fs;
  fs.set_static(w.geoms());
  const auto r = scan_all(fs, Vec2d(1, 5), 0.0, {0.0, kPiD / 2, kPiD, -kPiD / 2}, 9.0, -1);
  EXPECT_NEAR(r[0].range, 2.0, 1e-12);  // the near box, not the far one
  EXPECT_EQ(r[0].hit, vpf::HitClass::kStatic);
  EXPECT_NEAR(r[1].range, 5.0, 1e-12);  // chain walls are hit from inside
  EXPECT_NEAR(r[2].range, 1.0, 1e-12);
  EXPECT_NEAR(r[3].range, 5.0, 1e-12);
  // beyond max range: +inf and no class
  const auto far = scan_all(fs, Vec2d(1, 5), 0.0, {kPiD / 2}, 4.0, -1);
  EXPECT_EQ(far[0].range, kInf);
  EXPECT_EQ(far[0].hit, vpf::HitClass::kNone);
}

TEST(FastScanTest, RaysStartingInsideAShapeDoNotHitIt) {
  Scenario s = room();
  s.obstacles.push_back({"b", box(5, 5, 1, 1, 0.3)});
  s.obstacles.push_back({"c", circle(2, 2, 0.5)});
  World w(s);
  FastScanner fs;
  fs.set_static(w.geoms());
  // inside the box: the wall at x = 10; inside the circle: the wall at y = 0
  const auto r = scan_all(fs, Vec2d(5, 5), 0.0, {0.0}, 20.0, -1);
  EXPECT_NEAR(r[0].range, 5.0, 1e-12);
  const auto c = scan_all(fs, Vec2d(2, 2.1), -kPiD / 2, {0.0}, 20.0, -1);
  EXPECT_NEAR(c[0].range, 2.1, 1e-12);
  // and from outside both are solid
  const auto o = scan_all(fs, Vec2d(2, 0.5), kPiD / 2, {0.0}, 20.0, -1);
  EXPECT_NEAR(o[0].range, 1.0, 1e-12);
}

TEST(FastScanTest, IgnoresItsOwnDiscAndReportsOtherRobots) {
  Scenario s = room();
  s.robots.push_back(robot("a", 2, 5, 0));
  s.robots.push_back(robot("b", 4, 5, kPiD, 0.3));
  World w(s);
  FastScanner fs;
  fs.set_static(w.geoms());
  set_robots(w, fs);
  const auto r = scan_all(fs, Vec2d(2, 5), 0.0, {-kPiD / 2, 0.0, kPiD}, 5.0, 0);
  EXPECT_EQ(r[1].hit, vpf::HitClass::kRobot);
  EXPECT_EQ(r[1].robot, 1);
  EXPECT_NEAR(r[1].range, 2.0 - 0.3, 1e-12);
  EXPECT_EQ(r[2].hit, vpf::HitClass::kStatic);  // its own disc is not seen
  EXPECT_EQ(r[2].robot, -1);
  EXPECT_NEAR(r[2].range, 2.0, 1e-12);
  EXPECT_NEAR(r[0].range, 5.0, 1e-12);
  // robot b ignored instead: robot a's disc is the origin's own shape (inside: no hit)
  const auto q = scan_all(fs, Vec2d(2, 5), 0.0, {0.0}, 9.0, 1);
  EXPECT_EQ(q[0].hit, vpf::HitClass::kStatic);
  EXPECT_NEAR(q[0].range, 8.0, 1e-12);
  // robots move: the next tick's discs
  fs.set_robots({Vec2d(2, 5), Vec2d(6, 5)}, {0.25, 0.3});
  const auto m = scan_all(fs, Vec2d(2, 5), 0.0, {0.0}, 9.0, 0);
  EXPECT_NEAR(m[0].range, 3.7, 1e-12);
}

TEST(FastScanTest, UnsortedAnglesGiveTheSameRaysAsSorted) {
  std::mt19937_64 gen(5);
  const Scenario s = random_scenario(gen);
  const World w(s);
  FastScanner fs;
  fs.set_static(w.geoms());
  set_robots(w, fs);
  std::uniform_real_distribution<double> u(-7, 7);
  std::vector<double> a(200);
  for (double& x : a) {
    x = u(gen);  // also spans more than 2 pi
  }
  const Vec2d o = 0.5 * (s.world_min + s.world_max);
  const auto unsorted = scan_all(fs, o, 0.4, a, 30.0, -1);
  for (std::size_t k = 0; k < a.size(); ++k) {
    const auto one = scan_all(fs, o, 0.4, {a[k]}, 30.0, -1);
    // the same ray, whatever the order; the direction may come from sin/cos or from the
    // cached polynomial, so the last bits may differ (seen with clang)
    if (std::isinf(one[0].range) || std::isinf(unsorted[k].range)) {
      EXPECT_EQ(one[0].range, unsorted[k].range) << k;
    } else {
      EXPECT_NEAR(one[0].range, unsorted[k].range, 1e-9 * std::max(1.0, one[0].range)) << k;
    }
    EXPECT_EQ(one[0].hit, unsorted[k].hit) << k;
  }
}

TEST(FastScanTest, InvalidInputGivesNaN) {
  const World w(room());
  FastScanner fs;
  fs.set_static(w.geoms());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(std::isnan(scan_all(fs, Vec2d(nan, 1), 0, {0.0}, 5.0, -1)[0].range));
  EXPECT_TRUE(std::isnan(scan_all(fs, Vec2d(1, 1), nan, {0.0}, 5.0, -1)[0].range));
  EXPECT_TRUE(std::isnan(scan_all(fs, Vec2d(1, 1), 0, {0.0}, 0.0, -1)[0].range));
  EXPECT_TRUE(std::isnan(scan_all(fs, Vec2d(1, 1), 0, {nan}, 5.0, -1)[0].range));
  // a scanner without geometry sees nothing
  FastScanner empty;
  EXPECT_EQ(scan_all(empty, Vec2d(1, 1), 0, {0.0, 1.0}, 5.0, -1)[1].range, kInf);
}

}  // namespace
}  // namespace vpf::sim
