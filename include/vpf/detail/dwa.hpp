// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// Internal: the dynamic window approach (Fox, Burgard & Thrun 1997), the baseline that
/// GoalController runs for Params::method = kDwa (issue #23). Not API: may change without notice.
///
/// Every tick it samples the commands (v, omega) the drive can reach within one control period
/// from the command it gave last (a_brake, turn_accel; an ideal drive reaches every command),
/// follows each one's circular arc over dwa_horizon and drops every arc on which the robot's
/// disc (radius + c_stop) would touch a return of the scan, static or robot alike: DWA knows
/// no classes (a return already within c_stop may not come closer: point_margin). A turn on
/// the spot is admissible unless a return touches the body. Among the arcs left it takes the best
///   G(v, omega) = dwa_w_heading * heading + dwa_w_clearance * clearance + dwa_w_speed * speed,
///   heading   = 1 - |bearing of the goal seen from the arc's end - heading there| / pi,
///   clearance = min(free arc length, dwa_clearance_cap) / dwa_clearance_cap,
///   speed     = v / v_max,
/// each term in [0, 1]; the default weights 2 : 0.2 : 0.2 are the paper's alpha, beta, gamma.
/// Standing is no arc: a robot that faces the goal would score best by standing in front of
/// whatever is in the way, so the commands with v = 0 are taken only when no moving arc is
/// free, and then the one that turns the robot toward the goal best (the rotate-in-place
/// recovery of common implementations), or away from a return inside the margin ahead.
/// The top speed is slowed near the goal by the same 1 - exp(-rho_G / rho_GR) as the VP
/// attraction. The free arc length is exact (disc against point, no time stepping).

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>

#include <vpf/config.hpp>
#include <vpf/detail/heading.hpp>
#include <vpf/detail/rays.hpp>
#include <vpf/params.hpp>
#include <vpf/scan.hpp>
#include <vpf/step_info.hpp>
#include <vpf/types.hpp>

namespace vpf::detail {

inline constexpr int kDwaSpeeds = 9;  ///< speed samples across the window
inline constexpr int kDwaTurns = 21;  ///< turn-rate samples across the window

/// The scan's returns within `reach` of the robot, as points in the robot frame [m].
template <class T, int N>
struct ScanPoints {
  // not value-initialised: a step fills what it reads (16 kB of zeros a step at 1024 rays)
  std::array<Vec2<T>, static_cast<std::size_t>(N)>
      p;  // NOLINT(cppcoreguidelines-pro-type-member-init)
  int count = 0;

