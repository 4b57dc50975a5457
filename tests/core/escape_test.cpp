// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
// Trap escape (method.md §2.7) of GoalController: one hand per circulation episode, the loop
// check (Params::loop_radius) and the side switch when trapped again where the last episode
// began. Deterministic runs in the kinematic test world (no noise), float and double.
#include <cmath>
#include <limits>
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
using testing::seg_distance;
using testing::Segment;

template <class T>
class EscapeTyped : public ::testing::Test {};

TYPED_TEST_SUITE(EscapeTyped, testing::Scalars, testing::ScalarNames);

/// One circulation episode as seen from outside: the ticks in kCirculate between entering and
/// leaving the mode, and the angle swept about a reference point (+: counter-clockwise).
struct Episode {
  double start = 0;
  double end = -1;  ///< -1: still circulating when the run ended
  double x0 = 0, y0 = 0;
  double x1 = 0, y1 = 0;  ///< where it ended
  double swept = 0;
  int number = 0;  ///< info().circulation_episodes while it ran
};

struct Trace {
  std::vector<Episode> episodes;
  bool delivered = false;
  bool failed = false;  ///< info().circulation_failed at the end
  double min_clearance = std::numeric_limits<double>::infinity();
};

/// Runs one robot (T_c = 0.1 s, 5 sub-steps, as run_goal) and splits the run into episodes.
/// `escort_from` [s]: from then on another robot (a kRobot disc of radius 0.25 m) is seen 0.6 m
/// ahead of the robot's centre wherever it goes (traffic, §3.3); negative: never.
template <class T>
Trace trace_run(const Params<T>& p, Pose2<double> pose, Vec2<double> goal,
                const std::vector<Segment>& segs, double cx, double cy, double t_max,
                double escort_from = -1) {
  GoalController<T, 360> ctl(p);
  RayScan<T, 360> scan;
  Trace tr;
  const double tc = 0.1;
  const double r = double(p.radius);
  double prev_angle = 0;
  bool in = false;
  for (int k = 0; k < static_cast<int>(t_max / tc); ++k) {
    const Pose2<T> pt{T(pose.x), T(pose.y), T(pose.theta)};
    const double t = k * tc;
    std::vector<testing::Disc> escort;
    if (escort_from >= 0 && t >= escort_from) {
      escort.push_back(
          {pose.x + 0.6 * std::cos(pose.theta), pose.y + 0.6 * std::sin(pose.theta), 0.25, 7});
    }
    scan_at(pt, segs, escort, scan);
    Command<T> cmd;
    const Status s = ctl.step(pt, Vec2<T>(T(goal.x()), T(goal.y())), scan, T(tc), cmd);
    const bool circ = ctl.info().mode == Mode::kCirculate;
    const double angle = std::atan2(pose.y - cy, pose.x - cx);
    if (circ && !in) {
      Episode e;
      e.start = t;
      e.x0 = pose.x;
      e.y0 = pose.y;
      e.number = ctl.info().circulation_episodes;
      tr.episodes.push_back(e);
    } else if (circ && in) {
      tr.episodes.back().swept += std::remainder(angle - prev_angle, 2 * M_PI);
    } else if (!circ && in) {
      tr.episodes.back().end = t;
      tr.episodes.back().x1 = pose.x;
      tr.episodes.back().y1 = pose.y;
    }
    in = circ;
    prev_angle = angle;
    if (s == Status::kDelivered) {
      tr.delivered = true;
      break;
    }
    const Command<double> c{double(cmd.v), double(cmd.omega)};
    for (int sub = 0; sub < 5; ++sub) {
      pose = integrate_unicycle(pose, c, tc / 5);
      for (const Segment& sg : segs) {
        tr.min_clearance = std::min(tr.min_clearance, seg_distance(pose.x, pose.y, sg) - r);
      }
    }
  }
  tr.failed = ctl.info().circulation_failed;
  return tr;
}

// A closed 3 m x 3 m room with the goal outside: the boundary the robot follows closes on
// itself whichever hand it takes, and there is no way out.
std::vector<Segment> closed_room() {
  return box_walls(0, 3, -1.5, 1.5);
}

