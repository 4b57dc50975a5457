// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#include "world/world.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <gtest/gtest.h>

#include "common/rng.hpp"
#include "run/mission.hpp"
#include "shapes.hpp"
#include "world/sensor.hpp"

namespace vpf::sim {
namespace {

using test::box;
using test::circle;
using test::segment;

constexpr double kPiD = 3.141592653589793;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kRayTol = 1e-4;  // Box2D works in float

RobotSpec robot(const std::string& name, double x, double y, double th) {
  RobotSpec r;
  r.name = name;
  r.start = Pose2d{x, y, th};
  return r;
}

Scenario room() {
  Scenario s;
  s.world_min = Vec2d(0, 0);
  s.world_max = Vec2d(10, 10);
  return s;
}

/// Exact first intersection of a ray with walls, boxes, polygons, segments and circles.
double ref_ray(const Vec2d& o, const Vec2d& d, const Scenario& s, double max_range) {
  double best = kInf;
  auto seg = [&](const Vec2d& a, const Vec2d& b) {
    const Vec2d e = b - a;
    const double den = d.x() * (-e.y()) - d.y() * (-e.x());
    if (std::abs(den) < 1e-15) {
      return;
    }
    const Vec2d w = a - o;
    const double t = (w.x() * (-e.y()) - w.y() * (-e.x())) / den;
    const double u = (d.x() * w.y() - d.y() * w.x()) / den;
    if (t > 0 && u >= 0 && u <= 1) {
      best = std::min(best, t);
    }
  };
  auto poly = [&](const std::vector<Vec2d>& p) {
    for (std::size_t i = 0; i < p.size(); ++i) {
      seg(p[i], p[(i + 1) % p.size()]);
    }
  };
  poly({s.world_min, Vec2d(s.world_max.x(), s.world_min.y()), s.world_max,
        Vec2d(s.world_min.x(), s.world_max.y())});
  for (const auto& ob : s.obstacles) {
    const Shape& sh = ob.shape;
    if (sh.kind == Shape::Kind::kCircle) {
      const Vec2d oc = o - sh.center;
      const double b = d.dot(oc);
      const double disc = b * b - (oc.squaredNorm() - sh.radius * sh.radius);
      if (disc >= 0 && -b - std::sqrt(disc) > 0) {
        best = std::min(best, -b - std::sqrt(disc));
      }
    } else if (sh.kind == Shape::Kind::kBox) {
      const double c = std::cos(sh.angle), n = std::sin(sh.angle);
      std::vector<Vec2d> p;
      for (const auto& q : {Vec2d(-1, -1), Vec2d(1, -1), Vec2d(1, 1), Vec2d(-1, 1)}) {
        const Vec2d l(q.x() * sh.half_extents.x(), q.y() * sh.half_extents.y());
        p.push_back(sh.center + Vec2d(c * l.x() - n * l.y(), n * l.x() + c * l.y()));
      }
      poly(p);
    } else if (sh.kind == Shape::Kind::kPolygon) {
      poly(sh.points);
    } else {
      seg(sh.points[0], sh.points[1]);
    }
  }
  return best <= max_range ? best : kInf;
}

TEST(WorldTest, ClosestHitWinsWhateverTheBroadPhaseOrder) {
  // dependencies.md §2.2: the far box is reported first by the broad phase
  Scenario s = room();
  s.obstacles.push_back({"far", box(7.5, 5, 0.5, 0.5)});
  s.obstacles.push_back({"near", box(3.5, 5, 0.5, 0.5)});
  s.robots.push_back(robot("r0", 1, 5, 0));
  World w(s);
  const RayHit h = w.cast(Vec2d(1, 5), Vec2d(1, 0), 9.0, 0);
  ASSERT_EQ(h.hit, vpf::HitClass::kStatic);
  EXPECT_NEAR(h.range, 2.0, kRayTol);
  // and from the other side the far one is the other box
  const RayHit g = w.cast(Vec2d(9, 5), Vec2d(-1, 0), 9.0);
  EXPECT_NEAR(g.range, 1.0, kRayTol);
}

TEST(WorldTest, RaysIgnoreTheOwnBodyAndHitOtherRobotsWithTheirId) {
  Scenario s = room();
  s.robots.push_back(robot("a", 2, 5, 0));
  s.robots.push_back(robot("b", 4, 5, kPiD));
  World w(s);
  const RayHit h = w.cast(Vec2d(2, 5), Vec2d(1, 0), 5.0, 0);
  ASSERT_EQ(h.hit, vpf::HitClass::kRobot);
  EXPECT_EQ(h.robot, 1);
  EXPECT_NEAR(h.range, 2.0 - 0.25, kRayTol);
  // without ignoring robot 0 the ray starts inside it: Box2D does not report its own disc
  const RayHit back = w.cast(Vec2d(2, 5), Vec2d(-1, 0), 5.0, 0);
  EXPECT_EQ(back.hit, vpf::HitClass::kStatic);  // the wall at x = 0
  EXPECT_NEAR(back.range, 2.0, kRayTol);
}

TEST(WorldTest, ChainWallsHitFromInsideAndRobotsMove) {
  Scenario s = room();
  s.robots.push_back(robot("a", 5, 5, 0));
  World w(s);
  EXPECT_NEAR(w.cast(Vec2d(5, 5), Vec2d(0, 1), 9.0, 0).range, 5.0, kRayTol);
  ASSERT_TRUE(w.set_robot_pose(0, Pose2d{5, 8, 0}));
  w.sync();
  // a ray from elsewhere now hits the moved robot
  const RayHit h = w.cast(Vec2d(5, 1), Vec2d(0, 1), 9.0);
  ASSERT_EQ(h.hit, vpf::HitClass::kRobot);
  EXPECT_NEAR(h.range, 7.0 - 0.25, kRayTol);
}

TEST(WorldTest, NonFiniteInputIsRefusedNeverHandedToBox2D) {
  Scenario s = room();
  s.robots.push_back(robot("a", 5, 5, 0));
  World w(s);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(w.set_robot_pose(0, Pose2d{nan, 5, 0}));
  EXPECT_FALSE(w.set_robot_pose(0, Pose2d{5, 5, kInf}));
  EXPECT_EQ(w.robot_pose(0).x, 5.0);
  EXPECT_FALSE(w.cast(Vec2d(nan, 1), Vec2d(1, 0), 5.0).valid);
  EXPECT_FALSE(w.cast(Vec2d(1, 1), Vec2d(0, 0), 5.0).valid);  // zero direction
  EXPECT_FALSE(w.cast(Vec2d(1, 1), Vec2d(1, 0), 0.0).valid);  // zero length
  EXPECT_FALSE(w.cast(Vec2d(1, 1), Vec2d(1, 0), nan).valid);
  Scenario bad = room();
  bad.obstacles.push_back({"p", Shape{}});
  bad.obstacles.back().shape.kind = Shape::Kind::kPolygon;
  bad.obstacles.back().shape.points = {Vec2d(0, 0), Vec2d(1, 0), Vec2d(2, 0)};  // collinear
  EXPECT_THROW(World{bad}, std::invalid_argument);
  Scenario cw = room();
  cw.obstacles.push_back({"p", Shape{}});
  cw.obstacles.back().shape.kind = Shape::Kind::kPolygon;
  cw.obstacles.back().shape.points = {Vec2d(1, 1), Vec2d(1, 2), Vec2d(2, 1)};  // clockwise
  EXPECT_THROW(World{cw}, std::invalid_argument);
}

TEST(WorldTest, LaserScanMatchesAnalyticRangesInARoomWithAPillar) {
  Scenario s = room();
  s.obstacles.push_back({"pillar", circle(7, 5, 0.5)});
  s.obstacles.push_back({"poly", Shape{}});
  s.obstacles.back().shape.kind = Shape::Kind::kPolygon;
  s.obstacles.back().shape.points = {Vec2d(4, 1), Vec2d(6, 1), Vec2d(5, 2.5)};
  s.obstacles.push_back({"seg", segment(Vec2d(2, 7), Vec2d(2, 9))});
  s.robots.push_back(robot("a", 5, 5, 0.3));
  World w(s);
  SensorSpec spec;
  Scan scan;
  scan_robot(w, 0, spec, nullptr, scan);
  ASSERT_EQ(scan.count, 360);
  EXPECT_TRUE(scan.full_circle);
  EXPECT_NEAR(scan.angle[0], -kPiD + kPiD / 360, 1e-12);
  for (int k = 0; k < scan.count; ++k) {
    const auto uk = static_cast<std::size_t>(k);
    if (k > 0) {
      ASSERT_LT(scan.angle[uk - 1], scan.angle[uk]);
    }
    // reference: exact ray intersection with the scenario geometry (not Box2D)
    const double a = 0.3 + scan.angle[uk];
    const double ref = ref_ray(Vec2d(5, 5), Vec2d(std::cos(a), std::sin(a)), s, 5.0);
    if (std::isinf(ref)) {
      EXPECT_TRUE(std::isinf(scan.range[uk]) && scan.range[uk] > 0) << k;
      EXPECT_EQ(scan.hit[uk], vpf::HitClass::kNone);
    } else {
      EXPECT_NEAR(scan.range[uk], ref, kRayTol) << k;
      EXPECT_EQ(scan.hit[uk], vpf::HitClass::kStatic);
    }
  }
}

// A thread keeps the last laser's ray angles (issue #21): lasers of other ray counts, fields of
// view and mount angles, scanned in turn on one thread, each report their own.
TEST(WorldTest, LasersScannedInTurnEachReportTheirOwnRays) {
  Scenario s = room();
  s.robots.push_back(robot("a", 5, 5, 0.3));
  World w(s);
  // each differs from the one before in one of the three
  std::vector<SensorSpec> lasers(5);
  lasers[1].rays = 90;
  lasers[2].fov = 3.0;
  lasers[3].fov = 3.0;
  lasers[3].mount.theta = 0.5;
  lasers[4].fov = 2.0;
  lasers[4].mount.theta = 0.5;
  Scan scan;
  for (int round = 0; round < 3; ++round) {
    for (const SensorSpec& spec : lasers) {
      scan_robot(w, 0, spec, nullptr, scan);
      ASSERT_EQ(scan.count, spec.rays);
      for (int k = 0; k < scan.count; ++k) {
        ASSERT_EQ(scan.angle[static_cast<std::size_t>(k)], vpf::wrap(laser_ray_angle(spec, k)))
            << "rays " << spec.rays << " fov " << spec.fov << " ray " << k;
      }
    }
  }
}

TEST(WorldTest, NoiseNeverTouchesNoReturnRaysAndDropoutGivesNaN) {
  Scenario s = room();
  s.world_max = Vec2d(30, 30);
  s.robots.push_back(robot("a", 3, 15, 0));
  World w(s);
  SensorSpec spec;
  spec.noise_sigma = 0.05;
  spec.dropout = 0.2;
  spec.angle_jitter = 0.001;
  Rng rng(1, 0, Purpose::kLaser);
  Scan noisy, clean;
  scan_robot(w, 0, spec, &rng, noisy);
  scan_robot(w, 0, spec, nullptr, clean);
  int inf = 0, nan = 0, changed = 0;
  for (int k = 0; k < clean.count; ++k) {
    const auto uk = static_cast<std::size_t>(k);
    if (std::isinf(clean.range[uk])) {
      ++inf;
      EXPECT_TRUE(std::isinf(noisy.range[uk])) << k;  // never noised, never dropped
    } else if (std::isnan(noisy.range[uk])) {
      ++nan;
    } else {
      changed += std::abs(noisy.range[uk] - clean.range[uk]) > 1e-6 ? 1 : 0;
      EXPECT_LE(noisy.range[uk], spec.range_max);
      EXPECT_GE(noisy.range[uk], 0.0);
    }
  }
  EXPECT_GT(inf, 100);
  EXPECT_GT(nan, 5);
  EXPECT_GT(changed, 20);
}

TEST(WorldTest, RangeMinGivesMinusInfAndBiasShiftsReturns) {
  Scenario s = room();
  s.robots.push_back(robot("a", 0.5, 5, kPiD));  // wall 0.5 m behind... ahead (facing -x)
  World w(s);
  SensorSpec spec;
  spec.rays = 1;
  spec.fov = 0.01;
  spec.range_min = 0.6;
  Scan scan;
  scan_robot(w, 0, spec, nullptr, scan);
  ASSERT_EQ(scan.count, 1);
  EXPECT_EQ(scan.range[0], -kInf);
  EXPECT_FALSE(scan.full_circle);
  spec.range_min = 0;
  spec.noise_bias = 0.1;
  Rng rng(2, 0, Purpose::kLaser);
  scan_robot(w, 0, spec, &rng, scan);
  EXPECT_NEAR(scan.range[0], 0.6, kRayTol);
}

TEST(WorldTest, SonarBeamIsTheMinimumOverItsCone) {
  Scenario s = room();
  // a thin pole at 20 degrees, 10 degrees off the beam axis: seen only by a cone sub-ray
  const double pole = 20 * kPiD / 180;
  s.obstacles.push_back({"pole", circle(5 + 2 * std::cos(pole), 5 + 2 * std::sin(pole), 0.05)});
  s.robots.push_back(robot("a", 5, 5, 0));
  World w(s);
  SensorSpec spec;
  spec.kind = SensorSpec::Kind::kSonar;
  spec.sonar_angles = {10 * kPiD / 180};
  spec.sonar_cone = 30 * kPiD / 180;  // cone [-5, 25] degrees: edge ray at 0.436 rad
  spec.sub_rays = 7;                  // sub-rays every 5 degrees: the one at 20 hits
  Scan scan;
  scan_robot(w, 0, spec, nullptr, scan);
  ASSERT_EQ(scan.count, 1);
  EXPECT_NEAR(scan.angle[0], 10 * kPiD / 180, 1e-12);
  EXPECT_LT(scan.range[0], 2.0);  // the pole, not the wall 5 m away
  spec.sub_rays = 1;              // only the axis: the pole is missed
  scan_robot(w, 0, spec, nullptr, scan);
  EXPECT_GT(scan.range[0], 4.9);
  // default ring: 8 Pioneer beams, sorted
  spec.sonar_angles.clear();
  spec.sub_rays = 5;
  scan_robot(w, 0, spec, nullptr, scan);
  EXPECT_EQ(scan.count, 8);
}

TEST(WorldTest, LeaderLineOfSightIsBlockedByGeometryAndThirdRobots) {
  Scenario s = room();
  s.obstacles.push_back({"wall", segment(Vec2d(5, 1), Vec2d(5, 3))});
  s.robots.push_back(robot("leader", 7, 2, 0));
  s.robots.push_back(robot("f1", 3, 2, 0));  // behind the wall
  s.robots.push_back(robot("f2", 3, 6, 0));  // clear view of the leader? (7,2)-(3,6): yes
  s.robots.push_back(robot("f3", 1, 6, 0));  // behind f2 on the line to the... not leader
  World w(s);
  EXPECT_FALSE(line_of_sight(w, 1, 0));
  EXPECT_TRUE(line_of_sight(w, 2, 0));
  EXPECT_TRUE(line_of_sight(w, 3, 2));
  // f2 sits on the line from f3 to (5, 6): put the leader there
  ASSERT_TRUE(w.set_robot_pose(0, Pose2d{5, 6, 0}));
  w.sync();
  EXPECT_FALSE(line_of_sight(w, 3, 0));  // blocked by robot f2
  LeaderSensorSpec ls;
  ls.range_sigma = 0;
  ls.bearing_sigma = 0;
  auto z = observe_leader(w, 2, 0, ls, nullptr, 0, 0);
  ASSERT_TRUE(z.visible);
  EXPECT_NEAR(z.range, 2.0, 1e-12);
  EXPECT_NEAR(z.bearing, 0.0, 1e-12);
  EXPECT_FALSE(z.has_heading);
  ls.estimator = LeaderSensorSpec::Estimator::kRelativeHeading;
  ASSERT_TRUE(w.set_robot_pose(0, Pose2d{5, 6, 0.5}));
  w.sync();
  z = observe_leader(w, 2, 0, ls, nullptr, 0, 0);
  EXPECT_TRUE(z.has_heading);
  EXPECT_NEAR(z.relative_heading, 0.5, 1e-12);
  EXPECT_FALSE(observe_leader(w, 3, 0, ls, nullptr, 0, 0).visible);
  ls.max_range = 1.5;
  EXPECT_FALSE(observe_leader(w, 2, 0, ls, nullptr, 0, 0).visible);  // out of range
  ls.line_of_sight = false;
  ls.max_range = 10;
  EXPECT_TRUE(observe_leader(w, 3, 0, ls, nullptr, 0, 0).visible);
}

TEST(WorldTest, EventsAppearMoveDisappearAndAppearWaitsForAFreeFootprint) {
  Scenario s = room();
  s.robots.push_back(robot("a", 3, 5, 0));
  World w(s);
  WorldEvent on_robot;
  on_robot.kind = WorldEvent::Kind::kAppear;
  on_robot.obstacle = "crate";
  on_robot.shape = box(3.2, 5, 0.5, 0.5);
  EXPECT_FALSE(apply_event(w, on_robot));  // waits: the robot is there
  EXPECT_EQ(w.obstacle_shape("crate"), nullptr);
  WorldEvent ok = on_robot;
  ok.shape = box(5, 5, 0.5, 0.5);
  EXPECT_TRUE(apply_event(w, ok));
  w.sync();
  EXPECT_NEAR(w.cast(Vec2d(3, 5), Vec2d(1, 0), 9, 0).range, 1.5, kRayTol);
  EXPECT_NEAR(w.nearest_static(Vec2d(3, 5), 0.25).clearance, 1.25, 1e-12);
  WorldEvent mv;
  mv.kind = WorldEvent::Kind::kMove;
  mv.obstacle = "crate";
  mv.to = Vec2d(3.4, 5);
  EXPECT_FALSE(apply_event(w, mv));  // the destination is on the robot
  mv.to = Vec2d(7, 5);
  EXPECT_TRUE(apply_event(w, mv));
  w.sync();
  EXPECT_NEAR(w.cast(Vec2d(3, 5), Vec2d(1, 0), 9, 0).range, 3.5, kRayTol);
  EXPECT_NEAR(w.nearest_static(Vec2d(3, 5), 0.25).clearance, 2.75, 1e-12);  // wall x = 0
  WorldEvent gone;
  gone.kind = WorldEvent::Kind::kDisappear;
  gone.obstacle = "crate";
  EXPECT_TRUE(apply_event(w, gone));
  w.sync();
  EXPECT_NEAR(w.cast(Vec2d(3, 5), Vec2d(1, 0), 9, 0).range, 7.0, kRayTol);
  EXPECT_EQ(w.obstacle_shape("crate"), nullptr);
}

TEST(WorldTest, ThousandRobotsWith360RaysScanWithoutError) {
  Scenario s;
  s.world_min = Vec2d(0, 0);
  s.world_max = Vec2d(100, 100);
  for (int i = 0; i < 1000; ++i) {
    s.robots.push_back(robot("r" + std::to_string(i), 2 + 3 * (i % 32), 2 + 3 * (i / 32), 0.1 * i));
  }
  World w(s);
  Scan scan;
  SensorSpec spec;
  long robot_hits = 0;
  for (int i = 0; i < 1000; ++i) {
    scan_robot(w, i, spec, nullptr, scan);
    ASSERT_EQ(scan.count, 360);
    for (int k = 0; k < scan.count; ++k) {
      const auto uk = static_cast<std::size_t>(k);
      ASSERT_FALSE(std::isnan(scan.range[uk]));
      robot_hits += scan.hit[uk] == vpf::HitClass::kRobot ? 1 : 0;
      if (scan.hit[uk] == vpf::HitClass::kRobot) {
        ASSERT_NE(scan.robot_id[uk], i);
      }
    }
  }
  EXPECT_GT(robot_hits, 50000);
}

}  // namespace
}  // namespace vpf::sim
