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
#include <cstdint>
#include <cstring>
#include <limits>
#include <type_traits>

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

/// A bit set of hashed grid cells a little over 2 tol wide that hold a point: a point within
/// tol of c (|dx|, |dy| < tol) lies in c's cell or in the neighbour on the side of c's offset,
/// in each axis, so four clear bits prove that none is near c. StationaryRobots asks it before
/// the atan2, search and window of its exact test: in a moving crowd that spares almost every
/// robot return (issue #21); a set bit (a point near, or another cell hashed onto the same bit)
/// leaves the exact test to decide, so the answers are the same.
template <class T>
class CentreGrid {
 public:
  static constexpr int kWords = 32;  ///< 2,048 bits: 256 bytes

  /// Empties the grid, for points within `tol` [m] (> 0 and finite, else the grid is off and
  /// may_hold() always true).
  void clear(T tol) noexcept {
    bits_.fill(0);
    tol_ = tol > T(0) && std::isfinite(tol) ? tol : T(0);
    // cells of 2.02 tol: |x_o - x_c| < tol is under 0.495 cells, and the 0.005 covers the
    // rounding of the divisions
    cell_ = T(2.02) * tol_;
  }

  void insert(const Vec2<T>& c) noexcept {
    T gx;
    T gy;
    if (!(tol_ > T(0))) {
      return;
    }
    if (!coords(c, gx, gy)) {
      tol_ = T(0);  // a point too far out to index: the grid is off until clear()
      return;
    }
    set(bit(static_cast<std::int64_t>(std::floor(gx)), static_cast<std::int64_t>(std::floor(gy))));
  }

  /// False only when no inserted point lies within `tol` of c in both axes; `tol` must be the
  /// one the grid was cleared for (else true).
  bool may_hold(const Vec2<T>& c, T tol) const noexcept {
    T gx;
    T gy;
    if (!(tol_ > T(0)) || tol != tol_ || !coords(c, gx, gy)) {
      return true;
    }
    const T fx = std::floor(gx);
    const T fy = std::floor(gy);
    const auto ix = static_cast<std::int64_t>(fx);
    const auto iy = static_cast<std::int64_t>(fy);
    const std::int64_t nx = gx - fx < T(0.5) ? ix - 1 : ix + 1;
    const std::int64_t ny = gy - fy < T(0.5) ? iy - 1 : iy + 1;
    return test(bit(ix, iy)) || test(bit(nx, iy)) || test(bit(ix, ny)) || test(bit(nx, ny));
  }

 private:
  static std::size_t bit(std::int64_t ix, std::int64_t iy) noexcept {
    const std::uint64_t h = static_cast<std::uint64_t>(ix) * 0x9E3779B97F4A7C15ULL ^
                            static_cast<std::uint64_t>(iy) * 0xC2B2AE3D27D4EB4FULL;
    return static_cast<std::size_t>(h >> 53);  // the top 11 bits
  }

  void set(std::size_t b) noexcept { bits_[b >> 6] |= std::uint64_t{1} << (b & 63U); }

  bool test(std::size_t b) const noexcept { return ((bits_[b >> 6] >> (b & 63U)) & 1U) != 0; }

  // c in cells; false where it is too far out (or not finite) to index
  bool coords(const Vec2<T>& c, T& gx, T& gy) const noexcept {
    gx = c.x() / cell_;
    gy = c.y() / cell_;
    return std::abs(gx) < T(1e9) && std::abs(gy) < T(1e9);
  }

  std::array<std::uint64_t, kWords> bits_{};
  T tol_ = T(0);
  T cell_ = T(0);
};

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
/// Scratch of StationaryRobots::classify() for one step (see vpf::Workspace).
template <class T, int MaxRays>
struct StationaryScratch {
  RayScan<T, MaxRays> out{};                 ///< the scan with standing robots marked static
  std::array<bool, MaxRays> centre_valid{};  ///< ray k is a robot return (centre[k] is set)
  std::array<Vec2<T>, MaxRays> centre{};     ///< the robot centre ray k implies [m, world]
  /// centre[k] is the exact one (its own sine and cosine), not the one from the ray's
  /// robot-frame unit vector, which can be a few ulps off
  std::array<bool, MaxRays> centre_exact{};
  std::array<T, MaxRays> range{};    ///< ray k's range, where centre_valid [m]
  std::array<T, MaxRays> nearest{};  ///< a snapshot's selection of the nearest
};

