// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include <vpf/controller.hpp>

#include "scalar_names.hpp"
#include "test_world.hpp"

namespace vpf {
namespace {

using testing::box_walls;
using testing::run_goal;
using testing::scan_at;
using testing::Segment;
using testing::trap;

template <class T>
class ControllerTyped : public ::testing::Test {};

TYPED_TEST_SUITE(ControllerTyped, testing::Scalars, testing::ScalarNames);

template <class T>
T tol() {
  return std::is_same_v<T, float> ? T(1e-4) : T(1e-9);
}

TYPED_TEST(ControllerTyped, FreeSpaceDrivesStraightAtCruiseAndSlowsNearGoal) {
  using T = TypeParam;
  GoalController<T, 360> ctl;
  RayScan<T, 360> empty;
  scan_at(Pose2<T>{}, {}, {}, empty);  // no walls: every ray is +inf
  Command<T> cmd;
  // far from the goal and facing it: v = v_max (1 - e^{-rho/rho_GR}), no turn
  ASSERT_EQ(ctl.step(Pose2<T>{}, Vec2<T>(T(10), T(0)), empty, T(0.1), cmd), Status::kOk);
  EXPECT_NEAR(cmd.v, T(0.4) * (T(1) - std::exp(T(-20))), tol<T>());
  EXPECT_NEAR(cmd.omega, T(0), tol<T>());
  EXPECT_EQ(ctl.info().mode, Mode::kFree);
  // at rho = rho_GR the speed is 63 % of cruise
  ctl.reset();
  ASSERT_EQ(ctl.step(Pose2<T>{}, Vec2<T>(T(0.5), T(0)), empty, T(0.1), cmd), Status::kOk);
  EXPECT_NEAR(cmd.v, T(0.4) * (T(1) - std::exp(T(-1))), tol<T>());
}

TYPED_TEST(ControllerTyped, FreeSpaceRunStopsWithinGoalTolerance) {
  using T = TypeParam;
  GoalController<T, 360> ctl;
  const auto res = run_goal(ctl, Pose2<double>{0, 0, 0}, Vec2<double>(4, 0), {}, 60);
  ASSERT_TRUE(res.delivered);
  EXPECT_LT(std::hypot(res.final_pose.x - 4, res.final_pose.y), 0.05);
  // 4 m at 0.4 m/s is 10 s; the exponential approach adds a few time constants (1.25 s each)
  EXPECT_GT(res.time, 10.0);
  EXPECT_LT(res.time, 20.0);
  // delivered is latched: a later step keeps the stop even off the goal
  RayScan<T, 360> empty;
  Command<T> cmd{T(1), T(1)};
  EXPECT_EQ(ctl.step(Pose2<T>{}, Vec2<T>(T(4), T(0)), empty, T(0.1), cmd), Status::kDelivered);
  EXPECT_EQ(cmd.v, T(0));
  EXPECT_EQ(cmd.omega, T(0));
}

TYPED_TEST(ControllerTyped, TurnsTowardGoalBehind) {
  using T = TypeParam;
  GoalController<T, 360> ctl;
  RayScan<T, 360> empty;
  scan_at(Pose2<T>{}, {}, {}, empty);
  Command<T> cmd;
  ASSERT_EQ(ctl.step(Pose2<T>{}, Vec2<T>(T(0), T(5)), empty, T(0.1), cmd), Status::kOk);
  EXPECT_NEAR(cmd.v, T(0), tol<T>());      // goal at 90 degrees: no forward component
  EXPECT_NEAR(cmd.omega, T(1), tol<T>());  // k_h (pi/2) / tau_h saturates at omega_max
}

// mirroring the world about the heading mirrors the command, except on an exact tie
TYPED_TEST(ControllerTyped, MirrorSymmetricScanMirrorsCommandOutsideTie) {
  using T = TypeParam;
  const std::vector<Segment> wall = {{1.2, -1.0, 1.2, 1.5}};
  const std::vector<Segment> mirrored = {{1.2, 1.0, 1.2, -1.5}};
  GoalController<T, 360> a, b;
  RayScan<T, 360> sa, sb;
  scan_at(Pose2<T>{}, wall, {}, sa);
  scan_at(Pose2<T>{}, mirrored, {}, sb);
  Command<T> ca, cb;
  ASSERT_EQ(a.step(Pose2<T>{}, Vec2<T>(T(5), T(0.8)), sa, T(0.1), ca), Status::kOk);
  ASSERT_EQ(b.step(Pose2<T>{}, Vec2<T>(T(5), T(-0.8)), sb, T(0.1), cb), Status::kOk);
  EXPECT_NEAR(ca.v, cb.v, T(1e-4));
  EXPECT_NEAR(ca.omega, -cb.omega, T(1e-4));
  EXPECT_GT(std::abs(ca.omega), T(0.01));
}

TYPED_TEST(ControllerTyped, ExactTieIsBrokenTheSameWayEveryTime) {
  using T = TypeParam;
  // a wall straight across the goal line, symmetric about the heading: tau = 0
  const std::vector<Segment> wall = {{1.0, -2.0, 1.0, 2.0}};
  RayScan<T, 360> s;
  scan_at(Pose2<T>{}, wall, {}, s);
  GoalController<T, 360> ctl;
  Command<T> c1;
  ASSERT_EQ(ctl.step(Pose2<T>{}, Vec2<T>(T(5), T(0)), s, T(0.1), c1), Status::kOk);
  // equal free space on both sides: s = +1, the tangent R(+pi/2) N points to -y (N = -x)
  // so the robot turns right (omega < 0); a fresh controller does the same
  EXPECT_LT(c1.omega, T(0));
  GoalController<T, 360> again;
  Command<T> c2;
  ASSERT_EQ(again.step(Pose2<T>{}, Vec2<T>(T(5), T(0)), s, T(0.1), c2), Status::kOk);
  EXPECT_EQ(c1.omega, c2.omega);
}

TYPED_TEST(ControllerTyped, FixedVortexSignTurnsTheSameWayWhateverTheGoalSide) {
  using T = TypeParam;
  // a wall 0.45 m ahead across the heading; the goal lies beyond it, once to the left and once to
  // the right
  const std::vector<Segment> wall = {{0.7, -1.0, 0.7, 1.5}};
  RayScan<T, 360> s;
  scan_at(Pose2<T>{}, wall, {}, s);
  const auto first_omega = [&s](VortexSign sign, T goal_y) {
    Params<T> p = default_params<T>();
    p.vortex_sign = sign;
    GoalController<T, 360> ctl(p);
    Command<T> cmd;
    EXPECT_EQ(ctl.step(Pose2<T>{}, Vec2<T>(T(5), goal_y), s, T(0.1), cmd), Status::kOk);
    return cmd.omega;
  };
  // §2.4: toward the goal's side
  EXPECT_GT(first_omega(VortexSign::kGoal, T(0.8)), T(0.1));
  EXPECT_LT(first_omega(VortexSign::kGoal, T(-0.8)), T(-0.1));
  // s = +1 everywhere: the tangent R(+pi/2) N points to -y, a right turn, as at a robot
  EXPECT_LT(first_omega(VortexSign::kCounterClockwise, T(0.8)), T(-0.1));
  EXPECT_LT(first_omega(VortexSign::kCounterClockwise, T(-0.8)), T(-0.1));
  EXPECT_GT(first_omega(VortexSign::kClockwise, T(0.8)), T(0.1));
  EXPECT_GT(first_omega(VortexSign::kClockwise, T(-0.8)), T(0.1));
}

// The turn rate of a fresh controller's first step at the origin, goal (5, 0.8), under a sign
// rule, among `walls` and `robots`
template <class T>
T first_step_omega(VortexSign sign, const std::vector<Segment>& walls,
                   const std::vector<testing::Disc>& robots) {
  RayScan<T, 360> s;
  scan_at(Pose2<T>{}, walls, robots, s);
  Params<T> p = default_params<T>();
  p.vortex_sign = sign;
  GoalController<T, 360> ctl(p);
  Command<T> cmd;
  EXPECT_EQ(ctl.step(Pose2<T>{}, Vec2<T>(T(5), T(0.8)), s, T(0.1), cmd), Status::kOk);
  return cmd.omega;
}

// kTraffic: the crowd's sense (+1, a right turn) only while a moving robot is in
// view ahead; alone, or with the robot behind, the goal's side
TYPED_TEST(ControllerTyped, TrafficVortexSignTurnsRightOnlyWithARobotAhead) {
  using T = TypeParam;
  using testing::Disc;
  const std::vector<Segment> wall = {{0.7, -1.0, 0.7, 1.5}};
  const auto first_omega = [&wall](const std::vector<Disc>& robots) {
    return first_step_omega<T>(VortexSign::kTraffic, wall, robots);
  };
  // robots 1.1 m from this one's body (beyond the robot term's window): they steer nothing but
  // the rule; one ahead and to the left, one behind
  EXPECT_GT(first_omega({}), T(0.1));                       // alone: the goal's side, left
  EXPECT_LT(first_omega({{0.2, 1.6, 0.25, 7}}), T(-0.1));   // someone to meet: right
  EXPECT_GT(first_omega({{-1.55, 0.3, 0.25, 7}}), T(0.1));  // behind it: not met
}

// kIsland: as kTraffic, but the crowd's sense only round an island, an outline that ends
// within a few metres as a station's does; at a wall that runs on, the goal's side even with
// a robot to meet (corridor_traffic: a wall passed counter-clockwise pushed robots into the
// ones they met, docs/method-extensions.md §1.7)
TYPED_TEST(ControllerTyped, IslandVortexSignTurnsRightOnlyRoundAnIslandWithARobotAhead) {
  using T = TypeParam;
  using testing::Disc;
  const std::vector<Segment> station = {{0.7, -1.0, 0.7, 1.5}};
  const std::vector<Segment> long_wall = {{0.7, -8.0, 0.7, 8.0}};
  const auto first_omega = [](const std::vector<Segment>& walls, const std::vector<Disc>& robots) {
    return first_step_omega<T>(VortexSign::kIsland, walls, robots);
  };
  const std::vector<Disc> ahead = {{0.2, 1.6, 0.25, 7}};
  EXPECT_LT(first_omega(station, ahead), T(-0.1));   // an island and someone to meet: right
  EXPECT_GT(first_omega(long_wall, ahead), T(0.1));  // a wall: the goal's side, left
  EXPECT_GT(first_omega(station, {}), T(0.1));       // alone: the goal's side
}

// Who counts as someone to meet. kIsland counts a robot standing ahead (a crowd that will move
// again), kTraffic only a moving one; neither counts the robot's own group (set_own_group: a
// leader facing its own column). The station comes into the window after the robot ahead has
// stood for 2.5 s (stationary_time 2 s), so its cluster is new in the last tick.
TYPED_TEST(ControllerTyped, IslandRuleCountsStandingRobotsButNotTheOwnGroup) {
  using T = TypeParam;
  using testing::Disc;
  const std::vector<Disc> ahead = {{0.2, 1.6, 0.25, 7}};
  const std::vector<Segment> station = {{0.7, -1.0, 0.7, 1.5}};
  const auto last_omega = [&](VortexSign sign, const std::vector<std::int32_t>& own) {
    Params<T> p = default_params<T>();
    p.vortex_sign = sign;
    GoalController<T, 360> ctl(p);
    EXPECT_TRUE(ctl.set_own_group(own.data(), static_cast<int>(own.size())));
    Command<T> cmd;
    RayScan<T, 360> s;
    scan_at(Pose2<T>{}, {}, ahead, s);  // the robot ahead alone, standing
    for (int k = 0; k < 25; ++k) {
      EXPECT_EQ(ctl.step(Pose2<T>{}, Vec2<T>(T(5), T(0.8)), s, T(0.1), cmd), Status::kOk);
    }
    scan_at(Pose2<T>{}, station, ahead, s);
    EXPECT_EQ(ctl.step(Pose2<T>{}, Vec2<T>(T(5), T(0.8)), s, T(0.1), cmd), Status::kOk);
    return cmd.omega;
  };
  EXPECT_LT(last_omega(VortexSign::kIsland, {}), T(-0.1));  // standing, but traffic: right
  EXPECT_GT(last_omega(VortexSign::kTraffic, {}), T(0.1));  // standing is not traffic here
  EXPECT_GT(last_omega(VortexSign::kIsland, {7}), T(0.1));  // its own column: the goal's side
  EXPECT_GT(last_omega(VortexSign::kIsland, {3, 7}), T(0.1));
  EXPECT_LT(last_omega(VortexSign::kIsland, {3}), T(-0.1));  // another robot's
  GoalController<T, 360> ctl;
  const std::int32_t ids[GoalController<T, 360>::kMaxOwnGroup + 1] = {};
  EXPECT_FALSE(ctl.set_own_group(ids, GoalController<T, 360>::kMaxOwnGroup + 1));
  EXPECT_FALSE(ctl.set_own_group(nullptr, 1));
  EXPECT_FALSE(ctl.set_own_group(ids, -1));
  EXPECT_TRUE(ctl.set_own_group(nullptr, 0));
}

TYPED_TEST(ControllerTyped, CorridorWallsCancel) {
  using T = TypeParam;
  // 1.4 m corridor along x; robot on the centre line, goal ahead
  const std::vector<Segment> corridor = {{-5, 0.7, 5, 0.7}, {-5, -0.7, 5, -0.7}};
  RayScan<T, 360> s;
  scan_at(Pose2<T>{}, corridor, {}, s);
  GoalController<T, 360> ctl;
  Command<T> cmd;
  ASSERT_EQ(ctl.step(Pose2<T>{}, Vec2<T>(T(5), T(0)), s, T(0.1), cmd), Status::kOk);
  EXPECT_EQ(ctl.info().clusters, 2);
  EXPECT_NEAR(cmd.omega, T(0), T(1e-3));
  EXPECT_GT(cmd.v, T(0.35));
  // off-centre, the push is back toward the middle
  RayScan<T, 360> off;
  const Pose2<T> p{T(0), T(0.2), T(0)};
  scan_at(p, corridor, {}, off);
  GoalController<T, 360> ctl2;
  ASSERT_EQ(ctl2.step(p, Vec2<T>(T(5), T(0.2)), off, T(0.1), cmd), Status::kOk);
  EXPECT_LT(cmd.omega, T(0));
}

TYPED_TEST(ControllerTyped, WallAheadNeverRaisesSpeedAsItGetsCloser) {
  using T = TypeParam;
  T last = T(1e9);
  for (double x = 3.0; x > 0.055; x -= 0.01) {
    const std::vector<Segment> wall = {{x + 0.25, -3, x + 0.25, 3}};
    RayScan<T, 360> s;
    scan_at(Pose2<T>{}, wall, {}, s);
    GoalController<T, 360> ctl;
    Command<T> cmd;
    ASSERT_EQ(ctl.step(Pose2<T>{}, Vec2<T>(T(10), T(0.5)), s, T(0.1), cmd), Status::kOk);
    EXPECT_LE(cmd.v, last + T(1e-6)) << "wall clearance " << x;
    last = cmd.v;
  }
  EXPECT_LE(last, T(0.4 * 0.1) + T(1e-6));  // the safety layer's floor near contact
}

// A controller handed a workspace (Scratch::kShared) computes what one with its own computes,
// whatever other controllers did in that workspace between its steps: a worker's workspace
// serves every robot it steps (the simulator's 1,000 robots, issue #21). Two robots meet
// head-on in a corridor with a robot standing at its side (the standing-robot copy), a third
// scribbles the shared workspace before each of their steps; VP and DWA (its points).
TYPED_TEST(ControllerTyped, ASharedWorkspaceGivesTheCommandsOfAnOwnOne) {
  using T = TypeParam;
  using testing::Disc;
  using Shared = GoalController<T, 360, 32, Scratch::kShared>;
  const std::vector<Segment> walls = box_walls(-1, 7, -1.5, 1.5);
  for (const Method method : {Method::kVelocityPotential, Method::kDwa}) {
    Params<T> p = default_params<T>();
    p.method = method;
    GoalController<T, 360> own_a(p), own_b(p);
    Shared shared_a(p), shared_b(p), scribbler(p);
    auto work = std::make_unique<typename Shared::Work>();
    Pose2<T> pa{T(0), T(0.1), T(0)}, pb{T(6), T(-0.1), kPi<T>};
    RayScan<T, 360> sa, sb, sc;
    int steered = 0;
    for (int k = 0; k < 150; ++k) {
      scan_at(pa, walls, {Disc{double(pb.x), double(pb.y), 0.25, 1}, Disc{3, 1.1, 0.25, 5}}, sa);
      scan_at(pb, walls, {Disc{double(pa.x), double(pa.y), 0.25, 0}, Disc{3, 1.1, 0.25, 5}}, sb);
      // the scribbler stands where robot a is, among walls that differ close by: what it
      // leaves in the workspace is near enough to a's returns to matter if it were read
      const Pose2<T> pc{pa.x, pa.y, T(pa.theta + T(0.3))};
      std::vector<Segment> other = walls;
      other.push_back(
          {double(pa.x) + 0.4, double(pa.y) - 0.6, double(pa.x) + 0.6, double(pa.y) + 0.6});
      scan_at(pc, other, {Disc{double(pa.x) - 0.7, double(pa.y), 0.25, 7}}, sc);
      Command<T> ca, cb, shared_ca, shared_cb, scribbled;
      const Status st_a = own_a.step(pa, Vec2<T>(T(6), T(0)), sa, T(0.1), ca);
      const Status st_b = own_b.step(pb, Vec2<T>(T(0), T(0)), sb, T(0.1), cb);
      (void)scribbler.step(pc, Vec2<T>(T(5), T(1)), sc, Neighbours<T>{}, T(0.1), scribbled, *work);
      EXPECT_EQ(
          shared_a.step(pa, Vec2<T>(T(6), T(0)), sa, Neighbours<T>{}, T(0.1), shared_ca, *work),
          st_a);
      (void)scribbler.step(pc, Vec2<T>(T(5), T(1)), sc, Neighbours<T>{}, T(0.1), scribbled, *work);
      EXPECT_EQ(
          shared_b.step(pb, Vec2<T>(T(0), T(0)), sb, Neighbours<T>{}, T(0.1), shared_cb, *work),
          st_b);
      ASSERT_EQ(shared_ca.v, ca.v) << "tick " << k;
      ASSERT_EQ(shared_ca.omega, ca.omega) << "tick " << k;
      ASSERT_EQ(shared_cb.v, cb.v) << "tick " << k;
      ASSERT_EQ(shared_cb.omega, cb.omega) << "tick " << k;
      steered += ca.omega != T(0) ? 1 : 0;
      pa = integrate_unicycle(pa, ca, T(0.1));
      pb = integrate_unicycle(pb, cb, T(0.1));
    }
    EXPECT_GT(steered, 10) << "the robots met nothing to steer around";
  }
}

TEST(ControllerTrap, FlatWallVpPassesApfAndKt0Stall) {
  const auto wall = trap("wall");
  const Vec2<double> goal(9, 0);
  Params<double> vp = default_params<double>();
  vp.escape = false;
  GoalController<double, 360> reactive(vp);
  const auto r_vp = run_goal(reactive, Pose2<double>{1, 0.1, 0}, goal, wall, 240);
  EXPECT_TRUE(r_vp.delivered);
  EXPECT_GT(r_vp.min_clearance, 0.05);

  Params<double> kt0 = vp;
  kt0.k_t = 0;
  GoalController<double, 360> no_vortex(kt0);
  const auto r_kt0 = run_goal(no_vortex, Pose2<double>{1, 0.1, 0}, goal, wall, 60);
  EXPECT_FALSE(r_kt0.delivered);
  EXPECT_LT(r_kt0.final_pose.x, 6.0);
  EXPECT_LT(r_kt0.moved_last_10s, 0.05);  // stalled in the local minimum

  Params<double> apf = vp;
  apf.method = Method::kApf;
  GoalController<double, 360> baseline(apf);
  const auto r_apf = run_goal(baseline, Pose2<double>{1, 0.1, 0}, goal, wall, 60);
  EXPECT_FALSE(r_apf.delivered);
  EXPECT_LT(r_apf.final_pose.x, 6.0);
  EXPECT_LT(r_apf.moved_last_10s, 0.05);
}

TEST(ControllerTrap, DeepUTrapNeedsTheEscapeMode) {
  const auto u3 = trap("U3");
  const Vec2<double> goal(9, 0);
  Params<double> reactive_p = default_params<double>();
  reactive_p.escape = false;
  GoalController<double, 360> reactive(reactive_p);
  const auto r = run_goal(reactive, Pose2<double>{1, 0.0, 0}, goal, u3, 240);
  EXPECT_FALSE(r.delivered);  // §6.2: the paper's reactive law loops in a deep U

  GoalController<double, 360> with_escape;  // default: escape on
  const auto e = run_goal(with_escape, Pose2<double>{1, 0.0, 0}, goal, u3, 240);
  EXPECT_TRUE(e.delivered);
  EXPECT_GE(e.circulation_episodes, 1);
  EXPECT_GT(e.min_clearance, 0.05);
}

TEST(ControllerRobots, HeadOnPairResolvedByKeepRight) {
  // two robots swap places along the x axis; each sees the other as a robot return
  using testing::Disc;
  GoalController<double, 360> a, b;
  Pose2<double> pa{0, 0, 0}, pb{6, 0, kPi<double>};
  const Vec2<double> ga(6, 0), gb(0, 0);
  RayScan<double, 360> sa, sb;
  double min_clear = 1e9;
  bool da = false, db = false;
  for (int k = 0; k < 600 && !(da && db); ++k) {
    scan_at(pa, {}, {Disc{pb.x, pb.y, 0.25, 1}}, sa);
    scan_at(pb, {}, {Disc{pa.x, pa.y, 0.25, 0}}, sb);
    Command<double> ca, cb;
    da = a.step(pa, ga, sa, 0.1, ca) == Status::kDelivered;
    db = b.step(pb, gb, sb, 0.1, cb) == Status::kDelivered;
    for (int s = 0; s < 5; ++s) {
      pa = integrate_unicycle(pa, ca, 0.02);
      pb = integrate_unicycle(pb, cb, 0.02);
      min_clear = std::min(min_clear, std::hypot(pa.x - pb.x, pa.y - pb.y) - 0.5);
    }
  }
  EXPECT_TRUE(da);
  EXPECT_TRUE(db);
  EXPECT_GT(min_clear, 0.0);
}

// two robots with parameters p swap places along the x axis (10 Hz, one step per tick)
struct PairRun {
  bool da = false;
  bool db = false;
  double min_clear = 1e9;
};

PairRun swap_pair(const Params<double>& p, int ticks) {
  using testing::Disc;
  GoalController<double, 360> a(p), b(p);
  Pose2<double> pa{0, 0, 0}, pb{6, 0, kPi<double>};
  RayScan<double, 360> sa, sb;
  PairRun r;
  for (int k = 0; k < ticks && !(r.da && r.db); ++k) {
    scan_at(pa, {}, {Disc{pb.x, pb.y, 0.25, 1}}, sa);
    scan_at(pb, {}, {Disc{pa.x, pa.y, 0.25, 0}}, sb);
    Command<double> ca, cb;
    r.da = a.step(pa, Vec2<double>(6, 0), sa, 0.1, ca) == Status::kDelivered || r.da;
    r.db = b.step(pb, Vec2<double>(0, 0), sb, 0.1, cb) == Status::kDelivered || r.db;
    pa = integrate_unicycle(pa, ca, 0.1);
    pb = integrate_unicycle(pb, cb, 0.1);
    r.min_clear = std::min(r.min_clear, std::hypot(pa.x - pb.x, pa.y - pb.y) - 0.5);
  }
  return r;
}

TEST(ControllerRobots, WithoutTangentHeadOnPairDeadlocks) {
  // the paper's term alone (stationary_time = 0): a standing pair would otherwise see each
  // other as static geometry, and the vortex resolves it (see the next test)
  Params<double> p = default_params<double>();
  p.k_tr = 0;
  p.stationary_time = 0;
  EXPECT_FALSE(swap_pair(p, 600).da);  // the control for the test above: keep-right resolves it
}

TEST(ControllerRobots, WithoutTangentStandingPairIsResolvedAsStatic) {
  Params<double> p = default_params<double>();
  p.k_tr = 0;
  const PairRun r = swap_pair(p, 900);
  EXPECT_TRUE(r.da);
  EXPECT_TRUE(r.db);
  EXPECT_GT(r.min_clear, 0.0);
}

TEST(ControllerRobots, StandingRobotIsStaticMovingOneIsNot) {
  // a disc that stays put becomes static geometry after stationary_time; one that drives
  // past at 0.3 m/s stays a robot (it keeps its own keep-right term)
  using testing::Disc;
  const Params<double> p = default_params<double>();
  detail::StationaryRobots<double, 360> still, moving;
  const Pose2<double> me{0, 0, 0.3};
  RayScan<double, 360> scan;
  auto count = [](const RayScan<double, 360>& s, HitClass c) {
    int n = 0;
    for (int k = 0; k < s.count; ++k) {
      n += s.hit[static_cast<std::size_t>(k)] == c ? 1 : 0;
    }
    return n;
  };
  // one scratch for both, as a worker's workspace serves every robot it steps
  auto ws = std::make_unique<detail::StationaryScratch<double, 360>>();
  for (int k = 0; k < 50; ++k) {
    const double t = 0.1 * k;
    scan_at(me, {}, {Disc{1.5, 0.2, 0.25, 1}}, scan);
    const auto& a = still.classify(me, scan, p, 0.1, *ws);
    if (t < p.stationary_time) {
      EXPECT_EQ(count(a, HitClass::kStatic), 0) << t;
    } else if (t > p.stationary_time + 0.15) {
      EXPECT_EQ(count(a, HitClass::kRobot), 0) << t;
    }
    scan_at(me, {}, {Disc{1.5, -1.0 + 0.3 * t, 0.25, 1}}, scan);
    const auto& b = moving.classify(me, scan, p, 0.1, *ws);
    EXPECT_EQ(count(b, HitClass::kStatic), 0) << t;
  }
}

// The standing-robot check given the rays' unit vectors (as a controller's step gives it) marks
// the same returns static, tick after tick, as the check computing every centre from its own
// sine and cosine: in a crowd of standing and passing robots, near the origin and 40 m out.
TYPED_TEST(ControllerTyped, StandingRobotsAreTheSameFoundByRayDirections) {
  using T = TypeParam;
  using testing::Disc;
  const Params<T> p = default_params<T>();
  testing::Lcg rng{2024};
  int marked = 0;
  for (const double offset : {0.0, 40.0}) {
    detail::StationaryRobots<T, 360> exact, by_direction;
    auto ws = std::make_unique<detail::StationaryScratch<T, 360>>();
    detail::RayDirections<T, 360> directions;
    std::vector<Disc> crowd;
    std::vector<double> speed;
    for (int j = 0; j < 12; ++j) {
      const double a = rng.u01() * 6.283, d = 0.7 + rng.u01() * 3.5;
      crowd.push_back(Disc{offset + d * std::cos(a), offset + d * std::sin(a), 0.25, j});
      speed.push_back(j % 3 == 0 ? 0.0 : (rng.u01() - 0.5) * 0.6);  // a third stand
    }
    RayScan<T, 360> scan;
    for (int tick = 0; tick < 120; ++tick) {
      const double t = 0.1 * tick;
      const Pose2<T> me{T(offset + 0.01 * t), T(offset), T(0.3 + 0.02 * t)};
      std::vector<Disc> now = crowd;
      for (std::size_t j = 0; j < now.size(); ++j) {
        now[j].y += speed[j] * t;
      }
      testing::scan_at(me, {}, now, scan);
      const RayScan<T, 360> a = exact.classify(me, scan, p, T(0.1), *ws);  // a copy: ws is shared
      const RayScan<T, 360>& b =
          by_direction.classify(me, scan, p, T(0.1), *ws, directions.of(scan));
      for (int k = 0; k < scan.count; ++k) {
        const auto ku = static_cast<std::size_t>(k);
        ASSERT_EQ(a.hit[ku], b.hit[ku]) << "offset " << offset << " tick " << tick << " ray " << k;
        marked += scan.hit[ku] == HitClass::kRobot && b.hit[ku] == HitClass::kStatic ? 1 : 0;
      }
      ASSERT_EQ(exact.standing_ahead(), by_direction.standing_ahead()) << "tick " << tick;
    }
  }
  EXPECT_GT(marked, 1000);  // the standing third was found, over and over
}

// The standing-robot check's quick "none near" (issue #21): never a no where a point lies
// within tol in both axes, whatever the offsets within cells, the signs or the distance from
// the origin; and a no for most points farther off, or it would spare nothing.
TYPED_TEST(ControllerTyped, CentreGridNeverDeniesAPointWithinTol) {
  using T = TypeParam;
  testing::Lcg rng{99};
  const auto u01 = [&rng] {
    return rng.u01();
  };
  const T tol = T(0.1);
  int denied_far = 0;
  int far = 0;
  for (int trial = 0; trial < 400; ++trial) {
    // around the origin, and out where a float has centimetres left
    const double scale = trial % 4 == 3 ? 2000.0 : 30.0;
    detail::CentreGrid<T> grid;
    grid.clear(tol);
    std::vector<Vec2<T>> points;
    const int n = 1 + static_cast<int>(u01() * 190);
    for (int i = 0; i < n; ++i) {
      points.emplace_back(T((u01() * 2 - 1) * scale), T((u01() * 2 - 1) * scale));
      grid.insert(points.back());
    }
    for (int q = 0; q < 200; ++q) {
      const Vec2<T>& p = points[static_cast<std::size_t>(u01() * n)];
      // near a point: up to 1.2 tol off in each axis, so both sides of tol are asked
      const Vec2<T> c = q % 2 == 0
                            ? Vec2<T>(p.x() + T((u01() * 2 - 1) * 1.2 * double(tol)),
                                      p.y() + T((u01() * 2 - 1) * 1.2 * double(tol)))
                            : Vec2<T>(T((u01() * 2 - 1) * scale), T((u01() * 2 - 1) * scale));
      bool near = false;
      for (const Vec2<T>& o : points) {
        const Vec2<T> e = o - c;
        near = near || (std::abs(e.x()) < tol && std::abs(e.y()) < tol);
      }
      const bool may = grid.may_hold(c, tol);
      if (near) {
        ASSERT_TRUE(may) << "trial " << trial << " query " << q;
      } else if (q % 2 == 1) {
        ++far;
        denied_far += may ? 0 : 1;
      }
    }
    EXPECT_TRUE(grid.may_hold(points[0], T(0.2))) << "another tol: no answer but yes";
  }
  EXPECT_GT(denied_far, far * 8 / 10);
  detail::CentreGrid<T> off;
  off.clear(T(0));
  EXPECT_TRUE(off.may_hold(Vec2<T>(T(1), T(1)), T(0)));
}

// First tick in circulation of a robot held in place before a wall at x = 1 (clearance 0.75 m,
// engaged) with a disc ahead that `disc_at(t)` places; -1 if none within t_max.
template <class DiscAt>
double first_circulation(const Params<double>& p, DiscAt disc_at, double t_max) {
  GoalController<double, 360> ctl(p);
  const Pose2<double> me{0, 0, 0};
  const std::vector<Segment> wall = {{1.0, -3, 1.0, 3}};
  RayScan<double, 360> scan;
  Command<double> cmd;
  for (int k = 0; 0.1 * k < t_max; ++k) {
    scan_at(me, wall, {disc_at(0.1 * k)}, scan);
    EXPECT_EQ(ctl.step(me, Vec2<double>(10, 0), scan, 0.1, cmd), Status::kOk);
    if (ctl.info().mode == Mode::kCirculate) {
      return 0.1 * k;
    }
  }
  return -1;
}

TEST(ControllerRobots, StandingRobotAheadIsTrafficForTrafficPatience) {
  // no progress for trap_window (8 s) of ticks that are not traffic starts an episode. A robot
  // standing 0.2 m ahead becomes static geometry after stationary_time (2 s); it counts as
  // traffic for traffic_patience more, then the wait counts as it would for a wall
  using testing::Disc;
  Params<double> p = default_params<double>();
  const auto standing = [](double) {
    return Disc{0.7, 0, 0.25, 1};
  };
  const auto far_away = [](double) {
    return Disc{-50, 0, 0.25, 1};
  };
  const double wall_only = first_circulation(p, far_away, 60);
  EXPECT_NEAR(wall_only, p.trap_window, 0.25);
  const double patient = first_circulation(p, standing, 60);
  EXPECT_NEAR(patient, p.stationary_time + p.traffic_patience + p.trap_window, 0.35);
  p.traffic_patience = 0;
  const double impatient = first_circulation(p, standing, 60);
  EXPECT_NEAR(impatient, p.stationary_time + p.trap_window, 0.35);
  // a robot return that is never taken for standing (stationary_time = 0: every robot is
  // one that moves) is traffic for good
  p.stationary_time = 0;
  EXPECT_EQ(first_circulation(p, standing, 60), -1);
}

TEST(ControllerGoal, GoalNextToWallIsReachedWithGnron) {
  // goal 0.45 m in front of a wall (§8 GNRON test)
  const std::vector<Segment> wall = {{5.45, -3, 5.45, 3}};
  GoalController<double, 360> on;
  const auto r_on = run_goal(on, Pose2<double>{0, 0, 0}, Vec2<double>(5, 0), wall, 60);
  EXPECT_TRUE(r_on.delivered);
  Params<double> p = default_params<double>();
  p.gnron = false;
  p.escape = false;
  GoalController<double, 360> off(p);
  const auto r_off = run_goal(off, Pose2<double>{0, 0, 0}, Vec2<double>(5, 0), wall, 60);
  EXPECT_FALSE(r_off.delivered);
  // it stalls short of the goal, pushed back by the wall (0.15 m off: on the final line to the
  // goal it does not turn away, issue #19)
  EXPECT_GT(std::hypot(r_off.final_pose.x - 5, r_off.final_pose.y), 0.1);
}

TEST(ControllerSafety, StopsWhenSomethingIsTooCloseInFront) {
  const std::vector<Segment> wall = {{0.28, -1, 0.28, 1}};  // clearance 0.03 m < c_stop
  RayScan<double, 360> s;
  scan_at(Pose2<double>{}, wall, {}, s);
  Params<double> p = default_params<double>();
  p.k_n = 0;
  p.k_t = 0;  // only the safety layer can stop it
  GoalController<double, 360> ctl(p);
  Command<double> cmd;
  ASSERT_EQ(ctl.step(Pose2<double>{}, Vec2<double>(5, 0), s, 0.1, cmd), Status::kOk);
  EXPECT_EQ(cmd.v, 0.0);
}

TEST(ControllerSafety, StopsForAReturnBesideThePathOutsideTheSector) {
  // a station corner at 70 degrees, 0.26 m from the centre: outside the +-60 degree sector,
  // but 0.244 m to the side of the path of a 0.25 m disc, which touches it after 3.5 cm
  const Params<double> p = default_params<double>();
  RayScan<double, 360> scan;
  scan.full_circle = false;
  const double a = 70.0 * kPi<double> / 180.0;
  ASSERT_TRUE(scan.push_back(a, 0.26, HitClass::kStatic));
  EXPECT_EQ(detail::safety_limit(scan, p, 0.4), 0.0);
  // mirrored, and at 80 degrees 0.27 m out (beside the path: passes at full speed)
  scan.clear();
  ASSERT_TRUE(scan.push_back(-a, 0.26, HitClass::kStatic));
  EXPECT_EQ(detail::safety_limit(scan, p, 0.4), 0.0);
  scan.clear();
  ASSERT_TRUE(scan.push_back(80.0 * kPi<double> / 180.0, 0.27, HitClass::kStatic));
  EXPECT_EQ(detail::safety_limit(scan, p, 0.4), 0.4);
}

TEST(ControllerState, ResetForgetsEverything) {
  const std::vector<Segment> wall = {{1.0, -2.0, 1.0, 2.0}};
  RayScan<double, 360> s;
  scan_at(Pose2<double>{}, wall, {}, s);
  GoalController<double, 360> ctl;
  Command<double> first, again;
  ASSERT_EQ(ctl.step(Pose2<double>{}, Vec2<double>(5, 0), s, 0.1, first), Status::kOk);
  for (int i = 0; i < 20; ++i) {
    Command<double> c;
    (void)ctl.step(Pose2<double>{0, 0, 0.3}, Vec2<double>(5, 1), s, 0.1, c);
  }
  ctl.reset();
  ASSERT_EQ(ctl.step(Pose2<double>{}, Vec2<double>(5, 0), s, 0.1, again), Status::kOk);
  EXPECT_EQ(first.v, again.v);
  EXPECT_EQ(first.omega, again.omega);
  EXPECT_EQ(ctl.info().circulation_episodes, 0);
}

TEST(ControllerStatus, BadInputsStopWithAStatus) {
  GoalController<double, 8> ctl;
  RayScan<double, 8> s;
  Command<double> cmd{1, 1};
  const double nan = std::nan("");
  EXPECT_EQ(ctl.step(Pose2<double>{nan, 0, 0}, Vec2<double>(1, 0), s, 0.1, cmd),
            Status::kNonFiniteInput);
  EXPECT_EQ(cmd.v, 0.0);
  EXPECT_EQ(cmd.omega, 0.0);
  EXPECT_EQ(ctl.step(Pose2<double>{}, Vec2<double>(nan, 0), s, 0.1, cmd), Status::kNonFiniteInput);
  EXPECT_EQ(ctl.step(Pose2<double>{}, Vec2<double>(1, 0), s, 0.0, cmd), Status::kInvalidDt);
  EXPECT_EQ(ctl.step(Pose2<double>{}, Vec2<double>(1, 0), s, -1.0, cmd), Status::kInvalidDt);
  for (int i = 0; i < 9; ++i) {
    (void)s.push_back(0.1 * i, 1.0, HitClass::kStatic);
  }
  EXPECT_TRUE(s.overflow);
  EXPECT_EQ(s.count, 8);
  EXPECT_EQ(ctl.step(Pose2<double>{}, Vec2<double>(1, 0), s, 0.1, cmd), Status::kScanOverflow);
  s.clear();
  (void)s.push_back(0.5, 1.0, HitClass::kStatic);
  (void)s.push_back(0.1, 1.0, HitClass::kStatic);  // not sorted
  EXPECT_EQ(ctl.step(Pose2<double>{}, Vec2<double>(1, 0), s, 0.1, cmd), Status::kInvalidScan);
  Params<double> bad = default_params<double>();
  bad.v_max = -1;
  EXPECT_EQ(validate(bad), Status::kInvalidParams);
  GoalController<double, 8> invalid(bad);
  s.clear();
  EXPECT_EQ(invalid.step(Pose2<double>{}, Vec2<double>(1, 0), s, 0.1, cmd), Status::kInvalidParams);
  EXPECT_EQ(cmd.v, 0.0);
}

TEST(ControllerStatus, ReportsClusterOverflowAndKeepsClosest) {
  // many separate posts around the robot: more clusters than capacity 4
  std::vector<Segment> posts;
  for (int i = 0; i < 12; ++i) {
    const double a = i * 2 * kPi<double> / 12;
    const double r = 0.6 + 0.02 * i;
    posts.push_back(
        {r * std::cos(a) - 0.01, r * std::sin(a), r * std::cos(a) + 0.01, r * std::sin(a)});
  }
  RayScan<double, 720> s;
  scan_at(Pose2<double>{}, posts, {}, s);
  Params<double> p = default_params<double>();
  p.gap_close = false;  // the posts are closer than d_link: gap closing would merge them
  GoalController<double, 720, 4> ctl(p);
  Command<double> cmd;
  EXPECT_EQ(ctl.step(Pose2<double>{}, Vec2<double>(5, 0), s, 0.1, cmd), Status::kClusterOverflow);
  EXPECT_EQ(ctl.info().clusters, 4);
  EXPECT_TRUE(std::isfinite(cmd.v));
  // the four kept are the four closest clusters that a field with room for all of them finds
  // (the closest are the ones the safety of the next metre depends on)
  const Vec2<double> g(1, 0);
  detail::ObstacleField<double, 720, 32> all;
  auto all_ws = std::make_unique<detail::FieldScratch<double, 720, 32>>();
  const detail::ObstacleTerm<double> every =
      all.update(Pose2<double>{}, s, g, VortexSign::kGoal, p, p.k_n, p.k_t, 0.1, *all_ws);
  ASSERT_FALSE(every.overflow);
  ASSERT_GT(every.clusters, 4);
  std::vector<double> clearances;
  for (int c = 0; c < every.clusters; ++c) {
    clearances.push_back(all.clusters(*all_ws).cluster(c).clearance);
  }
  std::sort(clearances.begin(), clearances.end());
  detail::ObstacleField<double, 720, 4> field;
  auto field_ws = std::make_unique<detail::FieldScratch<double, 720, 4>>();
  const detail::ObstacleTerm<double> kept =
      field.update(Pose2<double>{}, s, g, VortexSign::kGoal, p, p.k_n, p.k_t, 0.1, *field_ws);
  EXPECT_TRUE(kept.overflow);
  ASSERT_EQ(kept.clusters, 4);
  for (int c = 0; c < 4; ++c) {
    EXPECT_LE(field.clusters(*field_ws).cluster(c).clearance, clearances[3]) << "cluster " << c;
  }
}

}  // namespace
}  // namespace vpf
