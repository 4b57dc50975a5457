// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
// The laws of the goal controller checked by their numbers (issue #17): a mutation pass found
// that the suite let these change unnoticed (the (1 - f_G) of the paper-sum heading law, the
// `closest` cluster mode, the APF's 1/c^2, the overflow's choice of clusters), so each test
// computes what the law says from method.md and compares.

#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <type_traits>
#include <vector>

#include <gtest/gtest.h>

#include <vpf/controller.hpp>

#include "scalar_names.hpp"
#include "test_world.hpp"

namespace vpf {
namespace {

using testing::scan_at;
using testing::Segment;

template <class T>
T tol() {
  return std::is_same_v<T, float> ? T(1e-4) : T(1e-9);
}

template <class T>
class LawsTyped : public ::testing::Test {};

TYPED_TEST_SUITE(LawsTyped, testing::Scalars, testing::ScalarNames);

// one step of a fresh controller at the origin, heading +x
template <class T>
Command<T> first_step(const Params<T>& p, const std::vector<Segment>& walls, const Vec2<T>& goal) {
  GoalController<T, 360> ctl(p);
  RayScan<T, 360> scan;
  scan_at(Pose2<T>{}, walls, {}, scan);
  Command<T> cmd;
  EXPECT_EQ(ctl.step(Pose2<T>{}, goal, scan, T(0.1), cmd), Status::kOk);
  return cmd;
}

// the goal 0.6 m away, 0.3 rad to the left: inside the slow-down length, and a turn below
// omega_max, so that neither clamp hides the factors
template <class T>
Vec2<T> near_goal(T rho, T bearing) {
  return Vec2<T>(rho * std::cos(bearing), rho * std::sin(bearing));
}

TYPED_TEST(LawsTyped, PaperSumHeadingLawIsSlowedNearTheGoal) {
  using T = TypeParam;
  Params<T> p = default_params<T>();
  p.omega_mode = OmegaMode::kPaperSum;
  const T rho = T(0.6), bearing = T(0.3);
  const Command<T> cmd = first_step(p, {}, near_goal(rho, bearing));
  // eq. 23 in free space: omega = k_h (1 - f_G) (bearing of the goal) / tau_h
  const T f_g = std::exp(-rho / p.rho_gr);
  EXPECT_NEAR(cmd.omega, p.k_h * (T(1) - f_g) * bearing / p.tau_h, tol<T>());
  ASSERT_LT(std::abs(cmd.omega), p.omega_max);
  // the resultant law turns at the full bearing: the factor is the paper-sum law's own
  p.omega_mode = OmegaMode::kResultant;
  EXPECT_NEAR(first_step(p, {}, near_goal(rho, bearing)).omega, p.k_h * bearing / p.tau_h,
              tol<T>());
}

TYPED_TEST(LawsTyped, MagnitudeSpeedLawInFreeSpace) {
  using T = TypeParam;
  Params<T> p = default_params<T>();
  const T rho = T(0.6), bearing = T(1.0);
  const T f_g = std::exp(-rho / p.rho_gr);
  const T a = p.k_a * p.v_max * (T(1) - f_g);  // |v_r| of the uniform flow, eq. 21
  // projection (default): v = v_r . heading
  EXPECT_NEAR(first_step(p, {}, near_goal(rho, bearing)).v, a * std::cos(bearing), tol<T>());
  // magnitude: v = min(v_max, |v_r|) while nothing is in a window
  p.speed_mode = SpeedMode::kMagnitude;
  EXPECT_NEAR(first_step(p, {}, near_goal(rho, bearing)).v, std::min(p.v_max, a), tol<T>());
}

TYPED_TEST(LawsTyped, MagnitudeSpeedLawFallsBackToProjectionNearAnObstacle) {
  using T = TypeParam;
  // a wall 0.5 m to the left: inside rho_OR, outside the front safety sector's slow band; the
  // goal 1 m away to the right, so that the projection is well below v_max and |v_r|
  const std::vector<Segment> wall = {{-3, 0.75, 3, 0.75}};
  Params<T> p = default_params<T>();
  const Vec2<T> goal = near_goal(T(1), T(-1.2));
  const Command<T> projection = first_step(p, wall, goal);
  ASSERT_LT(projection.v, T(0.8) * p.v_max);
  p.speed_mode = SpeedMode::kMagnitude;
  const Command<T> magnitude = first_step(p, wall, goal);
  EXPECT_NEAR(magnitude.v, projection.v, tol<T>());
  EXPECT_NEAR(magnitude.omega, projection.omega, tol<T>());
}

// Two parallel walls, the left one closer: two clusters. In `closest` mode only the left one
// acts, so the command is that of the left wall alone; summed (default), the right wall
// pushes too and the command differs.
TYPED_TEST(LawsTyped, ClosestModeUsesOnlyTheClosestCluster) {
  using T = TypeParam;
  const Segment left{-3, 0.6, 3, 0.6};       // clearance 0.35 m
  const Segment right{-3, -0.85, 3, -0.85};  // clearance 0.60 m
  const Vec2<T> goal(T(5), T(0.2));
  Params<T> p = default_params<T>();
  p.obstacle_mode = ObstacleMode::kClosest;
  const Command<T> both = first_step(p, {left, right}, goal);
  const Command<T> left_only = first_step(p, {left}, goal);
  const Command<T> right_only = first_step(p, {right}, goal);
  EXPECT_NEAR(both.v, left_only.v, tol<T>());
  EXPECT_NEAR(both.omega, left_only.omega, tol<T>());
  ASSERT_GT(std::abs(left_only.omega - right_only.omega), T(0.05)) << "the walls must differ";
  p.obstacle_mode = ObstacleMode::kAllClusters;
  EXPECT_GT(std::abs(first_step(p, {left, right}, goal).omega - left_only.omega), T(0.02));
}

// §6.1: head-on to a wall with the goal behind it, the APF robot stops where the FIRAS
// repulsion eta (1/c - 1/rho0) / c^2 balances the conic attraction k_att d* = v_max: about
// 0.25 m of clearance with the defaults (method.md: "the stop distance matches VP").
TYPED_TEST(LawsTyped, ApfStopsAtTheEquilibriumOfAttractionAndRepulsion) {
  using T = TypeParam;
  Params<T> p = default_params<T>();
  p.method = Method::kApf;
  const double eta = double(p.apf_eta), rho0 = double(p.apf_rho0), pull = double(p.v_max);
  // bisection: the repulsion falls monotonically from contact to rho0
  double lo = double(p.rho_floor), hi = rho0;
  for (int i = 0; i < 200; ++i) {
    const double c = 0.5 * (lo + hi);
    (eta * (1 / c - 1 / rho0) / (c * c) > pull ? lo : hi) = c;
  }
  const double c_eq = 0.5 * (lo + hi);
  ASSERT_NEAR(c_eq, 0.25, 0.01);
  GoalController<T, 360> ctl(p);
  std::vector<Segment> walls = testing::box_walls(-1, 11, -5, 5);
  walls.push_back({2, -3, 2, 3});
  const testing::RunResult r = testing::run_goal(ctl, Pose2<double>{0, 0, 0}, {6, 0}, walls, 30);
  EXPECT_FALSE(r.delivered);
  EXPECT_NEAR(2.0 - r.final_pose.x - double(p.radius), c_eq, 0.005);
  EXPECT_LT(r.moved_last_10s, 0.005);
}

// The safety layer given the rays' cached directions (issue #21) returns what it computes
// without them, bit for bit: random returns all round, some angles outside (-pi, pi] (whose
// direction it must not take from the cache), robot and static returns, no-return rays.
TYPED_TEST(LawsTyped, SafetyLayerGivesTheSameLimitWithCachedDirections) {
  using T = TypeParam;
  const Params<T> p = default_params<T>();
  testing::Lcg rng{2112};
  detail::RayDirections<T, 360> directions;
  for (int trial = 0; trial < 400; ++trial) {
    RayScan<T, 360> scan;
    // every fourth scan: one to three rays past +pi (valid up to 2 pi) that wrap to just
    // outside the front sector and hit within the body's corridor: only there does the limit
    // depend on the ray's direction (in the sector, r - radius is the smaller clearance)
    const bool past_pi = trial % 4 == 0;
    const int rays = past_pi ? 1 + trial % 3 : 1 + static_cast<int>(rng.u01() * 359);
    const T lo = past_pi ? T(2) * kPi<T> - T(1.2) : -kPi<T>;
    const T hi = past_pi ? T(2) * kPi<T> - T(1.06) : kPi<T>;
    for (int k = 0; k < rays; ++k) {
      const T a = lo + (hi - lo) * T(k + 1) / T(rays + 1) + T(0.01) * static_cast<T>(rng.u01());
      const double u = past_pi ? 1 : rng.u01();
      const T r = static_cast<T>(past_pi ? 0.26 + 0.03 * rng.u01() : 0.35 + 0.85 * rng.u01());
      const HitClass c =
          u < 0.2 ? HitClass::kNone : (u < 0.5 ? HitClass::kRobot : HitClass::kStatic);
      ASSERT_TRUE(
          scan.push_back(a, c == HitClass::kNone ? kInf<T> : r, c, c == HitClass::kRobot ? 1 : -1));
    }
    const T v = past_pi ? p.v_max : static_cast<T>(rng.u01()) * p.v_max;
    const T plain = detail::safety_limit(scan, p, v);
    const T cached = detail::safety_limit(scan, p, v, directions.of(scan));
    ASSERT_EQ(std::memcmp(&plain, &cached, sizeof(T)), 0) << "trial " << trial;
  }
}

// §2.6 safety layer: below c_stop a stop; in the band of c_slow above it the speed limit
// falls linearly to 10 % of v_max; beyond the band nothing changes.
TYPED_TEST(LawsTyped, SafetyLayerSlowBand) {
  using T = TypeParam;
  const Params<T> p = default_params<T>();
  auto limit_at = [&](double clearance) {
    RayScan<T, 360> scan;
    scan_at(Pose2<T>{}, {{0.25 + clearance, -2, 0.25 + clearance, 2}}, {}, scan);
    return detail::safety_limit(scan, p, p.v_max);
  };
  // the rays nearest straight ahead are 0.5 degrees off it: 3e-5 m more clearance
  const T eps = T(1e-4);
  EXPECT_NEAR(limit_at(0.2), p.v_max * (T(0.2) - p.c_stop) / p.c_slow, eps);
  EXPECT_NEAR(limit_at(0.1), p.v_max * (T(0.1) - p.c_stop) / p.c_slow, eps);
  EXPECT_NEAR(limit_at(0.06), T(0.1) * p.v_max, eps);  // the 10 % floor
  EXPECT_EQ(limit_at(0.04), T(0));
  EXPECT_EQ(limit_at(0.5), p.v_max);
}

// The arc of the turn (safety_arc, docs/method-extensions.md §6): a corner 70 degrees to the
// left at 0.036 m clearance is outside the front sector and the straight corridor, so turning
// left at 1 rad/s and 0.33 m/s is not slowed; on the arc the disc reaches it after 0.11 m,
// which the slow band limits to 0.4 (0.11 - 0.05) / 0.3. Turning right, or with the option
// off, nothing changes; on a wide arc the travel is the straight corridor's.
TYPED_TEST(LawsTyped, SafetyArcSeesTheCornerATurnDrivesInto) {
  using T = TypeParam;
  Params<T> p = default_params<T>();
  RayScan<T, 360> scan;
  scan.full_circle = true;
  scan.range_max = T(5);
  const T a = T(70) * kPi<T> / T(180);
  const T r = p.radius + T(0.036);
  ASSERT_TRUE(scan.push_back(a, r, HitClass::kStatic));
  const T v = T(0.33);
  const Vec2<T>* no_dir = nullptr;
  p.safety_arc = false;
  EXPECT_EQ(detail::safety_limit(scan, p, v, no_dir, T(1)), v);
  p.safety_arc = true;
  const T px = r * std::cos(a);
  const T py = r * std::sin(a);
  const T s = detail::arc_travel(px, py, v, T(1), p.radius);
  EXPECT_NEAR(s, T(0.113), T(2e-3));
  EXPECT_NEAR(detail::safety_limit(scan, p, v, no_dir, T(1)), p.v_max * (s - p.c_stop) / p.c_slow,
              T(1e-4));
  EXPECT_EQ(detail::safety_limit(scan, p, v, no_dir, T(-1)), v);
  EXPECT_EQ(detail::safety_limit(scan, p, v, no_dir, T(0)), v);
  // a wide arc (R = 400 m) meets a return 0.1 m left of the heading where the corridor does
  const T straight = T(0.5) - std::sqrt(p.radius * p.radius - T(0.01));
  EXPECT_NEAR(detail::arc_travel(T(0.5), T(0.1), T(0.4), T(1e-3), p.radius), straight, T(1e-3));
  // behind the robot, or beside it and clear of the circle: never reached
  EXPECT_TRUE(std::isinf(detail::arc_travel(T(-0.5), T(0.1), v, T(1), p.radius)));
  EXPECT_TRUE(std::isinf(detail::arc_travel(T(0), T(-0.4), v, T(1), p.radius)));
}

// Sliding along contact (docs/method-extensions.md §5.4): pressed against a face, the desired
// velocity loses its part into the nearest return within slide_clearance, and only that part;
// wedged into a corner, the second pass takes the part into the other face too. Nothing
// changes when the option is off, the face is beyond the band or the velocity leaves it.
TYPED_TEST(LawsTyped, SlideAlongContactTakesThePartIntoTheContactOnly) {
  using T = TypeParam;
  Params<T> p = default_params<T>();
  p.slide_clearance = T(0.1);
  const Pose2<T> pose{};
  auto slide = [&](const std::vector<Segment>& walls, const Vec2<T>& v, const Params<T>& q) {
    RayScan<T, 360> scan;
    scan_at(pose, walls, {}, scan);
    T c_static;
    T c_robot;
    detail::scan_clearances(scan, q.radius, c_static, c_robot);
    return detail::slide_along_contact<T, 360>(v, pose, scan, q, std::min(c_static, c_robot));
  };
  const std::vector<Segment> floor{{-3, -0.32, 3, -0.32}};  // 0.07 m below the disc
  const Vec2<T> into(T(-0.4), T(-0.2));                     // west by south-west: into it
  const Vec2<T> along = slide(floor, into, p);
  // the nearest ray is half a degree off the normal: a residue of 0.2 sin(0.5 deg) at most
  const T eps = T(4e-3);
  EXPECT_NEAR(along.y(), T(0), eps);
  EXPECT_NEAR(along.x(), T(-0.4), eps);
  const Vec2<T> away(T(-0.4), T(0.2));
  EXPECT_EQ(slide(floor, away, p), away);  // leaving the face: untouched
  Params<T> off = p;
  off.slide_clearance = T(0);
  EXPECT_EQ(slide(floor, into, off), into);
  EXPECT_EQ(slide({{-3, -0.45, 3, -0.45}}, into, p), into);  // 0.2 m: beyond the band
  // a corner: the floor and a wall 0.06 m to the west
  const std::vector<Segment> corner{{-3, -0.32, 3, -0.32}, {-0.31, -3, -0.31, 3}};
  const Vec2<T> wedged = slide(corner, into, p);
  EXPECT_LE(wedged.x(), T(0) + eps);
  EXPECT_NEAR(wedged.x(), T(0), eps);
  EXPECT_NEAR(wedged.y(), T(0), eps);
  // the corner with a velocity that has a way out along the wall (north): it keeps it
  const Vec2<T> out = slide(corner, Vec2<T>(T(-0.2), T(0.4)), p);
  EXPECT_NEAR(out.x(), T(0), eps);
  EXPECT_NEAR(out.y(), T(0.4), eps);
}

// The goal controller applies it: a robot 0.07 m above a long face, facing west, with its goal
// beyond the face to the south-west. With the obstacle gains at zero the sum is the attraction
// alone and points into the face: the plain law turns the robot down into it (south-west, at
// the full turn rate); sliding, the velocity runs along the face and the robot does not turn.
TYPED_TEST(LawsTyped, GoalControllerSlidesAlongAFaceItIsPressedAgainst) {
  using T = TypeParam;
  Params<T> p = default_params<T>();
  p.k_n = T(0);
  p.k_t = T(0);
  const Pose2<T> pose{T(0), T(0), T(kPi<double>)};  // facing west
  const Vec2<T> goal(T(-3), T(-4));
  auto first_omega = [&](const Params<T>& q) {
    GoalController<T, 360> ctl(q);
    RayScan<T, 360> scan;
    scan_at(pose, {{-6, -0.32, 6, -0.32}}, {}, scan);
    Command<T> cmd;
    EXPECT_EQ(ctl.step(pose, goal, scan, T(0.1), cmd), Status::kOk);
    return cmd.omega;
  };
  EXPECT_EQ(p.slide_clearance, T(0.1));  // the default
  const T sliding = first_omega(p);
  p.slide_clearance = T(0);
  const T plain = first_omega(p);
  // facing west, turning toward the face (south) is a positive turn
  EXPECT_EQ(plain, p.omega_max);
  EXPECT_LT(std::abs(sliding), T(0.02));
}

// Braking (issue #19): the command is the highest speed from which the drive, acting
// command_latency late and decelerating at a_brake, stops c_stop short of a return ahead:
// v (T_c + latency) + v^2 / (2 a_brake) = c - c_stop. A robot ahead closes from its side too,
// so each robot counts on half the gap; an ideal drive (a_brake = 0, no latency) is not
// limited beyond the slow band.
TYPED_TEST(LawsTyped, SafetyLayerBrakesWithTheDriveAndSharesTheGapWithARobot) {
  using T = TypeParam;
  Params<T> p = default_params<T>();
  p.v_max = T(1);  // faster than the braking curve at the distances below
  p.a_brake = T(1);
  p.command_latency = T(0.1);
  const double c = 0.6;  // beyond the slow band (c_stop + c_slow = 0.35)
  auto limit = [&](const Params<T>& q, bool robot) {
    RayScan<T, 360> scan;
    if (robot) {
      scan_at(Pose2<T>{}, {}, {{0.5 + c, 0, 0.25, 1}}, scan);  // a robot disc, id 1
    } else {
      scan_at(Pose2<T>{}, {{0.25 + c, -2, 0.25 + c, 2}}, {}, scan);
    }
    return detail::safety_limit(scan, q, q.v_max);
  };
  const T tau = p.control_period + p.command_latency;
  auto stops_within = [&](T v) {
    return v * tau + v * v / (T(2) * p.a_brake);
  };
  const T v_static = limit(p, false);
  const T v_robot = limit(p, true);
  EXPECT_NEAR(stops_within(v_static), T(c) - p.c_stop, T(1e-3));
  EXPECT_NEAR(stops_within(v_robot), T(0.5) * (T(c) - p.c_stop), T(1e-3));
  EXPECT_LT(v_robot, v_static);
  EXPECT_LT(v_static, p.v_max);
  Params<T> ideal = p;
  ideal.a_brake = T(0);
  ideal.command_latency = T(0);
  EXPECT_EQ(limit(ideal, false), p.v_max);
  EXPECT_EQ(limit(ideal, true), p.v_max);
}

// The final approach (issue #19): a goal just ahead and within eps_goal of the heading line is
// driven to straight (omega = 0), where the resultant law would turn toward it; one farther
// off the line is steered to as before.
TYPED_TEST(LawsTyped, GoalJustAheadOnTheLineIsReachedWithoutTurning) {
  using T = TypeParam;
  const Params<T> p = default_params<T>();
  const Command<T> on_line = first_step(p, {}, Vec2<T>(T(0.2), T(0.03)));
  EXPECT_EQ(on_line.omega, T(0));
  EXPECT_GT(on_line.v, T(0));
  const Command<T> off_line = first_step(p, {}, Vec2<T>(T(0.2), T(0.08)));
  EXPECT_GT(off_line.omega, T(0.1));
}

// Passing the goal on the final line within 2 eps_goal is an arrival: turning back would not
// bring a localised robot closer than its estimate jumps.
TYPED_TEST(LawsTyped, PassingTheGoalOnTheFinalLineIsAnArrival) {
  using T = TypeParam;
  const Params<T> p = default_params<T>();
  GoalController<T, 360> ctl(p);
  RayScan<T, 360> scan;
  scan_at(Pose2<T>{}, {}, {}, scan);
  const Vec2<T> goal(T(1), T(0.07));
  Command<T> cmd;
  // onto the line 4 cm off it; the estimate then jumps to 7 cm off (within 2 eps_goal: kept);
  // abeam of the goal, 7 cm from it, the robot has arrived
  ASSERT_EQ(ctl.step(Pose2<T>{T(0.8), T(0.03), T(0)}, goal, scan, T(0.1), cmd), Status::kOk);
  EXPECT_EQ(cmd.omega, T(0));
  EXPECT_EQ(ctl.step(Pose2<T>{T(0.9), T(0), T(0)}, goal, scan, T(0.1), cmd), Status::kOk);
  EXPECT_EQ(cmd.omega, T(0));
  EXPECT_EQ(ctl.step(Pose2<T>{T(1.001), T(0), T(0)}, goal, scan, T(0.1), cmd), Status::kDelivered);
  // a fresh controller that was never on the line does not count passing as arriving
  GoalController<T, 360> fresh(p);
  EXPECT_EQ(fresh.step(Pose2<T>{T(1.001), T(0), T(0)}, goal, scan, T(0.1), cmd), Status::kOk);
}

// The turn in flight (issue #19): with a command latency the heading law steers from the
// heading the robot will have when the command acts, so after a turn command it asks for less.
TYPED_TEST(LawsTyped, HeadingLawCountsTheTurnStillInFlight) {
  using T = TypeParam;
  Params<T> p = default_params<T>();
  p.command_latency = T(0.1);
  auto second_omega = [&](const Params<T>& q) {
    GoalController<T, 360> ctl(q);
    RayScan<T, 360> scan;
    scan_at(Pose2<T>{}, {}, {}, scan);
    Command<T> cmd;
    const Vec2<T> goal(T(0), T(3));  // to the left: full turn rate
    (void)ctl.step(Pose2<T>{}, goal, scan, T(0.1), cmd);
    EXPECT_EQ(cmd.omega, q.omega_max);
    (void)ctl.step(Pose2<T>{T(0), T(0), T(1.2)}, goal, scan, T(0.1), cmd);
    return cmd.omega;
  };
  Params<T> no_latency = p;
  no_latency.command_latency = T(0);
  const T dth = T(kPi<double> / 2 - 1.2);
  EXPECT_NEAR(second_omega(no_latency), p.k_h * dth / p.tau_h, tol<T>() * 10);
  EXPECT_NEAR(second_omega(p), p.k_h * (dth - p.omega_max * T(0.1)) / p.tau_h, tol<T>() * 10);
}

// ---- clusters (§2.2-2.4) ----

template <class T>
using Field = detail::ObstacleField<T, 360, 32>;

template <class T>
using FieldWork = detail::FieldScratch<T, 360, 32>;

template <class T>
detail::ObstacleTerm<T> field_step(Field<T>& f, FieldWork<T>& ws, const std::vector<Segment>& walls,
                                   const Vec2<T>& g_ref, const Params<T>& p) {
  RayScan<T, 360> scan;
  scan_at(Pose2<T>{}, walls, {}, scan);
  // a robot alone: nobody to meet
  return f.update(Pose2<T>{}, scan, g_ref, detail::resolve_sign_rule(p.vortex_sign, false), p,
                  p.k_n, p.k_t, T(0.1), ws);
}

// A wall ahead, N = (-1, 0): the goal side decides a new cluster's sign (tau = R(pi/2) N . g).
// Once latched the sign stays whatever the goal does, also through a tick with nothing in the
// window, and is chosen anew only after the engagement is released (release_time beyond
// release_factor rho_OR).
TYPED_TEST(LawsTyped, SignLatchHoldsThroughAnEmptyWindowUntilRelease) {
  using T = TypeParam;
  const Params<T> p = default_params<T>();
  const std::vector<Segment> wall = {{0.75, -1.5, 0.75, 1.5}};
  const Vec2<T> up(T(0.6), T(0.8)), down(T(0.6), T(-0.8));
  auto ws = std::make_unique<FieldWork<T>>();  // one for both fields, as a worker's
  Field<T> fresh;
  ASSERT_EQ(field_step(fresh, *ws, wall, down, p).clusters, 1);
  const std::int8_t down_sign = fresh.clusters(*ws).cluster(0).sign;
  Field<T> f;
  ASSERT_EQ(field_step(f, *ws, wall, up, p).clusters, 1);
  const std::int8_t latched = f.clusters(*ws).cluster(0).sign;
  ASSERT_NE(latched, down_sign) << "the two goals must choose different signs";
  (void)field_step(f, *ws, wall, down, p);
  EXPECT_EQ(f.clusters(*ws).cluster(0).sign, latched) << "latched against the goal";
  (void)field_step(f, *ws, {}, down, p);  // one tick with an empty window
  ASSERT_TRUE(f.engaged());
  (void)field_step(f, *ws, wall, down, p);
  EXPECT_EQ(f.clusters(*ws).cluster(0).sign, latched) << "the latch survives an empty window";
  for (int k = 0; k < 12; ++k) {  // 1.2 s with nothing in sight: released
    (void)field_step(f, *ws, {}, down, p);
  }
  EXPECT_FALSE(f.engaged());
  (void)field_step(f, *ws, wall, down, p);
  EXPECT_EQ(f.clusters(*ws).cluster(0).sign, down_sign)
      << "after release the goal side decides again";
}

// §2.2 step 2b: rays through a gap narrower than d_link split a face into two clusters whose
// tangents point into the gap; gap closing merges them. A wider gap stays two clusters.
TYPED_TEST(LawsTyped, GapClosingMergesFacesAcrossANarrowGapOnly) {
  using T = TypeParam;
  auto clusters = [](double half_gap, bool gap_close) {
    Params<T> p = default_params<T>();
    p.gap_close = gap_close;
    Field<T> f;
    auto ws = std::make_unique<FieldWork<T>>();
    const std::vector<Segment> faces = {{0.7, -1.0, 0.7, -half_gap}, {0.7, half_gap, 0.7, 1.0}};
    return field_step(f, *ws, faces, Vec2<T>(T(1), T(0)), p).clusters;
  };
  EXPECT_EQ(clusters(0.15, false), 2);
  EXPECT_EQ(clusters(0.15, true), 1);
  EXPECT_EQ(clusters(0.4, true), 2);
}

}  // namespace
}  // namespace vpf