constexpr double kRoomCx = 1.5, kRoomCy = 0.0;
const Pose2<double> kRoomStart{1, 0.1, 0};
const Vec2<double> kRoomGoal(6, 0);

// An isolated 2 m x 2 m box with the goal inside: following its outside closes on itself.
std::vector<Segment> goal_in_box() {
  return box_walls(4, 6, -1, 1);
}

constexpr double kBoxCx = 5.0, kBoxCy = 0.0;
const Pose2<double> kBoxStart{1, 0.1, 0};
const Vec2<double> kBoxGoal(5, 0);

constexpr double kTwoPi = 2 * M_PI;

// With the loop check, an episode that comes back onto its own path ends after about one lap
// (not a timeout), and the next episode starts; without it (loop_radius = 0), the first
// episode goes round and round until circulation_timeout and is reported as a failure.
template <class T>
void expect_loop_check_ends_episode(const std::vector<Segment>& world, Pose2<double> start,
                                    Vec2<double> goal, double cx, double cy) {
  Params<T> p = default_params<T>();
  ASSERT_GT(p.loop_radius, T(0));  // on by default
  const double timeout = double(p.circulation_timeout);
  const Trace on = trace_run(p, start, goal, world, cx, cy, timeout + 40);
  EXPECT_FALSE(on.delivered);
  ASSERT_GE(on.episodes.size(), 2u);
  const Episode& first = on.episodes[0];
  EXPECT_EQ(first.number, 1);
  ASSERT_GE(first.end, 0.0) << "the first episode never ended";
  EXPECT_LT(first.end - first.start, 0.5 * timeout);  // ended by the loop check, not T_circ
  EXPECT_GT(std::abs(first.swept), 0.75 * kTwoPi);    // about one lap ...
  EXPECT_LT(std::abs(first.swept), 1.25 * kTwoPi);    // ... and no more
  EXPECT_EQ(on.episodes[1].number, 2);                // a new episode, not the old one resumed
  EXPECT_FALSE(on.failed);                            // no episode ran into T_circ
  EXPECT_GT(on.min_clearance, 0.02);

  p.loop_radius = T(0);
  const Trace off = trace_run(p, start, goal, world, cx, cy, timeout + 40);
  EXPECT_FALSE(off.delivered);
  ASSERT_GE(off.episodes.size(), 1u);
  const Episode& only = off.episodes[0];
  ASSERT_GE(only.end, 0.0);
  EXPECT_GE(only.end - only.start, timeout - 0.5);  // circled until T_circ
  EXPECT_GT(std::abs(only.swept), 2 * kTwoPi);      // several laps
  EXPECT_TRUE(off.failed);
}

TYPED_TEST(EscapeTyped, LoopCheckEndsEpisodeThatCirclesAClosedRoom) {
  expect_loop_check_ends_episode<TypeParam>(closed_room(), kRoomStart, kRoomGoal, kRoomCx, kRoomCy);
}

TYPED_TEST(EscapeTyped, LoopCheckEndsEpisodeThatCirclesAnIsolatedBox) {
  expect_loop_check_ends_episode<TypeParam>(goal_in_box(), kBoxStart, kBoxGoal, kBoxCx, kBoxCy);
}

// Trapped again within rho_or of where the last episode began, the next episode takes the
// other hand: in the closed room the robot goes round one way, then the other, alternately.
TYPED_TEST(EscapeTyped, EpisodeStartingWhereTheLastBeganTakesTheOtherHand) {
  using T = TypeParam;
  const Params<T> p = default_params<T>();
  const Trace tr = trace_run(p, kRoomStart, kRoomGoal, closed_room(), kRoomCx, kRoomCy, 160);
  ASSERT_GE(tr.episodes.size(), 3u);
  for (std::size_t i = 0; i + 1 < 3; ++i) {
    const Episode& a = tr.episodes[i];
    const Episode& b = tr.episodes[i + 1];
    ASSERT_GE(a.end, 0.0);
    ASSERT_GE(b.end, 0.0);
    // the premise: the next episode starts near where this one started
    ASSERT_LT(std::hypot(b.x0 - a.x0, b.y0 - a.y0), double(p.rho_or)) << "episode " << i + 2;
    // each goes (about) once round the room, in opposite directions
    EXPECT_GT(std::abs(a.swept), 0.75 * kTwoPi) << "episode " << i + 1;
    EXPECT_GT(std::abs(b.swept), 0.75 * kTwoPi) << "episode " << i + 2;
    EXPECT_LT(a.swept * b.swept, 0.0)
        << "episodes " << i + 1 << " and " << i + 2 << " went round the same way";
  }
  EXPECT_GT(tr.min_clearance, 0.02);
}

