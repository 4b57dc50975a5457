// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
// The local-planner baselines of the head-to-head (issue #23), each by its defining behaviour:
// DWA never picks an arc that touches a scan point within its horizon and stays inside its
// dynamic window; VFH+ takes the valley nearest the goal, the goal itself in a wide one, and
// keeps a sector between its thresholds as it was; ORCA's program finds the best velocity its
// half-planes allow and keeps two robots on a head-on course apart; a follower drives to its
// slot point.

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <type_traits>
#include <vector>

#include <gtest/gtest.h>

#include <vpf/controller.hpp>
#include <vpf/kinematics.hpp>

#include "scalar_names.hpp"
#include "test_world.hpp"

namespace vpf {
namespace {

using testing::Disc;
using testing::scan_at;
using testing::Segment;

template <class T>
class BaselinesTyped : public ::testing::Test {};

TYPED_TEST_SUITE(BaselinesTyped, testing::Scalars, testing::ScalarNames);

// the smallest distance from the scan's returns to the disc centre travelling the arc (v, w)
// from the origin for `length` metres, by 1 mm steps
template <class T, int N>
double arc_clearance(const RayScan<T, N>& scan, double v, double w, double length) {
  double best = std::numeric_limits<double>::infinity();
  const int steps = static_cast<int>(length / 1e-3) + 1;
  for (int i = 0; i <= steps; ++i) {
    const double t = (v > 0 ? length / v : 0.0) * i / steps;
    const Pose2<double> at = integrate_unicycle(Pose2<double>{}, Command<double>{v, w}, t);
    for (int k = 0; k < scan.count; ++k) {
      const double r = double(scan.range[static_cast<std::size_t>(k)]);
      if (!std::isfinite(r)) {
        continue;
      }
      const double a = double(scan.angle[static_cast<std::size_t>(k)]);
      best = std::min(best, std::hypot(r * std::cos(a) - at.x, r * std::sin(a) - at.y));
    }
  }
  return best;
}

TYPED_TEST(BaselinesTyped, FreeArcLengthIsWhereTheDiscFirstTouchesThePoint) {
  using T = TypeParam;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  int touching = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const double v = 0.05 + std::abs(u(rng)) / 3, w = u(rng);
    const Vec2<T> q(T(u(rng)), T(u(rng)));
    const double r = 0.3;
    const double l = double(detail::free_arc_length(T(v), T(w), q, T(r)));
    // march along the arc (a full turn, or 4 m straight) to the first touch
    const double span = std::abs(w) > 1e-3 ? 2 * kPi<double> * v / std::abs(w) : 4.0;
    double first = std::numeric_limits<double>::infinity();
    for (double s = 0; s <= span; s += 1e-4) {
      const Pose2<double> at = integrate_unicycle(Pose2<double>{}, Command<double>{v, w}, s / v);
      if (std::hypot(double(q.x()) - at.x, double(q.y()) - at.y) < r) {
        first = s;
        break;
      }
    }
    SCOPED_TRACE(::testing::Message() << "v " << v << " w " << w << " q " << q.transpose());
    if (std::isinf(first)) {
      EXPECT_TRUE(l > span - 1e-3) << l;  // beyond the marched span, or never
    } else {
      ++touching;
      EXPECT_NEAR(l, first, (std::is_same_v<T, float> ? 2e-3 : 2e-4));
    }
  }
  EXPECT_GT(touching, 30);  // the trials met the point often enough to mean something
}

TYPED_TEST(BaselinesTyped, DwaNeverPicksAnArcThatTouchesAReturnWithinItsHorizon) {
  using T = TypeParam;
  Params<T> p = default_params<T>();
  p.method = Method::kDwa;
  p.c_slow = T(0);  // the safety layer may stop the robot but does not bend its arc
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  int moving = 0;
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<Disc> discs;
    for (int i = 0; i < 12; ++i) {
      const double x = u(rng), y = u(rng);
      if (std::hypot(x, y) > 0.7) {
        discs.push_back(Disc{x, y, 0.1, -1});
      }
    }
    std::vector<Segment> walls = {{0.9, -0.3 + u(rng) / 4, 0.9, 0.5 + u(rng) / 4}};
    RayScan<T, 360> scan;
    scan_at(Pose2<T>{}, walls, discs, scan, 180);
    for (int k = 0; k < scan.count; ++k) {
      scan.hit[static_cast<std::size_t>(k)] = std::isfinite(scan.range[static_cast<std::size_t>(k)])
                                                  ? HitClass::kStatic
                                                  : HitClass::kNone;
    }
    GoalController<T, 360> ctl(p);
    Command<T> cmd;
    const Vec2<T> goal(T(3 + u(rng)), T(u(rng)));
    ASSERT_EQ(ctl.step(Pose2<T>{}, goal, scan, T(0.1), cmd), Status::kOk);
    if (cmd.v > T(0)) {
      ++moving;
      const double length = double(cmd.v) * double(p.dwa_horizon);
      EXPECT_GE(arc_clearance(scan, double(cmd.v), double(cmd.omega), length),
                double(p.radius + p.c_stop) - 1e-3)
          << "trial " << trial << ": v " << cmd.v << " omega " << cmd.omega;
    }
  }
  EXPECT_GT(moving, 100);  // most scenes leave an arc free: the check was exercised
}