namespace vpf {
namespace {

// The safety layer skips the sin and cos of a return that cannot be in the forward corridor
// (issue #21). The skip must never drop a return that is in it: over a grid of angles (dense
// near +-pi/2 and near the corridor's edge asin(radius / r)) and ranges, in float and double.
TYPED_TEST(LawsTyped, CorridorPrefilterNeverSkipsAReturnInTheCorridor) {
  using T = TypeParam;
  int in_corridor = 0, skipped = 0;
  for (const double radius : {0.05, 0.25, 0.5}) {
    for (int i = 0; i <= 400; ++i) {
      const double r = 6.0 * i / 400.0;
      std::vector<double> angles;
      for (int k = -2000; k <= 2000; ++k) {
        angles.push_back(3.14159265358979 * k / 2000.0);
      }
      for (const double base : {1.5707963267948966, r > radius ? std::asin(radius / r) : 1.0}) {
        for (int k = -50; k <= 50; ++k) {
          angles.push_back(base + k * 1e-7);
          angles.push_back(-base + k * 1e-7);
        }
      }
      for (const double a : angles) {
        const T ta = T(a), tr = T(r), trad = T(radius);
        const T px = tr * std::cos(ta), py = tr * std::sin(ta);
        const bool inside = px > T(0) && py * py < trad * trad;
        const bool may = detail::may_enter_corridor(ta, tr, trad);
        in_corridor += inside ? 1 : 0;
        skipped += may ? 0 : 1;
        ASSERT_TRUE(may || !inside) << "a " << a << " r " << r << " radius " << radius;
      }
    }
  }
  EXPECT_GT(in_corridor, 1000);
  EXPECT_GT(skipped, in_corridor);  // and it does skip most returns
}

}  // namespace
}  // namespace vpf