// The closed room's parameters without the loop check: an episode runs until T_circ (60 s).
template <class T>
Params<T> without_loop_check() {
  Params<T> p = default_params<T>();
  p.loop_radius = T(0);
  p.circulation_timeout = T(60);
  return p;
}

// An episode that traffic holds for traffic_exit_time without a break ends, and not as a failure:
// in the closed room without the loop check the first episode runs to T_circ; a robot seen
// close ahead from 10 s into it on (moving with this one, then standing: traffic for
// traffic_patience) ends it about traffic_exit_time later (8 s by default). Off (0), the
// episode goes on.
TYPED_TEST(EscapeTyped, AnEpisodeHeldByTrafficEndsWithoutFailing) {
  using T = TypeParam;
  Params<T> p = without_loop_check<T>();
  const Trace free = trace_run(p, kRoomStart, kRoomGoal, closed_room(), kRoomCx, kRoomCy, 100);
  ASSERT_GE(free.episodes.size(), 1u);
  const double start = free.episodes[0].start;
  EXPECT_GE(free.episodes[0].end - start, 60 - 0.5);  // T_circ
  EXPECT_TRUE(free.failed);

  p.circulation_timeout = T(1000);
  EXPECT_EQ(p.traffic_exit_time, T(8));  // the default
  p.traffic_exit_time = T(0);
  const Trace held_on =
      trace_run(p, kRoomStart, kRoomGoal, closed_room(), kRoomCx, kRoomCy, start + 30, start + 10);
  ASSERT_GE(held_on.episodes.size(), 1u);
  EXPECT_LT(held_on.episodes[0].end, 0.0);  // still circulating, 20 s after the robot appeared

  p.traffic_exit_time = T(5);
  const Trace held =
      trace_run(p, kRoomStart, kRoomGoal, closed_room(), kRoomCx, kRoomCy, start + 30, start + 10);
  ASSERT_GE(held.episodes.size(), 1u);
  EXPECT_DOUBLE_EQ(held.episodes[0].start, start);  // the same run until the robot appeared
  EXPECT_GE(held.episodes[0].end, start + 10 + 5 - 0.15);
  EXPECT_LE(held.episodes[0].end, start + 10 + 5 + 0.25);
  EXPECT_FALSE(held.failed);
}

// The same switch with the loop check off: the second episode (after the first timed out)
// starts near the first one's start and goes round the other way.
TYPED_TEST(EscapeTyped, SideSwitchAlsoAfterATimeout) {
  using T = TypeParam;
  const Params<T> p = without_loop_check<T>();
  const Trace tr = trace_run(p, kRoomStart, kRoomGoal, closed_room(), kRoomCx, kRoomCy, 110);
  ASSERT_GE(tr.episodes.size(), 2u);
  const Episode& a = tr.episodes[0];
  const Episode& b = tr.episodes[1];
  ASSERT_LT(std::hypot(b.x0 - a.x0, b.y0 - a.y0), double(p.rho_or));
  EXPECT_GT(std::abs(a.swept), kTwoPi);
  EXPECT_GT(std::abs(b.swept), 0.5 * M_PI);
  EXPECT_LT(a.swept * b.swept, 0.0);
}

// Pockets of several clusters (method.md §7, the clutter failure mode): the U-trap of
// method.md §6.2 with a box inside it, and a wall with two boxes beside it. The clusters' sign
// latches differ; following each with its own sign hopped between them. Outcomes below were
// checked for both scalars; the bounds are generous (actual times in the comments).
std::vector<Segment> u_with_box(double cx, double cy, double hx, double hy) {
  std::vector<Segment> s = testing::trap("U3");
  const auto b = box_walls(cx - hx, cx + hx, cy - hy, cy + hy);
  s.insert(s.end(), b.begin(), b.end());
  return s;
}