TYPED_TEST(BaselinesTyped, DwaStaysInsideTheDynamicWindowOfTheDrive) {
  using T = TypeParam;
  Params<T> p = default_params<T>();
  p.method = Method::kDwa;
  p.a_brake = T(0.5);
  p.turn_accel = T(2);
  GoalController<T, 360> ctl(p);
  RayScan<T, 360> scan;
  scan_at(Pose2<T>{}, {}, {}, scan, 180);
  Command<T> last{}, cmd;
  Pose2<double> pose{};
  const Vec2<T> goal(T(0), T(8));  // to the left: a turn and a run-up
  for (int tick = 0; tick < 40; ++tick) {
    const Pose2<T> pt{T(pose.x), T(pose.y), T(pose.theta)};
    ASSERT_EQ(ctl.step(pt, goal, scan, T(0.1), cmd), Status::kOk);
    EXPECT_LE(std::abs(double(cmd.v - last.v)), 0.05 + 1e-5) << tick;
    EXPECT_LE(std::abs(double(cmd.omega - last.omega)), 0.2 + 1e-5) << tick;
    pose = integrate_unicycle(pose, Command<double>{double(cmd.v), double(cmd.omega)}, 0.1);
    last = cmd;
  }
  EXPECT_GT(double(cmd.v), 0.3);                                 // it got up to speed
  EXPECT_LT(std::abs(wrap(pose.theta - kPi<double> / 2)), 0.3);  // and turned to the goal
}

// a ring of returns at `range` with the given open angular windows (degrees, robot frame)
template <class T>
RayScan<T, 360> ring(double range, const std::vector<std::pair<double, double>>& gaps) {
  RayScan<T, 360> scan;
  scan.full_circle = true;
  scan.range_max = T(5);
  for (int k = 0; k < 180; ++k) {
    const double a = -180 + (k + 0.5) * 2;
    bool open = false;
    for (const auto& g : gaps) {
      open = open || (a > g.first && a < g.second);
    }
    (void)scan.push_back(T(a * kPi<double> / 180),
                         open ? std::numeric_limits<T>::infinity() : T(range),
                         open ? HitClass::kNone : HitClass::kStatic);
  }
  return scan;
}

template <class T>
double chosen_degrees(const std::vector<std::pair<double, double>>& gaps, double goal_deg) {
  detail::VfhPlus<T> vfh;
  vfh.reset();
  Mode mode = Mode::kFree;
  const Vec2<T> goal(T(5 * std::cos(goal_deg * kPi<double> / 180)),
                     T(5 * std::sin(goal_deg * kPi<double> / 180)));
  (void)vfh.command(Pose2<T>{}, goal, ring<T>(0.9, gaps), T(0), default_params<T>(), mode);
  return double(vfh.chosen_direction()) * 180 / kPi<double>;
}