  void collect(const RayScan<T, N>& scan, T reach) noexcept {
    count = 0;
    for (int k = 0; k < scan.count; ++k) {
      T r;
      bool has_return;
      if (!ray_range(scan, k, r, has_return) || !has_return || !(r < reach)) {
        continue;
      }
      p[static_cast<std::size_t>(count++)] = r * unit(scan.angle[static_cast<std::size_t>(k)]);
    }
  }
};

/// Arc length the robot's centre travels from the origin (heading +x) at speed v > 0 and turn
/// rate omega before a disc of radius `r_safe` around it touches the point q; 0 when it
/// touches already, +inf when it never does (within a full turn).
template <class T>
T free_arc_length(T v, T omega, const Vec2<T>& q, T r_safe) noexcept {
  const T inf = std::numeric_limits<T>::infinity();
  const T r2 = r_safe * r_safe;
  if (q.squaredNorm() < r2) {
    return T(0);
  }
  // a turn radius beyond 1 km is a straight line (and keeps the circle's arithmetic exact)
  if (!(std::abs(omega) * T(1000) > v)) {
    const T lateral2 = q.y() * q.y();
    if (!(lateral2 < r2) || q.x() <= T(0)) {
      return inf;
    }
    return q.x() - std::sqrt(r2 - lateral2);
  }
  // the centre runs on a circle of radius |rho| around c = (0, rho), rho = v / omega, counter-
  // clockwise for omega > 0; it is within r_safe of q while its angle around c is within delta
  // of q's (law of cosines)
  const T rho = v / omega;
  const T radius = std::abs(rho);
  const Vec2<T> d = q - Vec2<T>(T(0), rho);
  // |dist - radius| >= r_safe: the circle never comes within r_safe (no root needed)
  const T dist2 = d.squaredNorm();
  const T outer = radius + r_safe, inner = radius - r_safe;
  if (!(dist2 < outer * outer) || (inner > T(0) && !(dist2 > inner * inner))) {
    return inf;
  }
  const T dist = std::sqrt(dist2);
  if (!(dist > T(0))) {
    return inf;
  }
  const T cos_delta = (radius * radius + dist2 - r2) / (T(2) * radius * dist);
  if (!(cos_delta < T(1))) {
    return inf;
  }
  const T delta = cos_delta > T(-1) ? std::acos(cos_delta) : kPi<T>;
  const T start = rho > T(0) ? -kPi<T> / T(2) : kPi<T> / T(2);  // the origin's angle around c
  const T ahead = (omega > T(0) ? T(1) : T(-1)) * wrap(std::atan2(d.y(), d.x()) - start);
  const T to_edge = (ahead < T(0) ? ahead + T(2) * kPi<T> : ahead) - delta;
  return to_edge <= T(0) ? T(0) : radius * to_edge;
}

/// The distance the robot's centre must keep from the return q (robot frame): r_safe, or for a
/// return already inside it (the laser's noise puts one there beside a wall) a little less than
/// it is now, not below the body radius: an arc may not take the robot closer to it, but may
/// take it away. Without this no arc, not even a turn on the spot, was admissible beside a
/// wall within c_stop, and the robot stood there for good (transfer_2, issue #23).
template <class T>
T point_margin(const Vec2<T>& q, T radius, T r_safe) noexcept {
  const T d2 = q.squaredNorm();
  if (!(d2 < r_safe * r_safe)) {
    return r_safe;
  }
  return std::max(radius, std::sqrt(d2) - T(1e-3));
}

/// The nearest of the points ahead (x > 0) within r_safe of the centre, or -1.
template <class T, int N>
int nearest_ahead(const ScanPoints<T, N>& points, T r_safe) noexcept {
  int k_best = -1;
  T best = r_safe * r_safe;
  for (int k = 0; k < points.count; ++k) {
    const Vec2<T>& q = points.p[static_cast<std::size_t>(k)];
    const T d2 = q.squaredNorm();
    if (q.x() > T(0) && d2 < best) {
      best = d2;
      k_best = k;
    }
  }
  return k_best;
}

/// Pose reached from the origin (heading +x) after time t at (v, omega).
template <class T>
Pose2<T> arc_pose(T v, T omega, T t) noexcept {
  const T th = omega * t;
  if (std::abs(omega) < T(1e-9)) {
    return Pose2<T>{v * t, T(0), T(0)};
  }
  return Pose2<T>{v / omega * std::sin(th), v / omega * (T(1) - std::cos(th)), th};
}

/// One DWA command toward `goal` (world frame) from `last` (the command given last, taken as
/// the velocity the robot has). Sets `mode` to kAvoid while a return is within rho_OR.
template <class T, int N>
Command<T> dwa_command(const Pose2<T>& pose, const Vec2<T>& goal, const RayScan<T, N>& scan,
                       const Command<T>& last, const Params<T>& p, ScanPoints<T, N>& points,
                       Mode& mode) noexcept {
  const T tc = p.control_period;
  const T h = p.dwa_horizon;
  const Vec2<T> d = goal - pose.position();
  const T rho_g = d.norm();
  const T v_cap = std::max(p.v_min, goal_speed(p, rho_g));
  // the window: what the drive reaches in one period (an ideal drive: everything)
  T v_lo = p.v_min, v_hi = v_cap;
  if (p.a_brake > T(0)) {
    v_lo = std::max(v_lo, last.v - p.a_brake * tc);
    v_hi = std::min(v_hi, last.v + p.a_brake * tc);
    if (v_lo > v_hi) {  // faster than the goal allows: brake as hard as the drive can
      v_hi = v_lo;
    }
  }
  T w_lo = -p.omega_max, w_hi = p.omega_max;
  if (p.turn_accel > T(0)) {
    w_lo = std::max(w_lo, last.omega - p.turn_accel * tc);
    w_hi = std::min(w_hi, last.omega + p.turn_accel * tc);
    if (w_lo > w_hi) {
      w_lo = w_hi = clamp(last.omega, -p.omega_max, p.omega_max);
    }
  }
  const T r_safe = p.radius + p.c_stop;
  points.collect(scan, std::max(v_hi, T(0)) * h + r_safe);
  // goal in the robot frame
  const Vec2<T> g(d.dot(unit(pose.theta)), d.dot(perp(Vec2<T>(unit(pose.theta)))));
  T best = -std::numeric_limits<T>::infinity();
  T best_standing = -std::numeric_limits<T>::infinity();
  Command<T> cmd{v_lo, T(0)};
  Command<T> standing = cmd;
  for (int i = 0; i < kDwaSpeeds; ++i) {
    const T v = v_lo + (v_hi - v_lo) * T(i) / T(kDwaSpeeds - 1);
    for (int j = 0; j < kDwaTurns; ++j) {
      const T w = w_lo + (w_hi - w_lo) * T(j) / T(kDwaTurns - 1);
      // admissible: free over the whole horizon (standing still: not touching now)
      const T need = v * h;
      T free_len = std::numeric_limits<T>::infinity();
      bool admissible = true;
      for (int k = 0; k < points.count && admissible; ++k) {
        const Vec2<T>& q = points.p[static_cast<std::size_t>(k)];
        const T r_q = point_margin(q, p.radius, r_safe);
        const T l = v > T(0) ? free_arc_length(v, w, q, r_q)
                             : (q.squaredNorm() < p.radius * p.radius ? T(0) : free_len);
        free_len = std::min(free_len, l);
        admissible = v > T(0) ? free_len >= need : free_len > T(0);
      }
      if (!admissible) {
        continue;
      }
      const Pose2<T> end = arc_pose(v, w, h);
      const Vec2<T> to_goal = g - end.position();
      const T heading =
          T(1) - std::abs(wrap(std::atan2(to_goal.y(), to_goal.x()) - end.theta)) / kPi<T>;
      const T clearance = std::min(free_len, p.dwa_clearance_cap) / p.dwa_clearance_cap;
      if (!(v > T(0))) {
        if (heading > best_standing) {
          best_standing = heading;
          standing = Command<T>{v, w};
        }
        continue;
      }
      const T score =
          p.dwa_w_heading * heading + p.dwa_w_clearance * clearance + p.dwa_w_speed * (v / p.v_max);
      if (score > best) {
        best = score;
        cmd = Command<T>{v, w};
      }
    }
  }
  if (!(best > -std::numeric_limits<T>::infinity()) &&
      best_standing > -std::numeric_limits<T>::infinity()) {
    cmd = standing;
    // a return inside the margin ahead blocks every arc: turning toward the goal keeps facing
    // it, so the turn goes away from it until an arc opens (two robots that started side by
    // side within c_stop stood there for good otherwise: transfer_2, issue #23)
    const int k = nearest_ahead(points, r_safe);
    if (k >= 0) {
      cmd.omega = points.p[static_cast<std::size_t>(k)].y() > T(0) ? w_lo : w_hi;
    }
  }
  for (int k = 0; k < points.count; ++k) {
    if (points.p[static_cast<std::size_t>(k)].norm() - p.radius < p.rho_or) {
      mode = Mode::kAvoid;
      break;
    }
  }
  return cmd;
}

}  // namespace vpf::detail