std::vector<Segment> wall_and_two_boxes() {
  std::vector<Segment> s = box_walls(-1, 11, -5, 5);
  s.push_back({6, -1, 6, 1});
  for (const auto& b : {box_walls(3.5, 5.45, 1.0, 1.6), box_walls(3.8, 5.55, -1.6, -1.0)}) {
    s.insert(s.end(), b.begin(), b.end());
  }
  return s;
}

const Pose2<double> kTrapStart{1, 0.1, 0};
const Vec2<double> kTrapGoal(9, 0);

template <class T>
testing::RunResult run(const Params<T>& p, const std::vector<Segment>& world, double t_max) {
  GoalController<T, 360> ctl(p);
  return run_goal(ctl, kTrapStart, kTrapGoal, world, t_max);
}

// With the escape on the robot reaches the goal in t_max without touching anything, after at
// least `episodes` circulation episodes; the reactive law alone (escape off) does not.
template <class T>
void expect_escape_needed(const std::vector<Segment>& world, double t_max, int episodes,
                          const Params<T>& p = default_params<T>()) {
  const auto e = run(p, world, t_max);
  EXPECT_TRUE(e.delivered);
  EXPECT_GE(e.circulation_episodes, episodes);
  EXPECT_GT(e.min_clearance, 0.02);
  Params<T> reactive = p;
  reactive.escape = false;
  EXPECT_FALSE(run(reactive, world, 240).delivered);
}

// ... and needs the check `check` (a Params field; 0 turns it off): without it, no delivery.
template <class T>
void expect_escape_needs(const std::vector<Segment>& world, double t_max, int episodes,
                         T Params<T>::*check) {
  expect_escape_needed<T>(world, t_max, episodes);
  Params<T> off = default_params<T>();
  off.*check = T(0);
  EXPECT_FALSE(run(off, world, 240).delivered);
}

// one hand for the whole episode gets out (64 s, 1 episode); following each cluster with its
// own latched sign (before ece75db) hops between the box and the U and does not in 240 s
TYPED_TEST(EscapeTyped, UTrapWithABoxInsideIsEscaped) {
  expect_escape_needed<TypeParam>(u_with_box(4.6, 0.35, 0.4, 0.4), 150, 1);
}

// the first episode goes round a small loop between the box and the back of the U; the loop
// check ends it after 20 s and the next episode gets out (90 s, 2 episodes). With the loop
// check off the first episode keeps circling there until T_circ (200 s).
TYPED_TEST(EscapeTyped, UTrapWithABoxNeedsTheLoopCheck) {
  expect_escape_needs<TypeParam>(u_with_box(4.79, -0.45, 0.34, 0.48), 180, 2,
                                 &Params<TypeParam>::loop_radius);
}

// a wall with a box on either side, 0.55 m and 0.45 m from its ends (50 s, 1 episode)
TYPED_TEST(EscapeTyped, WallBetweenTwoBoxesIsEscaped) {
  expect_escape_needed<TypeParam>(wall_and_two_boxes(), 150, 1);
}

// Regression (review of ece75db): a small box leaves a 0.54 m gap to the bottom wall of the
// U, narrower than the robot can pass (2r + 2 c_stop); the episode's hand leads into it and
// the boundary follower holds the robot still there. Neither the loop check nor trap
// detection (paused in an episode) ended that: it waited until T_circ. The no-progress check
// (Params::stall_time, 20 s) turns it back with the other hand (delivered in 145 s, 2 episodes).
TYPED_TEST(EscapeTyped, StallAtAGapTooNarrowTurnsBack) {
  using T = TypeParam;
  const auto world = u_with_box(4.01, -0.71, 0.16, 0.25);
  expect_escape_needs<T>(world, 200, 2, &Params<T>::stall_time);
  Params<T> no_stall = default_params<T>();
  no_stall.stall_time = T(0);
  EXPECT_TRUE(trace_run(no_stall, kTrapStart, kTrapGoal, world, 4.5, 0.0, 240).failed);  // T_circ
}

