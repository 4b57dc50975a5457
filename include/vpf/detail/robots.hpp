// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// Internal: other robots in the scan (method.md §3): the inter-robot term (normal push and the
/// fixed "keep right" tangent) and StationaryRobots, which turns robots that stand still into
/// static geometry. Not API: may change without notice.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>

#include <vpf/config.hpp>
#include <vpf/detail/rays.hpp>
#include <vpf/params.hpp>
#include <vpf/scan.hpp>
#include <vpf/types.hpp>

namespace vpf::detail {

/// Inter-robot term (§3) from the closest robot return: normal push plus the fixed +pi/2
/// ("keep right") tangent.
template <class T>
struct RobotTerm {
  Vec2<T> velocity = Vec2<T>::Zero();                ///< I [m/s]
  T weight = T(0);                                   ///< w(rho_R; rho_RR)
  T clearance = std::numeric_limits<T>::infinity();  ///< rho_R [m]
  /// closest robot return in the front half-plane (|alpha| < pi/2) [m]: a robot there can
  /// hold this one back, one behind cannot
  T clearance_ahead = std::numeric_limits<T>::infinity();
};

template <class T, int N>
RobotTerm<T> robot_term(const Pose2<T>& pose, const RayScan<T, N>& scan,
                        const Params<T>& p) noexcept {
  RobotTerm<T> out;
  int closest = -1;
  for (int k = 0; k < scan.count; ++k) {
    T r;
    bool has_return;
    if (scan.hit[static_cast<std::size_t>(k)] != HitClass::kRobot ||
        !ray_range(scan, k, r, has_return) || !has_return) {
      continue;
    }
    const T c = r - p.radius;
    if (c < out.clearance) {
      out.clearance = c;
      closest = k;
    }
    if (std::abs(wrap(scan.angle[static_cast<std::size_t>(k)])) < kPi<T> / T(2)) {
      out.clearance_ahead = std::min(out.clearance_ahead, c);
    }
  }
  if (closest < 0 || !(out.clearance < p.rho_rr)) {
    return out;
  }
  const Vec2<T> n = -unit(pose.theta + scan.angle[static_cast<std::size_t>(closest)]);
  out.weight = window_weight(out.clearance, p.rho_rr);
  const T m = T(1) / std::max(out.clearance, p.rho_floor);
  out.velocity = out.weight * m * (p.k_nr * n + p.k_tr * perp(n));
  return out;
}

/// Reclassifies the returns of robots that stand still as static geometry.
///
/// The class separation of §3 gives every robot the fixed "keep right" tangent, which is
/// meant for robots that move and veer themselves. A robot parked at a delivery point 0.35 m
/// from a station face is not one: with the station and the parked robot in different terms
/// (a latched vortex along the face, a keep-right push from the robot) a robot that meets the
/// pair stops between them for good, and the gap closing of §2.2 2b never sees the sub-robot
/// gap between them. Seen as static, the parked robot joins the station's cluster and the
/// vortex leads around both. A return is a standing robot when the centre it implies (hit
/// point + radius along the ray, equal-sized robots) was also the implied centre of a robot
/// return between stationary_time and twice that ago, within est_v_threshold *
/// stationary_time; all rays of the contiguous robot run it belongs to are reclassified.
template <class T, int MaxRays>
class StationaryRobots {
 public:
  void reset() noexcept {
    clock_ = T(0);
    standing_ahead_ = std::numeric_limits<T>::infinity();
    old_.valid = false;
    new_.valid = false;
  }

  /// Returns `scan` with the returns of standing robots marked static: `scan` itself when
  /// there are none (the common case costs no copy), else a copy kept here. Valid until the
  /// next call and while `scan` lives.
  const RayScan<T, MaxRays>& classify(const Pose2<T>& pose, const RayScan<T, MaxRays>& scan,
                                      const Params<T>& p, T dt) noexcept {
    bool copied = false;
    clock_ += dt;
    standing_ahead_ = std::numeric_limits<T>::infinity();
    if (!(p.stationary_time > T(0))) {
      return scan;
    }
    const T tol = std::max(p.est_v_threshold * p.stationary_time, T(0.02));
    const Vec2<T> p_W = pose.position();
    for (int k = 0; k < scan.count; ++k) {
      const auto ku = static_cast<std::size_t>(k);
      T r;
      bool has_return;
      centre_valid_[ku] =
          scan.hit[ku] == HitClass::kRobot && ray_range(scan, k, r, has_return) && has_return;
      if (centre_valid_[ku]) {
        centre_[ku] = p_W + (r + p.radius) * unit(pose.theta + scan.angle[ku]);
      }
    }
    // one decision per contiguous run of robot rays (one robot, seen over several rays)
    int k = 0;
    while (k < scan.count) {
      if (!centre_valid_[static_cast<std::size_t>(k)]) {
        ++k;
        continue;
      }
      int end = k;
      bool any = false;
      while (end < scan.count && centre_valid_[static_cast<std::size_t>(end)] &&
             (end == k ||
              (centre_[static_cast<std::size_t>(end)] - centre_[static_cast<std::size_t>(end - 1)])
                      .norm() < p.radius)) {
        // one match marks the whole run: the rest of it need not be looked up
        any = any || (old_.valid && seen_before(centre_[static_cast<std::size_t>(end)], tol));
        ++end;
      }
      if (any && !copied) {
        copy_rays(scan);
        copied = true;
      }
      for (int j = k; j < end && any; ++j) {
        const auto ju = static_cast<std::size_t>(j);
        out_.hit[ju] = HitClass::kStatic;
        T r;
        bool has_return;
        if (std::abs(wrap(scan.angle[ju])) < kPi<T> / T(2) && ray_range(scan, j, r, has_return)) {
          standing_ahead_ = std::min(standing_ahead_, r - p.radius);
        }
      }
      k = end;
    }
    if (!new_.valid || clock_ - new_.time >= p.stationary_time) {
      old_ = new_;
      new_.valid = true;
      new_.time = clock_;
      new_.pose = pose;
      new_.count = scan.count;
      for (int j = 0; j < scan.count; ++j) {
        const auto ju = static_cast<std::size_t>(j);
        new_.angle[ju] = scan.angle[ju];
        new_.has[ju] = centre_valid_[ju];
        new_.centre[ju] = centre_[ju];
      }
    }
    return copied ? out_ : scan;
  }