TYPED_TEST(BaselinesTyped, VfhTakesTheValleyNearestTheGoal) {
  using T = TypeParam;
  // two openings of 60 degrees in a ring at 0.9 m: the enlargement (19.5 degrees) leaves each
  // a narrow valley of 5 sectors, and its centre is the candidate
  const std::vector<std::pair<double, double>> gaps = {{30, 90}, {-90, -30}};
  EXPECT_NEAR(chosen_degrees<T>(gaps, 45), 60, 5.1);
  EXPECT_NEAR(chosen_degrees<T>(gaps, -40), -60, 5.1);
  EXPECT_NEAR(chosen_degrees<T>(gaps, 170), 60, 5.1);  // behind: the nearer one, by heading
}

TYPED_TEST(BaselinesTyped, VfhTakesTheGoalDirectionInAWideValley) {
  using T = TypeParam;
  const std::vector<std::pair<double, double>> wide = {{-100, 100}};  // ~165 free degrees
  EXPECT_NEAR(chosen_degrees<T>(wide, 20), 20, 2.6);
  EXPECT_NEAR(chosen_degrees<T>(wide, -35), -35, 2.6);
  // a goal beyond the valley's usable part: its edge, half a wide valley in
  const double edge = chosen_degrees<T>(wide, 150);
  EXPECT_GT(edge, 20);
  EXPECT_LT(edge, 100 - 17);
}

TYPED_TEST(BaselinesTyped, VfhKeepsASectorBetweenItsThresholdsAsItWas) {
  using T = TypeParam;
  const Params<T> p = default_params<T>();
  // one return straight ahead: 180 rays cover 2 of a sector's 5 degrees, so its density is
  // 0.4 (1 - (d / 2 m)^2): 0.375 at 0.5 m (blocked), 0.256 at 1.2 m (between), 0.144 at 1.6 m
  auto single = [](double d) {
    RayScan<T, 360> scan;
    scan.full_circle = true;
    scan.range_max = T(5);
    for (int k = 0; k < 180; ++k) {
      const bool hit = k == 90;
      (void)scan.push_back(T((-180 + k * 2) * kPi<double> / 180),
                           hit ? T(d) : std::numeric_limits<T>::infinity(),
                           hit ? HitClass::kStatic : HitClass::kNone);
    }
    return scan;
  };
  const Vec2<T> goal(T(5), T(0));
  Mode mode = Mode::kFree;
  detail::VfhPlus<T> warm;
  warm.reset();
  (void)warm.command(Pose2<T>{}, goal, single(0.5), T(0), p, mode);
  EXPECT_NEAR(double(warm.primary()[0]), 0.375, 1e-5);
  EXPECT_TRUE(warm.blocked()[0]);
  (void)warm.command(Pose2<T>{}, goal, single(1.2), T(0), p, mode);
  EXPECT_NEAR(double(warm.primary()[0]), 0.256, 1e-5);
  EXPECT_TRUE(warm.blocked()[0]);                              // between the thresholds: as it was
  EXPECT_GT(std::abs(double(warm.chosen_direction())), 0.05);  // so it steers past
  detail::VfhPlus<T> cold;
  cold.reset();
  (void)cold.command(Pose2<T>{}, goal, single(1.2), T(0), p, mode);
  EXPECT_FALSE(cold.blocked()[0]);  // as it was: free
  EXPECT_NEAR(double(cold.chosen_direction()), 0.0, 1e-6);
  (void)warm.command(Pose2<T>{}, goal, single(1.6), T(0), p, mode);
  EXPECT_FALSE(warm.blocked()[0]);  // below the low threshold: free again
}

