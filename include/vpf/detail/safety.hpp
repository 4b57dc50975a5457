// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// Internal: the safety layer every controller ends its step with (method.md §2.6, "Safety
/// layer"): the front-sector and swept-corridor speed limit, the last-line bound on the
/// command, and the scan clearances a step reports. Not API: may change without notice.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

#include <vpf/config.hpp>
#include <vpf/detail/rays.hpp>
#include <vpf/params.hpp>
#include <vpf/scan.hpp>
#include <vpf/types.hpp>

namespace vpf::detail {

/// The highest speed from which the drive stops within `room` [m]: the root of
/// v (T_c + latency) + v^2 / (2 a_brake) = room, in a form without cancellation
/// (v = 2 room / (tau + sqrt(tau^2 + 2 room / a))); a_brake = 0 is a drive that stops at once.
template <class T>
T braking_speed(T room, const Params<T>& p) noexcept {
  if (!(room > T(0))) {
    return T(0);
  }
  const T tau = p.control_period + p.command_latency;
  const T reach = p.a_brake > T(0) ? T(2) * room / p.a_brake : T(0);
  return T(2) * room / (tau + std::sqrt(tau * tau + reach));
}

/// Safety layer (§2.6): limits v by the minimum clearance over rays within the front sector,
/// and by the free travel along the swept corridor of the body.
///
/// The sector alone misses returns beside the robot: driving at a shallow angle toward a
/// station face (pushed by the keep-right term in a crowd), the closest part of the face is
/// outside +-60 degrees and the disc closed in at up to v cos 60 until it touched. Moving
/// forward by s, the disc reaches a return p (robot frame) only if p_x > 0 and |p_y| < r,
/// at s = p_x - sqrt(r^2 - p_y^2); that distance is limited like a clearance. The corridor
/// is the body itself, not inflated: gaps of r + 0.05 per side (clutter) must stay passable.
///
/// Braking (issue #19): a real drive acts `command_latency` after the scan and then
/// decelerates at a_brake at most, so a command v it holds for a control period is only safe
/// if the robot can still stop within the free distance d = c - c_stop after it:
/// v (T_c + latency) + v^2 / (2 a_brake) <= d. A robot return (kRobot) closes from both sides;
/// the other robot brakes by the same rule, so each may count on half the gap (the
/// reciprocity ORCA assumes). With the slow band above, this binds only for robots ahead.
/// False only when a return at angle a (in (-pi, pi]) and range r [m] is surely outside the
/// forward corridor |p_y| < radius, p_x > 0: behind (|a| > 1.58 > pi/2), or off to the side,
/// by sin|a| >= (2/pi) min(|a|, 1.5) with 0.1 % slack for rounding. Why: it spares the sin and
/// cos of almost every ray and never changes which rays are tested.
template <class T>
bool may_enter_corridor(T a, T r, T radius) noexcept {
  const T abs_a = std::abs(a);
  if (abs_a > T(1.58)) {
    return false;
  }
  return !(r * T(0.6366) * std::min(abs_a, T(1.5)) > radius * T(1.001));
}

/// The arc (p.safety_arc): a command (v, omega) held drives the disc's centre round a circle
/// of radius R = v / omega about (0, R) in the robot frame (a braking drive that slows both
/// wheels alike keeps that circle). Mirrored to a left turn, a return p at distance rho from
/// the centre of the circle and at angle phi_p round it from the start is reached when the
/// centre comes within r of it, (R - rho)^2 + 4 R rho sin^2((phi_p - phi) / 2) = r^2, first
/// at phi_c = phi_p - 2 asin(sqrt((r^2 - (rho - R)^2) / (4 R rho))), after the travel
/// s = R phi_c, which is limited like a clearance. Why: the straight corridor
/// misses a corner beside a robot turning toward it; an escape rounding a station's corner at
/// omega = 1 rad/s and 0.33 m/s touched it from 0.036 m (warehouse_1000 seed 0 with
/// slide_clearance 0.1, robot S246 at 61 s). Computed only for returns closer than
/// `c_reach` (nothing farther changes the limit) and for turns tighter than 1 km; negative
/// when the disc already overlaps the return ahead on the arc.
template <class T>
T arc_travel(T px, T py, T v, T omega, T radius) noexcept {
  const T inf = std::numeric_limits<T>::infinity();
  if (!(v > T(0)) || !(std::abs(omega) * T(1000) > v)) {
    return inf;
  }
  const T big_r = v / std::abs(omega);
  const T y = omega > T(0) ? py : -py;  // mirrored to a left turn
  const T rho = std::sqrt(px * px + (big_r - y) * (big_r - y));
  // rho - R as (rho^2 - R^2) / (rho + R) and the contact angle by its half-angle sine: no
  // cancellation, so that a wide arc in float gives the straight corridor's travel
  const T e = (px * px + y * y - T(2) * y * big_r) / (rho + big_r);
  if (!(std::abs(e) < radius)) {
    return inf;
  }
  const T phi_p = std::atan2(px, big_r - y);  // 0 at the start, growing with the travel
  if (!(phi_p > T(0))) {
    return inf;  // behind on the arc
  }
  const T half =
      std::asin(std::min(T(1), std::sqrt((radius * radius - e * e) / (T(4) * big_r * rho))));
  return big_r * (phi_p - T(2) * half);
}

/// `dir`: unit(scan.angle[k]) for every ray (RayDirections::of(scan)), or null to compute
/// them here: a ray whose angle is already in (-pi, pi] takes its direction from it.
/// `omega` [rad/s]: the command's turn rate, for p.safety_arc.
template <class T, int N>
T safety_limit(const RayScan<T, N>& scan, const Params<T>& p, T v, const Vec2<T>* dir = nullptr,
               T omega = T(0)) noexcept {
  T c_front = std::numeric_limits<T>::infinity();
  T c_robot = std::numeric_limits<T>::infinity();  // the part of c_front that is robots
  const T r2 = p.radius * p.radius;
  // the arc's returns: those closer than c_reach, as nothing farther can bind the limit below
  // (past the slow band, and past the braking room of v, twice that for a robot, which counts
  // on half the gap); computed only with the option on
  const bool arc = p.safety_arc && v > T(0) && omega != T(0);
  T c_reach = T(0);
  if (arc) {
    const T tau = p.control_period + p.command_latency;
    const T room = v * tau + (p.a_brake > T(0) ? v * v / (T(2) * p.a_brake) : T(0));
    c_reach = p.c_stop + std::max(p.c_slow, T(2) * room);
  }
  for (int k = 0; k < scan.count; ++k) {
    T r;
    bool has_return;
    if (!ray_range(scan, k, r, has_return) || !has_return) {
      continue;
    }
    const T a = wrap(scan.angle[static_cast<std::size_t>(k)]);
    T c = std::numeric_limits<T>::infinity();
    if (std::abs(a) < p.safety_sector) {
      c = r - p.radius;
    }
    // the return in the robot frame; wrap() leaves an angle in (-pi, pi] as it is, so dir[k]
    // is then unit(a) bit for bit
    const auto point = [&]() {
      const bool cached = dir != nullptr && a == scan.angle[static_cast<std::size_t>(k)];
      return Vec2<T>(r * (cached ? dir[k].x() : std::cos(a)),
                     r * (cached ? dir[k].y() : std::sin(a)));
    };
    if (may_enter_corridor(a, r, p.radius)) {
      const Vec2<T> q = point();
      if (q.x() > T(0) && q.y() * q.y() < r2) {
        c = std::min(c, q.x() - std::sqrt(r2 - q.y() * q.y()));
      }
    }
    if (arc && r - p.radius < c_reach) {
      const Vec2<T> q = point();
      c = std::min(c, std::max(T(0), arc_travel(q.x(), q.y(), v, omega, p.radius)));
    }
    c_front = std::min(c_front, c);
    if (scan.hit[static_cast<std::size_t>(k)] == HitClass::kRobot) {
      c_robot = std::min(c_robot, c);
    }
  }
  if (!std::isfinite(c_front)) {
    return v;
  }
  if (c_front < p.c_stop) {
    return std::min(v, T(0));
  }
  v = std::min(v, braking_speed(c_front - p.c_stop, p));
  if (std::isfinite(c_robot)) {
    v = std::min(v, braking_speed(T(0.5) * (c_robot - p.c_stop), p));
  }
  if (p.c_slow > T(0)) {
    const T f = std::max(T(0.1), std::min(T(1), (c_front - p.c_stop) / p.c_slow));
    v = std::min(v, p.v_max * f);
  }
  return v;
}

/// Sliding along contact (docs/method-extensions.md §5.4): the nearest return closer than
/// p.slide_clearance takes from the desired velocity `v_r` (world frame) its part toward that
/// return; then the nearest return in the band that the result still points into does the
/// same, among the returns more than 45 degrees from the first (in the band, a flat face's
/// returns lie within 31 degrees of its normal, a disc's within 27). Why: pressed against a station
/// or a robot held still, the VP sum can point a few degrees into it; the safety layer then holds
/// the robot at v = 0 facing it, and it turns on the spot until the stuck rule takes it
/// (warehouse_1000's knots). Without the part into the contact the heading law turns it along the
/// contact, out of the front sector, and it drives. A return's direction is the normal of a flat
/// face or a disc at its nearest point. Two passes serve a robot wedged between two contacts; what
/// still points into a third is left to the safety layer, as before. `nearest` [m]: the scan's
/// nearest return (a bound is enough); nothing within the band, nothing is computed.
template <class T, int N>
Vec2<T> slide_along_contact(Vec2<T> v_r, const Pose2<T>& pose, const RayScan<T, N>& scan,
                            const Params<T>& p, T nearest) noexcept {
  if (!(p.slide_clearance > T(0)) || !(nearest < p.slide_clearance)) {
    return v_r;
  }
  Vec2<T> first = Vec2<T>::Zero();
  for (int pass = 0; pass < 2; ++pass) {
    T best = p.slide_clearance;
    Vec2<T> into_contact = Vec2<T>::Zero();
    for (int k = 0; k < scan.count; ++k) {
      T r;
      bool has_return;
      if (!ray_range(scan, k, r, has_return) || !has_return || !(r - p.radius < best)) {
        continue;
      }
      const Vec2<T> d = unit(pose.theta + scan.angle[static_cast<std::size_t>(k)]);
      if (pass == 1 && (!(v_r.dot(d) > T(0)) || d.dot(first) > T(0.70710678118654752))) {
        continue;
      }
      best = r - p.radius;
      into_contact = d;
    }
    const T into = v_r.dot(into_contact);
    if (into > T(0)) {
      v_r -= into * into_contact;
    }
    first = into_contact;
  }
  return v_r;
}

/// Last line of defence: a finite command within the limits, or a stop.
template <class T>
Command<T> bounded(Command<T> cmd, const Params<T>& p) noexcept {
  if (!all_finite(cmd.v, cmd.omega)) {
    return {};
  }
  cmd.v = clamp(cmd.v, -p.v_max, p.v_max);
  cmd.omega = clamp(cmd.omega, -p.omega_max, p.omega_max);
  return cmd;
}

/// Minimum clearance to static and robot returns of a scan.
template <class T, int N>
void scan_clearances(const RayScan<T, N>& scan, T radius, T& c_static_out,
                     T& c_robot_out) noexcept {
  // in locals, written once: the minima kept in the outputs went through memory every ray (the
  // outputs may alias the scan), a store-to-load chain that was a tenth of a controller step
  T c_static = std::numeric_limits<T>::infinity();
  T c_robot = std::numeric_limits<T>::infinity();
  for (int k = 0; k < scan.count; ++k) {
    T r;
    bool has_return;
    if (!ray_range(scan, k, r, has_return) || !has_return) {
      continue;
    }
    if (scan.hit[static_cast<std::size_t>(k)] == HitClass::kRobot) {
      c_robot = std::min(c_robot, r - radius);
    } else {
      c_static = std::min(c_static, r - radius);
    }
  }
  c_static_out = c_static;
  c_robot_out = c_robot;
}

}  // namespace vpf::detail