  /// Clearance to the closest return of the last classify() that it marked static and that
  /// lies in the front half-plane (|alpha| < pi/2), like RobotTerm::clearance_ahead [m].
  T standing_ahead() const noexcept { return standing_ahead_; }

 private:
  struct Snapshot {
    bool valid = false;
    T time = T(0);
    Pose2<T> pose{};
    int count = 0;
    std::array<T, MaxRays> angle{};
    std::array<bool, MaxRays> has{};
    std::array<Vec2<T>, MaxRays> centre{};
  };

  // out_ = scan, copying only the rays in use
  void copy_rays(const RayScan<T, MaxRays>& scan) noexcept {
    out_.count = scan.count;
    out_.overflow = scan.overflow;
    out_.full_circle = scan.full_circle;
    out_.range_max = scan.range_max;
    const int n = scan.count < 0 ? 0 : (scan.count > MaxRays ? MaxRays : scan.count);
    for (int j = 0; j < n; ++j) {
      const auto ju = static_cast<std::size_t>(j);
      out_.angle[ju] = scan.angle[ju];
      out_.range[ju] = scan.range[ju];
      out_.hit[ju] = scan.hit[ju];
      out_.robot_id[ju] = scan.robot_id[ju];
    }
  }

  // std::lower_bound of a in o's sorted angles, started from where evenly spaced rays put it:
  // a laser's rays are, so the walk is a step or two instead of a binary search's cache misses
  static int first_at_least(const Snapshot& o, T a) noexcept {
    const int n = o.count;
    int g = 0;
    if (n > 1) {
      const T lo = o.angle[0];
      const T span = o.angle[static_cast<std::size_t>(n - 1)] - lo;
      const T x = span > T(0) ? (a - lo) / span * T(n - 1) : T(0);
      g = x > T(0) ? (x < T(n) ? static_cast<int>(x) : n) : 0;
    }
    while (g > 0 && !(o.angle[static_cast<std::size_t>(g - 1)] < a)) {
      --g;
    }
    while (g < n && o.angle[static_cast<std::size_t>(g)] < a) {
      ++g;
    }
    return g;
  }

  // a robot centre of the old snapshot near c, among the old rays around c's bearing
  bool seen_before(const Vec2<T>& c, T tol) const noexcept {
    const Snapshot& o = old_;
    if (o.count <= 0) {
      return false;
    }
    const Vec2<T> d = c - o.pose.position();
    T a = wrap(std::atan2(d.y(), d.x()) - o.pose.theta);
    const T lo = o.angle[0];
    while (a < lo) {
      a += T(2) * kPi<T>;
    }
    const int idx = first_at_least(o, a);
    constexpr int kSpan = 6;
    for (int j = idx - kSpan; j <= idx + kSpan; ++j) {
      // j mod count (idx is in [0, count]: one wrap suffices unless the scan is tiny)
      int jj = j < 0 ? j + o.count : (j >= o.count ? j - o.count : j);
      if (jj < 0 || jj >= o.count) {
        jj = ((j % o.count) + o.count) % o.count;
      }
      const auto ju = static_cast<std::size_t>(jj);
      if (!o.has[ju]) {
        continue;
      }
      const Vec2<T> e = o.centre[ju] - c;
      // |e| < tol needs both |e_x| and |e_y| below tol: most centres fail that without a root
      if (std::abs(e.x()) < tol && std::abs(e.y()) < tol && e.norm() < tol) {
        return true;
      }
    }
    return false;
  }

  T clock_ = T(0);
  T standing_ahead_ = std::numeric_limits<T>::infinity();
  Snapshot old_{};
  Snapshot new_{};
  RayScan<T, MaxRays> out_{};
  std::array<bool, MaxRays> centre_valid_{};
  std::array<Vec2<T>, MaxRays> centre_{};
};

}  // namespace vpf::detail