TYPED_TEST(BaselinesTyped, EveryBaselineReachesAGoalPastAWall) {
  using T = TypeParam;
  for (const Method m : {Method::kDwa, Method::kVfh}) {
    SCOPED_TRACE(static_cast<int>(m));
    Params<T> p = default_params<T>();
    p.method = m;
    p.escape = false;
    GoalController<T, 360> ctl(p);
    // a wall across the straight line, open on both ends
    const std::vector<Segment> walls = {{3, -1, 3, 1}};
    const testing::RunResult r =
        testing::run_goal(ctl, Pose2<double>{0, 0.1, 0}, Vec2<double>(6, 0), walls, 60);
    EXPECT_TRUE(r.delivered) << r.final_pose.x << " " << r.final_pose.y << " " << r.final_pose.theta
                             << " moved " << r.moved_last_10s;
    EXPECT_GT(r.min_clearance, 0.0);
  }
}

// ORCA avoids collisions; it does not plan: its best velocity against a wall across the way is
// to stop in front of it (the README's wall row)
TYPED_TEST(BaselinesTyped, OrcaStopsInFrontOfAWallAcrossItsWay) {
  using T = TypeParam;
  Params<T> p = default_params<T>();
  p.method = Method::kOrca;
  p.escape = false;
  GoalController<T, 360> ctl(p);
  const std::vector<Segment> walls = {{3, -1, 3, 1}};
  const testing::RunResult r =
      testing::run_goal(ctl, Pose2<double>{0, 0.1, 0}, Vec2<double>(6, 0), walls, 60);
  EXPECT_FALSE(r.delivered);
  EXPECT_LT(r.final_pose.x, 3.0 - 0.25);
  EXPECT_GT(r.final_pose.x, 2.0);  // it drove up to it
  EXPECT_GT(r.min_clearance, double(p.c_stop));
  EXPECT_LT(r.moved_last_10s, 0.01);
}

TYPED_TEST(BaselinesTyped, ALocalPlannerFollowerDrivesToItsSlotPoint) {
  using T = TypeParam;
  for (const Method m : {Method::kDwa, Method::kVfh, Method::kOrca}) {
    SCOPED_TRACE(static_cast<int>(m));
    Params<T> p = default_follower_params<T>();
    p.method = m;
    FollowerController<T, 360> ctl(p);
    FormationSlot<T> slot;
    slot.range = T(1);
    slot.bearing = kPi<T>;  // straight behind
    Pose2<double> leader{2, 0, 0}, follower{0, 1, 0};
    RayScan<T, 360> scan;
    double slot_error = 0;
    for (int tick = 0; tick < 300; ++tick) {
      const double t = 0.1 * tick;
      leader = integrate_unicycle(leader, Command<double>{t < 15 ? 0.2 : 0.0, 0.0}, 0.1);
      const Pose2<T> pf{T(follower.x), T(follower.y), T(follower.theta)};
      scan_at(pf, {}, {Disc{leader.x, leader.y, 0.25, 1}}, scan, 180);
      LeaderObservation<T> z;
      z.visible = true;
      z.robot_id = 1;
      z.range = T(std::hypot(leader.x - follower.x, leader.y - follower.y));
      z.bearing =
          T(wrap(std::atan2(leader.y - follower.y, leader.x - follower.x) - follower.theta));
      Command<T> cmd;
      const Status s = ctl.step(pf, z, slot, scan, T(0.1), cmd);
      ASSERT_TRUE(s == Status::kOk || s == Status::kLeaderUnknown) << static_cast<int>(s);
      follower =
          integrate_unicycle(follower, Command<double>{double(cmd.v), double(cmd.omega)}, 0.1);
      // the slot point of the robot centre: 1 m behind the leader, less the offset point
      const double sx = leader.x - 1.0 - double(p.offset_d), sy = leader.y;
      slot_error = std::hypot(follower.x - sx, follower.y - sy);
    }
    EXPECT_LT(slot_error, 0.25);  // standing at its slot behind the stopped leader
  }
}