// Regression (review of ece75db): the first episode leaves by the normal leave condition just
// outside the top outer corner of the U, where the reactive law turns the robot back; trapped
// again within loop_radius of where that episode ended (far from where it began), the next episode
// took the closest cluster's latched hand, back the way it came, and the episodes alternated
// between the two outer corners until the run ended. Now it keeps the hand and goes on
// round the corner (delivered in 83 s, 2 episodes). The layout was drawn before sliding along
// contact and the safety arc became the defaults; with them the first episode gets round the
// corner itself (1 episode), so the premise needs them off.
TYPED_TEST(EscapeTyped, TrappedWhereTheLastEpisodeLeftKeepsTheHand) {
  using T = TypeParam;
  Params<T> p = default_params<T>();
  p.slide_clearance = T(0);
  p.safety_arc = false;
  const auto world = u_with_box(5.52, -0.30, 0.25, 0.31);
  expect_escape_needed<T>(world, 130, 2, p);
  const Trace tr = trace_run(p, kTrapStart, kTrapGoal, world, 4.5, 0.0, 130);
  EXPECT_TRUE(tr.delivered);
  ASSERT_GE(tr.episodes.size(), 2u);
  const Episode& a = tr.episodes[0];
  const Episode& b = tr.episodes[1];
  ASSERT_GE(a.end, 0.0);
  // the premise: a leaves above the top wall, and b starts near there, far from where a began
  ASSERT_GT(a.y1, 1.5);
  ASSERT_LT(std::hypot(b.x0 - a.x1, b.y0 - a.y1), double(p.rho_or));
  ASSERT_GT(std::hypot(b.x0 - a.x0, b.y0 - a.y0), double(p.rho_or));
  // b goes on round the outer corner (east), not back along the top wall (west)
  ASSERT_GE(b.end, 0.0);
  EXPECT_GT(b.x1, b.x0 + 0.25);
  EXPECT_GT(b.y1, 1.5);  // (it went round the U to the bottom outer corner)
  EXPECT_GT(tr.min_clearance, 0.02);
}

// another layout from the review, a larger box nearer the back of the U: ece75db ran into
// T_circ; now the episode stalls, turns back with the other hand and gets out (81 s, 1 episode)
TYPED_TEST(EscapeTyped, LargerBoxNearTheBackOfTheUIsEscaped) {
  expect_escape_needed<TypeParam>(u_with_box(5.37, -0.40, 0.34, 0.48), 150, 1);
}

// The visibility half of the leave rule (docs/method-extensions.md): a straight run toward
// the goal is blocked by a return within radius + c_ref of its line, and ends where the disc
// of that radius touches it; a return beside the run, or none at all, leaves it free to the
// sensor's range; an invalid ray makes it 0 (nothing is known).
// The directions a workspace keeps between scans are unit(angle) bit for bit, for whatever
// scan comes: the same laser again, another one, fewer rays and more (issue #21).
TYPED_TEST(EscapeTyped, RayDirectionsAreThoseOfEachScansOwnAngles) {
  using T = TypeParam;
  detail::RayDirections<T, 8> dirs;
  const auto expect_exact = [&](const RayScan<T, 8>& scan) {
    const Vec2<T>* d = dirs.of(scan);
    for (int k = 0; k < scan.count; ++k) {
      const Vec2<T> want = unit(scan.angle[static_cast<std::size_t>(k)]);
      EXPECT_EQ(d[k].x(), want.x()) << k;
      EXPECT_EQ(d[k].y(), want.y()) << k;
    }
  };
  RayScan<T, 8> a;
  for (int k = 0; k < 6; ++k) {
    ASSERT_TRUE(a.push_back(T(0.5) * T(k) - T(1), T(1), HitClass::kStatic));
  }
  expect_exact(a);
  expect_exact(a);
  RayScan<T, 8> b;  // other angles, fewer rays
  for (int k = 0; k < 3; ++k) {
    ASSERT_TRUE(b.push_back(T(0.3) * T(k) + T(2), T(1), HitClass::kStatic));
  }
  expect_exact(b);
  RayScan<T, 8> c = a;  // back to more rays; one angle nudged by an ulp, one to -0
  c.angle[2] = std::nextafter(c.angle[2], T(10));
  c.angle[4] = -T(0);
  expect_exact(c);
  expect_exact(a);
}