template <class T, int MaxRays>
class StationaryRobots {
  static_assert(MaxRays <= 65535, "ray indices are kept in 16 bits");

 public:
  /// Robot returns a snapshot keeps: all of them up to this many, else the nearest ones. A
  /// robot close by covers 40-50 rays of a 360-ray laser, so this is four such neighbours all
  /// round; in a crowd (warehouse_1000's docks) the farther returns are not remembered, and a
  /// robot seen only by them is not known to stand until it comes nearer.
  static constexpr int kSnapshotReturns = MaxRays < 192 ? MaxRays : 192;

  void reset() noexcept {
    clock_ = T(0);
    standing_ahead_ = std::numeric_limits<T>::infinity();
    old_.valid = false;
    new_.valid = false;
  }

  /// Returns `scan` with the returns of standing robots marked static: `scan` itself when
  /// there are none (the common case costs no copy), else a copy in `ws`. Valid until the
  /// next use of `ws` and while `scan` lives. `dir`: unit(scan.angle[k]) for every ray
  /// (RayDirections::of(scan)), or null: the same result, but a robot return's implied centre
  /// then costs a sine and a cosine only where a decision could turn on its last few ulps
  /// (issue #21).
  const RayScan<T, MaxRays>& classify(const Pose2<T>& pose, const RayScan<T, MaxRays>& scan,
                                      const Params<T>& p, T dt, StationaryScratch<T, MaxRays>& ws,
                                      const Vec2<T>* dir = nullptr) noexcept {
    bool copied = false;
    clock_ += dt;
    standing_ahead_ = std::numeric_limits<T>::infinity();
    if (!(p.stationary_time > T(0))) {
      return scan;
    }
    const T tol = std::max(p.est_v_threshold * p.stationary_time, T(0.02));
    const Vec2<T> p_W = pose.position();
    const Vec2<T> h = dir != nullptr ? unit(pose.theta) : Vec2<T>(T(1), T(0));
    // the loop's invariants in locals: a bool stored may alias them, and they were read back
    // from memory every ray (issue #21)
    const int n = scan.count;
    const T radius = p.radius;
    for (int k = 0; k < n; ++k) {
      const auto ku = static_cast<std::size_t>(k);
      T r;
      bool has_return;
      const bool valid =
          scan.hit[ku] == HitClass::kRobot && ray_range(scan, k, r, has_return) && has_return;
      ws.centre_valid[ku] = valid;
      if (valid) {
        ws.range[ku] = r;
        if (dir != nullptr) {
          // component by component: an Eigen temporary went through the stack as two halves
          // read back as one, a store-forwarding stall that was a fifth of this function
          const Vec2<T>& u = dir[ku];
          const T reach = r + radius;
          ws.centre[ku] = Vec2<T>(p_W.x() + reach * (h.x() * u.x() - h.y() * u.y()),
                                  p_W.y() + reach * (h.y() * u.x() + h.x() * u.y()));
          ws.centre_exact[ku] = false;
        } else {
          ws.centre[ku] = p_W + (r + radius) * unit(pose.theta + scan.angle[ku]);
          ws.centre_exact[ku] = true;
        }
      }
    }
    // the old snapshot's ray angles are this scan's when the laser's geometry is unchanged
    // (asked once, at the first robot run: most scans have none)
    int same_angles = -1;
    // one decision per contiguous run of robot rays (one robot, seen over several rays)
    int k = 0;
    while (k < scan.count) {
      if (!ws.centre_valid[static_cast<std::size_t>(k)]) {
        ++k;
        continue;
      }
      int end = k;
      bool any = false;
      while (end < scan.count && ws.centre_valid[static_cast<std::size_t>(end)] &&
             (end == k || same_robot(pose, scan, p, end, ws))) {
        // one match marks the whole run: the rest of it need not be looked up
        if (!any && old_.valid) {
          if (same_angles < 0) {
            same_angles = old_.count == scan.count && old_.angles_key == key_of(scan) ? 1 : 0;
          }
          const auto eu = static_cast<std::size_t>(end);
          // none of the old centres near even the inexact centre: none near the exact one, as
          // CentreGrid's cells leave a hundredth of tol to spare, and the two centres differ
          // by a few ulps of the coordinates (asked to be under a thousandth of tol: always in
          // double, not for a float tens of metres out)
          const T ulps = T(16) * std::numeric_limits<T>::epsilon() *
                         (std::abs(pose.x) + std::abs(pose.y) + ws.range[eu] + std::abs(p.radius));
          const bool none_near = old_.count <= 0 || old_.returns == 0 ||
                                 ((ws.centre_exact[eu] || ulps < T(1e-3) * tol) &&
                                  !old_.grid.may_hold(ws.centre[eu], tol));
          if (!none_near) {
            exact_centre(pose, scan, p, end, ws);
            any = seen_before(ws.centre[eu], tol, same_angles == 1 ? &scan : nullptr);
          }
        }
        ++end;
      }
      if (any && !copied) {
        copy_rays(scan, ws.out);
        copied = true;
      }
      for (int j = k; j < end && any; ++j) {
        const auto ju = static_cast<std::size_t>(j);
        ws.out.hit[ju] = HitClass::kStatic;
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
      take_snapshot(pose, scan, p, tol, ws);
    }
    return copied ? ws.out : scan;
  }

  /// Clearance to the closest return of the last classify() that it marked static and that
  /// lies in the front half-plane (|alpha| < pi/2), like RobotTerm::clearance_ahead [m].
  T standing_ahead() const noexcept { return standing_ahead_; }

 private:
  /// Whether robot return `end` belongs to the run of robot return end - 1 (their implied
  /// centres less than a radius apart): from the centres as they are where the answer cannot
  /// turn on their rounding, else from the exact ones.
  static bool same_robot(const Pose2<T>& pose, const RayScan<T, MaxRays>& scan, const Params<T>& p,
                         int end, StationaryScratch<T, MaxRays>& ws) noexcept {
    const auto eu = static_cast<std::size_t>(end);
    const auto bu = eu - 1;
    if (!ws.centre_exact[eu] || !ws.centre_exact[bu]) {
      const T gap = (ws.centre[eu] - ws.centre[bu]).norm();
      // the two frames' centres differ by a few ulps of the coordinates
      const T slack = T(1e-6) + T(64) * std::numeric_limits<T>::epsilon() *
                                    (std::abs(pose.x) + std::abs(pose.y) + ws.range[eu] +
                                     ws.range[bu] + T(2) * std::abs(p.radius));
      if (gap < p.radius - slack) {
        return true;
      }
      if (gap > p.radius + slack) {
        return false;
      }
      exact_centre(pose, scan, p, end - 1, ws);
      exact_centre(pose, scan, p, end, ws);
    }
    return (ws.centre[eu] - ws.centre[bu]).norm() < p.radius;
  }

  /// ws.centre[k] from ray k's own sine and cosine (the centre every decision is defined by)
  static void exact_centre(const Pose2<T>& pose, const RayScan<T, MaxRays>& scan,
                           const Params<T>& p, int k, StationaryScratch<T, MaxRays>& ws) noexcept {
    const auto ku = static_cast<std::size_t>(k);
    if (!ws.centre_exact[ku]) {
      ws.centre[ku] =
          pose.position() + (ws.range[ku] + p.radius) * unit(pose.theta + scan.angle[ku]);
      ws.centre_exact[ku] = true;
    }
  }

  /// The robot returns of one scan, kept for stationary_time to twice that: a few kilobytes
  /// where a copy of every ray's angle and centre took 25 bytes a ray (issue #21).
  struct Snapshot {
    bool valid = false;
    T time = T(0);
    Pose2<T> pose{};
    int count = 0;                 ///< rays of that scan
    std::uint64_t angles_key = 0;  ///< key_of() its angles
    T first_angle = T(0);          ///< its ray angles' range [rad]
    T last_angle = T(0);
    int returns = 0;                                    ///< robot returns kept, in ray order
    std::array<std::uint16_t, kSnapshotReturns> ray{};  ///< the ray of each
    std::array<Vec2<T>, kSnapshotReturns> centre{};     ///< the robot centre it implied [m]
    CentreGrid<T> grid{};  ///< where the kept centres are, for a quick "none near"
  };

  void take_snapshot(const Pose2<T>& pose, const RayScan<T, MaxRays>& scan, const Params<T>& p,
                     T tol, StationaryScratch<T, MaxRays>& ws) noexcept {
    new_.valid = true;
    new_.time = clock_;
    new_.pose = pose;
    new_.count = scan.count;
    new_.angles_key = key_of(scan);
    new_.first_angle = scan.count > 0 ? scan.angle[0] : T(0);
    new_.last_angle = scan.count > 0 ? scan.angle[static_cast<std::size_t>(scan.count - 1)] : T(0);
    // more robot returns than room: the nearest (range below the kSnapshotReturns-th, and
    // ties in ray order)
    int robot_returns = 0;
    for (int j = 0; j < scan.count; ++j) {
      const auto ju = static_cast<std::size_t>(j);
      if (ws.centre_valid[ju]) {
        ws.nearest[static_cast<std::size_t>(robot_returns++)] = ws.range[ju];
      }
    }
    T cut = std::numeric_limits<T>::infinity();
    int ties = kSnapshotReturns;  // returns at range == cut that fit
    if (robot_returns > kSnapshotReturns) {
      const auto first = ws.nearest.begin();
      std::nth_element(first, first + (kSnapshotReturns - 1), first + robot_returns);
      cut = ws.nearest[static_cast<std::size_t>(kSnapshotReturns - 1)];
      ties = kSnapshotReturns -
             static_cast<int>(std::count_if(first, first + robot_returns, [cut](T r) {
               return r < cut;
             }));
    }
    new_.returns = 0;
    for (int j = 0; j < scan.count && new_.returns < kSnapshotReturns; ++j) {
      const auto ju = static_cast<std::size_t>(j);
      if (!ws.centre_valid[ju]) {
        continue;
      }
      if (robot_returns <= kSnapshotReturns || ws.range[ju] < cut ||
          (ws.range[ju] == cut && ties-- > 0)) {
        const auto n = static_cast<std::size_t>(new_.returns++);
        new_.ray[n] = static_cast<std::uint16_t>(j);
        exact_centre(pose, scan, p, j, ws);  // what later scans are compared with
        new_.centre[n] = ws.centre[ju];
      }
    }
    new_.grid.clear(tol);
    for (int n = 0; n < new_.returns; ++n) {
      new_.grid.insert(new_.centre[static_cast<std::size_t>(n)]);
    }
  }

  /// FNV-1a (a word per angle) over the bits of the ray angles: equal keys are equal angles
  /// (but for a tiny chance), so the snapshot need not keep its own copy of them.
  static std::uint64_t key_of(const RayScan<T, MaxRays>& scan) noexcept {
    using Bits = std::conditional_t<sizeof(T) == 8, std::uint64_t, std::uint32_t>;
    static_assert(sizeof(Bits) == sizeof(T), "angles are hashed by their bits");
    // four interleaved lanes (ray k in lane k mod 4): a step hashes its scan, and one chain of
    // multiplies is 4x slower. Four at a time, each lane in a register: a lane array indexed
    // by k & 3 stayed in memory, and its store-to-load chain was a quarter of classify()
    const auto word = [&scan](int k) {
      Bits bits;
      std::memcpy(&bits, &scan.angle[static_cast<std::size_t>(k)], sizeof(T));
      return static_cast<std::uint64_t>(bits);
    };
    constexpr std::uint64_t kPrime = 1099511628211ULL;
    std::uint64_t h0 = 14695981039346656037ULL;
    std::uint64_t h1 = 1;
    std::uint64_t h2 = 2;
    std::uint64_t h3 = 3;
    int k = 0;
    for (; k + 4 <= scan.count; k += 4) {
      h0 = (h0 ^ word(k)) * kPrime;
      h1 = (h1 ^ word(k + 1)) * kPrime;
      h2 = (h2 ^ word(k + 2)) * kPrime;
      h3 = (h3 ^ word(k + 3)) * kPrime;
    }
    h0 = k < scan.count ? (h0 ^ word(k)) * kPrime : h0;
    h1 = k + 1 < scan.count ? (h1 ^ word(k + 1)) * kPrime : h1;
    h2 = k + 2 < scan.count ? (h2 ^ word(k + 2)) * kPrime : h2;
    return ((h0 * 31 + h1) * 31 + h2) * 31 + h3 + static_cast<std::uint64_t>(scan.count);
  }

  // out = scan, copying only the rays in use
  static void copy_rays(const RayScan<T, MaxRays>& scan, RayScan<T, MaxRays>& out) noexcept {
    out.count = scan.count;
    out.overflow = scan.overflow;
    out.full_circle = scan.full_circle;
    out.range_max = scan.range_max;
    const int n = scan.count < 0 ? 0 : (scan.count > MaxRays ? MaxRays : scan.count);
    for (int j = 0; j < n; ++j) {
      const auto ju = static_cast<std::size_t>(j);
      out.angle[ju] = scan.angle[ju];
      out.range[ju] = scan.range[ju];
      out.hit[ju] = scan.hit[ju];
      out.robot_id[ju] = scan.robot_id[ju];
    }
  }

  // ray j's angle in o's scan: `angles` itself when it has o's angles, else evenly spaced
  // over o's range (a laser whose reported angles move, e.g. mounted off the centre)
  static T angle_of(const Snapshot& o, const RayScan<T, MaxRays>* angles, int j) noexcept {
    if (angles != nullptr) {
      return angles->angle[static_cast<std::size_t>(j)];
    }
    return o.count > 1 ? o.first_angle + (o.last_angle - o.first_angle) * T(j) / T(o.count - 1)
                       : o.first_angle;
  }

  // std::lower_bound of a in o's sorted angles
  static int first_at_least(const Snapshot& o, const RayScan<T, MaxRays>* angles, T a) noexcept {
    return walk_to_bound(
        o.count, o.first_angle, o.last_angle,
        [&o, angles](int j) {
          return angle_of(o, angles, j);
        },
        a, false);
  }

  // a kept centre of o within tol of c among the returns of rays from..to
  static bool near_in(const Snapshot& o, int from, int to, const Vec2<T>& c, T tol) noexcept {
    const auto* first = o.ray.begin();
    const auto* last = o.ray.begin() + o.returns;
    for (const auto* it = std::lower_bound(first, last, static_cast<std::uint16_t>(from));
         it != last && *it <= to; ++it) {
      const Vec2<T> e = o.centre[static_cast<std::size_t>(it - first)] - c;
      // |e| < tol needs both |e_x| and |e_y| below tol: most centres fail that without a root
      if (std::abs(e.x()) < tol && std::abs(e.y()) < tol && e.norm() < tol) {
        return true;
      }
    }
    return false;
  }

  // a robot centre of the old snapshot near c, among the old rays around c's bearing (the
  // kSpan rays either side, circularly)
  bool seen_before(const Vec2<T>& c, T tol, const RayScan<T, MaxRays>* angles) const noexcept {
    const Snapshot& o = old_;
    if (o.count <= 0 || o.returns == 0) {
      return false;
    }
    if (!o.grid.may_hold(c, tol)) {
      return false;
    }
    const Vec2<T> d = c - o.pose.position();
    T a = wrap(std::atan2(d.y(), d.x()) - o.pose.theta);
    while (a < o.first_angle) {
      a += T(2) * kPi<T>;
    }
    const int idx = first_at_least(o, angles, a);  // in [0, count]
    constexpr int kSpan = 6;
    const int n = o.count;
    if (n <= 2 * kSpan) {
      return near_in(o, 0, n - 1, c, tol);  // the window wraps onto every ray
    }
    int lo = idx - kSpan;
    int hi = idx + kSpan;
    if (lo < 0) {
      if (near_in(o, lo + n, n - 1, c, tol)) {
        return true;
      }
      lo = 0;
    }
    if (hi >= n) {
      if (near_in(o, 0, hi - n, c, tol)) {
        return true;
      }
      hi = n - 1;
    }
    return near_in(o, lo, hi, c, tol);
  }

  T clock_ = T(0);
  T standing_ahead_ = std::numeric_limits<T>::infinity();
  Snapshot old_{};
  Snapshot new_{};
};

}  // namespace vpf::detail