TYPED_TEST(BaselinesTyped, OrcaProgramFindsTheNearestVelocityItsHalfPlanesAllow) {
  using T = TypeParam;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double radius = 0.4;
  int moved = 0;
  for (int trial = 0; trial < 200; ++trial) {
    // half-planes that all hold at 0: the program is feasible
    detail::OrcaLines<T> lines;
    lines.count = 1 + trial % 6;
    for (int i = 0; i < lines.count; ++i) {
      const double a = kPi<double> * u(rng), off = 0.3 * std::abs(u(rng));
      auto& l = lines.line[static_cast<std::size_t>(i)];
      l.direction = Vec2<T>(T(std::cos(a)), T(std::sin(a)));
      // the point `off` to the right of the line's normal side: 0 lies on the left
      l.point = T(off) * Vec2<T>(l.direction.y(), -l.direction.x());
    }
    const Vec2<T> pref(T(0.6 * u(rng)), T(0.6 * u(rng)));
    const Vec2<T> x = detail::orca_velocity(lines, T(radius), pref);
    const double tol = std::is_same_v<T, float> ? 1e-4 : 1e-9;
    ASSERT_LE(double(x.norm()), radius + tol);
    for (int i = 0; i < lines.count; ++i) {
      ASSERT_LE(double(detail::orca_violation(lines.line[static_cast<std::size_t>(i)], x)), tol);
    }
    // no allowed velocity on a 4 mm grid is nearer the preferred one
    const double got = double((x - pref).norm());
    moved += got > 1e-3 ? 1 : 0;
    for (double vx = -radius; vx <= radius; vx += 0.004) {
      for (double vy = -radius; vy <= radius; vy += 0.004) {
        const Vec2<T> c{T(vx), T(vy)};
        bool ok = std::hypot(vx, vy) <= radius;
        for (int i = 0; i < lines.count && ok; ++i) {
          ok = detail::orca_violation(lines.line[static_cast<std::size_t>(i)], c) <= T(0);
        }
        if (ok) {
          ASSERT_GE(double((c - pref).norm()), got - 1e-3) << "trial " << trial;
        }
      }
    }
  }
  EXPECT_GT(moved, 50);  // most trials had to leave the preferred velocity
}

TYPED_TEST(BaselinesTyped, OrcaKeepsTwoRobotsOnAHeadOnCourseApart) {
  using T = TypeParam;
  for (const bool labelled : {true, false}) {
    SCOPED_TRACE(labelled ? "labelled scan" : "unlabelled scan");
    Params<T> p = default_params<T>();
    p.method = Method::kOrca;
    p.escape = false;
    GoalController<T, 360> a(p), b(p);
    Pose2<double> pa{0, 0, 0}, pb{6, 0, kPi<double>};
    Command<double> ca, cb;
    const Vec2<T> goal_a(T(6), T(0)), goal_b(T(0), T(0));
    bool done_a = false, done_b = false;
    double closest = std::numeric_limits<double>::infinity();
    RayScan<T, 360> scan;
    for (int tick = 0; tick < 600 && !(done_a && done_b); ++tick) {
      // each is told of the other as it is now (its radio), and sees it in its scan
      const auto state = [](int id, const Pose2<double>& q, const Command<double>& c) {
        NeighbourState<T> s;
        s.id = id;
        s.position = Vec2<T>(T(q.x), T(q.y));
        s.velocity = T(c.v) * unit(T(q.theta));
        s.radius = T(0.25);
        return s;
      };
      const NeighbourState<T> sa = state(1, pa, ca), sb = state(2, pb, cb);
      const auto step = [&](GoalController<T, 360>& ctl, const Pose2<double>& q,
                            const Pose2<double>& other, int other_id, const NeighbourState<T>& s,
                            const Vec2<T>& goal, bool& done, Command<double>& c) {
        const Pose2<T> qt{T(q.x), T(q.y), T(q.theta)};
        scan_at(qt, {}, {Disc{other.x, other.y, 0.25, other_id}}, scan, 360);
        if (!labelled) {
          for (int k = 0; k < scan.count; ++k) {
            if (scan.hit[static_cast<std::size_t>(k)] == HitClass::kRobot) {
              scan.hit[static_cast<std::size_t>(k)] = HitClass::kStatic;
              scan.robot_id[static_cast<std::size_t>(k)] = -1;
            }
          }
        }
        Command<T> cmd;
        const Status st = ctl.step(qt, goal, scan, Neighbours<T>{&s, 1}, T(0.1), cmd);
        done = done || st == Status::kDelivered;
        c = Command<double>{double(cmd.v), double(cmd.omega)};
      };
      step(a, pa, pb, 2, sb, goal_a, done_a, ca);
      step(b, pb, pa, 1, sa, goal_b, done_b, cb);
      pa = integrate_unicycle(pa, ca, 0.1);
      pb = integrate_unicycle(pb, cb, 0.1);
      closest = std::min(closest, std::hypot(pa.x - pb.x, pa.y - pb.y));
    }
    EXPECT_TRUE(done_a && done_b) << pa.x << " " << pa.y << " / " << pb.x << " " << pb.y;
    EXPECT_GT(closest, 0.5);  // never touched: two radii of 0.25 m
    EXPECT_LT(closest, 1.0);  // and it did not just keep far away
  }
}