TYPED_TEST(EscapeTyped, CorridorReachStopsAtTheFirstReturnWithinTheRobotsWidth) {
  using T = TypeParam;
  const Params<T> p = default_params<T>();
  const Pose2<T> pose{T(0), T(0), T(0)};
  const Vec2<T> goal_dir(T(1), T(0));
  RayScan<T, 8> scan;
  scan.range_max = T(5);
  detail::RayDirections<T, 8> dirs;  // as the controller's workspace has them
  const T half = p.radius + p.c_ref;
  ASSERT_TRUE(scan.push_back(T(0), T(5), HitClass::kNone));
  EXPECT_NEAR(double(detail::goal_corridor_reach(pose, goal_dir, scan, dirs.of(scan), p)),
              double(scan.range_max - p.radius), 1e-6);
  // beside the run: 2 m ahead, 0.1 m more than the half width off the line
  const T off = half + T(0.1);
  ASSERT_TRUE(scan.push_back(std::atan2(off, T(2)), std::hypot(off, T(2)), HitClass::kStatic));
  EXPECT_NEAR(double(detail::goal_corridor_reach(pose, goal_dir, scan, dirs.of(scan), p)),
              double(scan.range_max - p.radius), 1e-5);
  // in the way: 3 m ahead, 0.1 m off the line; the disc touches it that much before
  ASSERT_TRUE(
      scan.push_back(std::atan2(T(0.1), T(3)), std::hypot(T(0.1), T(3)), HitClass::kStatic));
  EXPECT_NEAR(double(detail::goal_corridor_reach(pose, goal_dir, scan, dirs.of(scan), p)),
              3.0 - std::sqrt(double(half * half) - 0.01), 1e-4);
  // behind the robot: no matter
  ASSERT_TRUE(scan.push_back(T(3), T(0.5), HitClass::kStatic));
  EXPECT_NEAR(double(detail::goal_corridor_reach(pose, goal_dir, scan, dirs.of(scan), p)),
              3.0 - std::sqrt(double(half * half) - 0.01), 1e-4);
  ASSERT_TRUE(scan.push_back(T(-1), std::numeric_limits<T>::quiet_NaN(), HitClass::kStatic));
  EXPECT_EQ(detail::goal_corridor_reach(pose, goal_dir, scan, dirs.of(scan), p), T(0));
}

// Two rooms joined by a door at the bottom of the wall between them, the goal in the open
// 1.5 m beyond that wall. The robot hits the wall 1.9 m from the goal and follows the
// boundary into the other room, where every wall is farther from the goal than that: Bug2's
// rule alone leaves only back at the dividing wall, after the whole room. The episode ends as
// soon as the robot sees the straight way to the goal free, farther from it than the hit point.
TYPED_TEST(EscapeTyped, AGoalInViewEndsTheEpisodeFartherFromItThanTheHitPoint) {
  using T = TypeParam;
  const Params<T> p = default_params<T>();
  std::vector<Segment> world = box_walls(0, 12, 0, 8);
  world.push_back({6, 1.6, 6, 8});
  const Vec2<double> goal(4.5, 5);
  const Trace tr = trace_run(p, Pose2<double>{10, 5, M_PI}, goal, world, 6, 5, 200);
  ASSERT_GE(tr.episodes.size(), 1u);
  const Episode& first = tr.episodes.front();
  ASSERT_GE(first.end, 0.0) << "the first episode never ended";
  const double d_hit = std::hypot(first.x0 - goal.x(), first.y0 - goal.y());
  const double d_left = std::hypot(first.x1 - goal.x(), first.y1 - goal.y());
  EXPECT_LT(first.x1, 6.0) << "it left in the goal's room";
  // Bug2's rule alone leaves at d_hit - leave_margin, back at the dividing wall
  EXPECT_GT(d_left, d_hit + 0.5) << "it left only once nearer (Bug2's rule)";
  EXPECT_TRUE(tr.delivered);
  EXPECT_FALSE(tr.failed);
  EXPECT_GT(tr.min_clearance, 0.02);
}

}  // namespace
}  // namespace vpf
