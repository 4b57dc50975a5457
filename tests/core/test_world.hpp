// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
// A minimal kinematic world for core tests: thin walls as segments, robots as discs, exact
// analytic ray casting in double, the same tick order as the simulator (sense all, command
// all, integrate all). No Box2D, so the core is tested on its own.

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <vpf/controller.hpp>
#include <vpf/kinematics.hpp>

namespace vpf::testing {

/// Uniform draws in [0, 1) from a fixed 64-bit LCG: the property tests' cases are the same on
/// every platform and standard library.
struct Lcg {
  std::uint64_t state;

  double u01() {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(state >> 11) * 0x1p-53;
  }
};

struct Segment {
  double x0, y0, x1, y1;
};

inline std::vector<Segment> box_walls(double x0, double x1, double y0, double y1) {
  return {{x0, y0, x1, y0}, {x1, y0, x1, y1}, {x1, y1, x0, y1}, {x0, y1, x0, y0}};
}

struct Disc {
  double x, y, r;
  int id;
};

/// Range along a ray from (px,py) in direction a to the nearest segment or disc.
inline double cast(double px, double py, double a, const std::vector<Segment>& segs,
                   const std::vector<Disc>& discs, double r_max, int& hit_id, bool& robot) {
  const double dx = std::cos(a), dy = std::sin(a);
  double best = std::numeric_limits<double>::infinity();
  hit_id = -1;
  robot = false;
  for (const Segment& s : segs) {
    const double ex = s.x1 - s.x0, ey = s.y1 - s.y0;
    const double den = dx * (-ey) - dy * (-ex);
    if (std::abs(den) < 1e-12)
      continue;
    const double wx = s.x0 - px, wy = s.y0 - py;
    const double t = (wx * (-ey) - wy * (-ex)) / den;
    const double u = (dx * wy - dy * wx) / den;
    if (t > 1e-9 && u >= 0 && u <= 1 && t < best) {
      best = t;
      robot = false;
    }
  }
  for (const Disc& d : discs) {
    const double ox = px - d.x, oy = py - d.y;
    const double b = dx * ox + dy * oy;
    const double c = ox * ox + oy * oy - d.r * d.r;
    const double disc = b * b - c;
    if (disc < 0)
      continue;
    const double t = -b - std::sqrt(disc);
    if (t > 0 && t < best) {
      best = t;
      hit_id = d.id;
      robot = true;
    }
  }
  return best <= r_max ? best : std::numeric_limits<double>::infinity();
}

/// Fills a 360-degree scan of `rays` rays (first at -pi + pi/rays).
template <class T, int N>
void scan_at(const Pose2<T>& pose, const std::vector<Segment>& segs, const std::vector<Disc>& discs,
             RayScan<T, N>& scan, int rays = N, double r_max = 5.0) {
  scan.clear();
  scan.full_circle = true;
  scan.range_max = T(r_max);
  for (int k = 0; k < rays; ++k) {
    const double a = -M_PI + (k + 0.5) * 2 * M_PI / rays;
    int id;
    bool robot;
    const double r =
        cast(double(pose.x), double(pose.y), double(pose.theta) + a, segs, discs, r_max, id, robot);
    const HitClass c =
        std::isinf(r) ? HitClass::kNone : (robot ? HitClass::kRobot : HitClass::kStatic);
    (void)scan.push_back(T(a), T(r), c, id);
  }
}

inline double seg_distance(double px, double py, const Segment& s) {
  const double ex = s.x1 - s.x0, ey = s.y1 - s.y0;
  const double l2 = ex * ex + ey * ey;
  double u = l2 > 0 ? ((px - s.x0) * ex + (py - s.y0) * ey) / l2 : 0;
  u = std::max(0.0, std::min(1.0, u));
  return std::hypot(px - (s.x0 + u * ex), py - (s.y0 + u * ey));
}

/// Outcome of a single-robot run.
struct RunResult {
  bool delivered = false;
  double time = 0;
  double min_clearance = std::numeric_limits<double>::infinity();
  double moved_last_10s = 0;  ///< largest distance from the final position over the last 10 s
  Pose2<double> final_pose;
  int circulation_episodes = 0;
};

/// Runs one goal-seeking robot among thin walls with T_c = 0.1 s and 5 sub-steps.
template <class T, int N = 360>
RunResult run_goal(GoalController<T, N>& ctl, Pose2<double> pose, Vec2<double> goal,
                   const std::vector<Segment>& segs, double t_max) {
  RunResult res;
  RayScan<T, N> scan;
  const double tc = 0.1;
  std::vector<Pose2<double>> trail;
  const double r = double(ctl.params().radius);
  for (int k = 0; k < static_cast<int>(t_max / tc); ++k) {
    const Pose2<T> pt{T(pose.x), T(pose.y), T(pose.theta)};
    scan_at(pt, segs, {}, scan);
    Command<T> cmd;
    const Status s = ctl.step(pt, Vec2<T>(T(goal.x()), T(goal.y())), scan, T(tc), cmd);
    res.time = k * tc;
    if (s == Status::kDelivered) {
      res.delivered = true;
      break;
    }
    const Command<double> c{double(cmd.v), double(cmd.omega)};
    for (int sub = 0; sub < 5; ++sub) {
      pose = integrate_unicycle(pose, c, tc / 5);
      for (const Segment& sg : segs) {
        res.min_clearance = std::min(res.min_clearance, seg_distance(pose.x, pose.y, sg) - r);
      }
    }
    trail.push_back(pose);
  }
  res.final_pose = pose;
  res.circulation_episodes = ctl.info().circulation_episodes;
  const std::size_t w = 100;
  for (std::size_t i = trail.size() > w ? trail.size() - w : 0; i < trail.size(); ++i) {
    res.moved_last_10s =
        std::max(res.moved_last_10s, std::hypot(trail[i].x - pose.x, trail[i].y - pose.y));
  }
  return res;
}

/// The trap arenas of method.md §6.2.
inline std::vector<Segment> trap(const char* name) {
  std::vector<Segment> s = box_walls(-1, 11, -5, 5);
  const std::string n(name);
  if (n == "wall" || n == "dish")
    s.push_back({6, -2, 6, 2});
  if (n == "dish") {
    s.push_back({5.4, 2, 6, 2});
    s.push_back({5.4, -2, 6, -2});
  }
  if (n == "U2" || n == "U3") {
    const double x0 = n == "U2" ? 4 : 3;
    s.push_back({6, -1.5, 6, 1.5});
    s.push_back({x0, 1.5, 6, 1.5});
    s.push_back({x0, -1.5, 6, -1.5});
  }
  return s;
}

}  // namespace vpf::testing