// A pillar beside the robot already within the margin (its face 0.31 m from the centre, less
// than r + c_stop + orca_margin = 0.35 m) must not make ORCA forget the robot coming head-on:
// it steps aside to the other side (before, the pillar's infeasible half-plane made the program
// drop the neighbour's, and it kept its way)
TYPED_TEST(BaselinesTyped, OrcaGivesWayToARobotWithAPillarWithinItsMargin) {
  using T = TypeParam;
  Params<T> p = default_params<T>();
  p.method = Method::kOrca;
  RayScan<T, 360> scan;
  scan_at(Pose2<T>{}, {}, {Disc{0, 0.34, 0.03, 99}}, scan, 360);  // id 99: no neighbour's
  const NeighbourState<T> oncoming{7, Vec2<T>(T(1.2), T(0)), Vec2<T>(T(-0.4), T(0)), T(0.25)};
  const Vec2<T> goal(T(4), T(0));
  const Command<T> last{T(0.4), T(0)};
  Mode mode = Mode::kFree;
  Vec2<T> alone, told;
  (void)detail::orca_command(Pose2<T>{}, goal, scan, Neighbours<T>{}, last, p, mode, &alone);
  (void)detail::orca_command(Pose2<T>{}, goal, scan, Neighbours<T>{&oncoming, 1}, last, p, mode,
                             &told);
  EXPECT_GT(double(alone.x()), 0.35) << "the pillar beside does not hold it back";
  EXPECT_GT(double((told - alone).norm()), 0.1) << "it kept its way: " << told.transpose();
  EXPECT_LT(double(told.y()), -0.05)
      << "it steps aside, away from the pillar: " << told.transpose();
  EXPECT_EQ(mode, Mode::kAvoid);
}

TYPED_TEST(BaselinesTyped, OrcaGoesStraightWithNothingAround) {
  using T = TypeParam;
  Params<T> p = default_params<T>();
  p.method = Method::kOrca;
  Mode mode = Mode::kFree;
  RayScan<T, 360> scan;
  scan_at(Pose2<T>{}, {}, {}, scan, 360);
  Vec2<T> chosen;
  const Command<T> cmd =
      detail::orca_command(Pose2<T>{}, Vec2<T>(T(5), T(0)), scan, Neighbours<T>{},
                           Command<T>{T(0.4), T(0)}, p, mode, &chosen);
  EXPECT_NEAR(double(chosen.x()), double(p.v_max) * (1 - std::exp(-5 / double(p.rho_gr))), 1e-5);
  EXPECT_NEAR(double(chosen.y()), 0.0, 1e-6);
  EXPECT_NEAR(double(cmd.omega), 0.0, 1e-6);
  EXPECT_EQ(mode, Mode::kFree);
}

}  // namespace
}  // namespace vpf
