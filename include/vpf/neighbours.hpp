// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// What a robot's own firmware knows of the robots around it (method.md §3, issue #19): a
/// fixed-capacity NeighbourTable filled from a radio broadcast (each neighbour's pose and
/// velocity), predicted forward at constant velocity between messages, and the classifier that
/// labels the returns of an unlabelled range scan: a return whose hit point lies within
/// r_j + margin of the predicted centre of neighbour j (and, optionally, no more than a depth
/// beyond that centre's foot on its ray) is a return of robot j.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <type_traits>

#include <vpf/config.hpp>
#include <vpf/detail/rays.hpp>
#include <vpf/kinematics.hpp>
#include <vpf/neighbour_state.hpp>
#include <vpf/scan.hpp>
#include <vpf/status.hpp>
#include <vpf/types.hpp>

namespace vpf {

/// One broadcast of a neighbour as the radio delivers it.
template <class T>
struct NeighbourMessage {
  std::int32_t id = -1;  ///< sender's id, >= 0 (the robot_id its returns are labelled with)
  Pose2<T> pose{};       ///< sender's pose in the world when it sent [m, m, rad]
  T v = T(0);            ///< sender's forward speed [m/s]
  T omega = T(0);        ///< sender's turn rate [rad/s]
  T radius = T(0);       ///< sender's body radius [m], >= 0; 0: unknown (NeighbourParams::radius)
  T stamp = T(0);        ///< when `pose` was measured, on the receiver's clock [s]
};

/// Parameters of a NeighbourTable and its classifier.
template <class T>
struct NeighbourParams {
  T margin = T(0.1);    ///< a hit within r_j + margin of j's predicted centre is j's [m], >= 0
  T stale_time = T(1);  ///< an entry older than this is not used [s], > 0
  T radius = T(0.25);   ///< radius of a neighbour whose message gives none [m], > 0
  /// weight of a new message against the entry's prediction to its stamp, (0, 1]; 1 keeps
  /// the newest message as it is
  T smoothing = T(0.3);
  /// a return farther along its ray than the foot of j's predicted centre by more than this is
  /// not j's [m], >= 0 (infinity: no such limit). Why: the half of a disc a robot sees faces
  /// it, so j's own returns lie short of that foot (at the silhouette's edge, by as much as
  /// the prediction is off along the ray); what lies beyond it within the reach is what stands
  /// behind or beside j, a wall or a station, which a wider margin would take for j.
  T depth = kInf<T>;
  std::int32_t self_id = -1;  ///< own id: messages from it (a radio echo) are ignored; -1 none
};

/// The defaults of method.md §3: margin 0.1 m, entries stale after 1 s, radius 0.25 m.
template <class T>
constexpr NeighbourParams<T> default_neighbour_params() noexcept {
  return NeighbourParams<T>{};
}

/// kOk when every field of `p` is finite and in range, else kInvalidParams.
template <class T>
Status validate(const NeighbourParams<T>& p) noexcept {
  const bool ok = all_finite(p.margin, p.stale_time, p.radius, p.smoothing) && p.margin >= T(0) &&
                  p.stale_time > T(0) && p.radius > T(0) && p.smoothing > T(0) &&
                  p.smoothing <= T(1) && p.depth >= T(0);
  return ok ? Status::kOk : Status::kInvalidParams;
}

/// The robots a robot has heard of by radio, at most Capacity of them, stored inline (no heap).
///
/// receive() keeps one entry per id: the first message as it is, then each newer one blended
/// with the entry's prediction to its stamp (weight `smoothing` on the message, on position
/// and heading; speed, turn rate and radius as sent). Why: the sent pose is noisy (a 5 cm
/// sigma puts a neighbour's near face outside a 10 cm margin on about 2 % of messages, and its
/// returns become a static obstacle in front of this robot for a tick), while the sent
/// velocity is what the neighbour drives, so the prediction is good and averaging over a
/// few messages removes most of the noise. Between messages an entry is predicted at
/// constant (v, omega) along the exact arc from its stamp; an entry older than stale_time is
/// not used (and is the first to be overwritten; a message after that starts afresh). When the
/// table is full of fresh entries, a message from a new id replaces the entry whose last position
/// is farthest from the receiver if the new one is nearer, else it is dropped; both are reported as
/// kNeighbourOverflow. Why: the classifier needs the neighbours that can be in the scan, and those
/// are the near ones.
/// @tparam Capacity compile-time number of neighbours, > 0.
template <class T, int Capacity>
class NeighbourTable {
 public:
  static_assert(Capacity > 0, "Capacity must be positive");
  static_assert(std::is_floating_point_v<T>, "T must be a floating-point type");
  static constexpr int kCapacity = Capacity;

  /// A table with the default parameters.
  NeighbourTable() noexcept = default;

  /// A table with parameters `p` (checked by validate(); invalid ones make every call fail).
  explicit NeighbourTable(const NeighbourParams<T>& p) noexcept : params_(p) {}

  /// The parameters in use.
  const NeighbourParams<T>& params() const noexcept { return params_; }

  /// Forgets every neighbour.
  void reset() noexcept {
    for (int i = 0; i < Capacity; ++i) {
      entries_[static_cast<std::size_t>(i)].used = false;
      sync(i);
    }
  }

  /// Entries stored, fresh or stale (0..Capacity).
  int size() const noexcept {
    int n = 0;
    for (const Entry& e : entries_) {
      n += e.used ? 1 : 0;
    }
    return n;
  }

  /// Stores message `m`, received while this robot is at `p_W_self` [m] (world).
  /// @return kOk (stored, or ignored: older than the stored one of its id, or an echo of
  /// self_id), kInvalidMessage (a non-finite field, id < 0 or radius < 0: nothing stored),
  /// kNeighbourOverflow (table full: the farthest entry was replaced, or `m` dropped),
  /// kInvalidParams.
  [[nodiscard]] Status receive(const NeighbourMessage<T>& m, const Vec2<T>& p_W_self) noexcept {
    if (validate(params_) != Status::kOk) {
      return Status::kInvalidParams;
    }
    if (!m.pose.finite() || !all_finite(m.v, m.omega, m.radius, m.stamp) || m.id < 0 ||
        m.radius < T(0)) {
      return Status::kInvalidMessage;
    }
    if (m.id == params_.self_id) {
      return Status::kOk;
    }
    const int known = slot_of(m.id);
    if (known >= 0) {
      const auto ku = static_cast<std::size_t>(known);
      if (m.stamp >= keys_[ku].stamp) {
        blend(entries_[ku], m);  // older messages are ignored
        sync(known);
      }
      return Status::kOk;
    }
    const int free_slot = free_or_stale_slot(m.stamp);
    if (free_slot >= 0) {
      store(free_slot, m);
      return Status::kOk;
    }
    // full of fresh entries: the nearest Capacity neighbours are kept (compared by squared
    // distance: a crowd overflows the table on every message, and roots would dominate); the
    // farthest is scanned for only when the receiver has moved or the farthest changed
    if (!(farthest_ >= 0 && farthest_from_.x() == p_W_self.x() &&
          farthest_from_.y() == p_W_self.y())) {
      int farthest = -1;
      T far_d2 = T(-1);
      for (int i = 0; i < Capacity; ++i) {
        const Key& key = keys_[static_cast<std::size_t>(i)];
        const T d2 = (Vec2<T>(key.x, key.y) - p_W_self).squaredNorm();
        if (d2 > far_d2) {
          far_d2 = d2;
          farthest = i;
        }
      }
      farthest_ = farthest;
      farthest_d2_ = far_d2;
      farthest_from_ = p_W_self;
    }
    if (farthest_ >= 0 && (m.pose.position() - p_W_self).squaredNorm() < farthest_d2_) {
      store(farthest_, m);
    }
    return Status::kNeighbourOverflow;
  }

  /// Drops every entry older than stale_time at time `now` [s] (receive() reuses them anyway;
  /// this only makes size() count fresh entries). A non-finite `now` drops nothing.
  void expire(T now) noexcept {
    for (int i = 0; i < Capacity; ++i) {
      Entry& e = entries_[static_cast<std::size_t>(i)];
      if (e.used && std::isfinite(now) && now - e.msg.stamp > params_.stale_time) {
        e.used = false;
        sync(i);
      }
    }
  }

  /// The pose of neighbour `id` predicted at time `now` [s]; false (and `out` untouched) when
  /// it is unknown, stale, or `now` is not finite.
  bool predicted(std::int32_t id, T now, Pose2<T>& out) const noexcept {
    for (const Entry& e : entries_) {
      if (e.used && e.msg.id == id) {
        return predict(e, now, out);
      }
    }
    return false;
  }

  /// The fresh neighbours predicted at time `now` [s], at most `max` of them, into `out` (in
  /// entry order): position, velocity (the sent speed along the predicted heading) and radius
  /// (NeighbourParams::radius where the message gave none). Returns how many; 0 when `now` is
  /// not finite, the parameters are invalid or `out` is null. What ORCA (kOrca) is told.
  int states(T now, NeighbourState<T>* out, int max) const noexcept {
    if (out == nullptr || validate(params_) != Status::kOk) {
      return 0;
    }
    int n = 0;
    for (const Entry& e : entries_) {
      Pose2<T> p;
      if (n >= max || !e.used || !predict(e, now, p)) {
        continue;
      }
      NeighbourState<T>& s = out[n++];
      s.id = e.msg.id;
      s.position = p.position();
      s.velocity = e.msg.v * unit(p.theta);
      s.radius = e.msg.radius > T(0) ? e.msg.radius : params_.radius;
    }
    return n;
  }

  /// Labels the returns of `scan`, taken at pose `self` (world) at time `now` [s]: a return
  /// whose hit point (range along its ray from the robot centre; -inf counts as 0) lies within
  /// r_j + margin of the predicted centre of a fresh neighbour j, and no more than `depth`
  /// beyond the foot of that centre along its ray, becomes kRobot with id j (the
  /// nearest such neighbour's surface wins), every other return becomes kStatic with id -1;
  /// no-return (kNone, +inf) and invalid (NaN) rays are left as they are. The labels the scan
  /// came with are ignored. On kNonFiniteInput (`self` or `now` not finite) or kInvalidParams
  /// every return is kStatic: an unlabelled scan, which every controller accepts.
  ///
  /// `directions`, when not null, holds unit(scan.angle[k]) for every ray k (the robot-frame
  /// unit vectors a controller's Workspace keeps, detail::RayDirections): the labels are the
  /// same, but a return that is plainly inside or outside a neighbour's reach is told without a
  /// sine and cosine of its own (issue #21); a return within a millimetre of a reach circle, or
  /// claimed by two neighbours, is still measured exactly as without them.
  template <int MaxRays>
  [[nodiscard]] Status classify(const Pose2<T>& self, T now, RayScan<T, MaxRays>& scan,
                                const Vec2<T>* directions = nullptr) const noexcept {
    static_assert(MaxRays <= 65535, "ray indices are kept in 16 bits");
    const int count = scan.count < 0 ? 0 : (scan.count > MaxRays ? MaxRays : scan.count);
    // two plain passes (a select and a fill) that the compiler vectorises: one pass with a
    // branch per ray mispredicted on every edge between returns and no-returns
    for (int k = 0; k < count; ++k) {
      const auto ku = static_cast<std::size_t>(k);
      scan.hit[ku] = scan.hit[ku] == HitClass::kNone ? HitClass::kNone : HitClass::kStatic;
    }
    for (int k = 0; k < count; ++k) {
      scan.robot_id[static_cast<std::size_t>(k)] = -1;
    }
    if (validate(params_) != Status::kOk) {
      return Status::kInvalidParams;
    }
    if (!self.finite() || !std::isfinite(now)) {
      return Status::kNonFiniteInput;
    }
    // the fresh neighbours that can be in the scan, at their predicted centres
    std::array<Vec2<T>, Capacity> centre{};
    std::array<T, Capacity> reach{};
    std::array<std::int32_t, Capacity> id{};
    // the rays that can hit j's reach disc lie within half_width[j] of bearing[j] (robot frame)
    std::array<T, Capacity> bearing{};
    std::array<T, Capacity> half_width{};
    std::array<T, Capacity> distance{};  // of j's predicted centre from `self` [m]
    int n = 0;
    const T horizon = std::isfinite(scan.range_max) ? scan.range_max : kInf<T>;
    for (const Entry& e : entries_) {
      const T r = e.msg.radius > T(0) ? e.msg.radius : params_.radius;
      Pose2<T> p;
      if (!e.used || beyond_horizon(e, now, self.position(), horizon + r + params_.margin) ||
          !predict(e, now, p)) {
        continue;
      }
      const auto nu = static_cast<std::size_t>(n);
      centre[nu] = p.position();
      reach[nu] = r + params_.margin;
      id[nu] = e.msg.id;
      const Vec2<T> d = centre[nu] - self.position();
      const T dist = d.norm();
      if (dist <= horizon + reach[nu]) {
        distance[nu] = dist;
        // a ray farther than asin(reach / dist) from the bearing passes the disc by; the slack
        // covers the rounding of the hit point, so skipping such rays never changes a label.
        // A wider window only adds rays the exact test turns down, so the bearing and the
        // asin need not be exact (issue #21: they were a tenth of classify()): the bearing is
        // within kBearingError of atan2's, and the half width is an upper bound of the asin.
        bearing[nu] = wrap(coarse_atan2(d.y(), d.x()) - self.theta);
        half_width[nu] = dist > T(1.01) * reach[nu]
                             ? asin_upper_bound(reach[nu] / dist) + T(1e-3) + kBearingError
                             : T(4) * kPi<T>;
        ++n;
      }
    }
    if (n == 0) {
      return Status::kOk;
    }
    // neighbour by neighbour over the rays of its bearing interval only; robot_id holds the
    // index of the nearest neighbour found so far (the lowest index wins a tie, as j ascends)
    const bool sorted = sorted_in_two_turns(scan, count);
    // each centre in the robot frame, for the test by `directions`
    const Vec2<T> heading = directions != nullptr ? unit(self.theta) : Vec2<T>(T(1), T(0));
    std::array<Vec2<T>, Capacity> centre_R{};
    for (int j = 0; j < n && directions != nullptr; ++j) {
      const auto ju = static_cast<std::size_t>(j);
      const Vec2<T> d = centre[ju] - self.position();
      centre_R[ju] = Vec2<T>(heading.x() * d.x() + heading.y() * d.y(),
                             heading.x() * d.y() - heading.y() * d.x());
    }
    // best[k]: ray k's excess over the reach of neighbour robot_id[k] (set with it, read only
    // where it is set: no initialisation, and no second hit point for the same comparison);
    // NaN while it has not been measured (a return plainly inside one reach needs no number
    // until a second neighbour claims it)
    std::array<T, MaxRays> best;  // NOLINT(cppcoreguidelines-pro-type-member-init)
    const T unmeasured = std::numeric_limits<T>::quiet_NaN();
    // the rays some neighbour claimed, each once (the last pass relabels only these)
    std::array<std::uint16_t, MaxRays> claimed;  // NOLINT(cppcoreguidelines-pro-type-member-init)
    int claims = 0;
    for (int j = 0; j < n; ++j) {
      const auto ju = static_cast<std::size_t>(j);
      RayRanges ranges;
      bearing_ranges(scan, count, sorted, bearing[ju], half_width[ju], ranges);
      for (int q = 0; q < ranges.n; ++q) {
        const auto qu = static_cast<std::size_t>(q);
        for (int k = ranges.k0[qu]; k < ranges.k1[qu]; ++k) {
          T excess = unmeasured;
          const Reach in = directions != nullptr
                               ? reach_by_direction(self, scan, k, directions[k], centre_R[ju],
                                                    distance[ju], reach[ju], params_.depth)
                               : Reach::kBorderline;
          if (in == Reach::kOutside ||
              (in == Reach::kBorderline &&
               !excess_over_reach(self, scan, k, centre[ju], distance[ju], reach[ju], excess))) {
            continue;
          }
          const auto ku = static_cast<std::size_t>(k);
          if (scan.robot_id[ku] < 0) {
            scan.robot_id[ku] = j;
            best[ku] = excess;
            claimed[static_cast<std::size_t>(claims++)] = static_cast<std::uint16_t>(k);
            continue;
          }
          // a second claimant: both excesses measured exactly, compared as always
          if (std::isnan(best[ku])) {
            const auto iu = static_cast<std::size_t>(scan.robot_id[ku]);
            (void)excess_over_reach(self, scan, k, centre[iu], distance[iu], reach[iu], best[ku]);
          }
          if (std::isnan(excess)) {
            (void)excess_over_reach(self, scan, k, centre[ju], distance[ju], reach[ju], excess);
          }
          if (excess < best[ku]) {
            scan.robot_id[ku] = j;
            best[ku] = excess;
          }
        }
      }
    }
    for (int c = 0; c < claims; ++c) {
      const auto ku = static_cast<std::size_t>(claimed[static_cast<std::size_t>(c)]);
      scan.hit[ku] = HitClass::kRobot;
      scan.robot_id[ku] = id[static_cast<std::size_t>(scan.robot_id[ku])];
    }
    return Status::kOk;
  }

 private:
  struct Entry {
    bool used = false;
    NeighbourMessage<T> msg{};
  };

  /// Up to three index ranges [k0, k1) of rays.
  struct RayRanges {
    int n = 0;
    std::array<int, 3> k0{};
    std::array<int, 3> k1{};
  };

  // the first `count` angles are sorted and in [-2 pi, 2 pi] (as check_scan requires)
  template <int MaxRays>
  static bool sorted_in_two_turns(const RayScan<T, MaxRays>& scan, int count) noexcept {
    for (int k = 0; k < count; ++k) {
      const T a = scan.angle[static_cast<std::size_t>(k)];
      if (!(a >= -T(2) * kPi<T> && a <= T(2) * kPi<T>) ||
          (k > 0 && a < scan.angle[static_cast<std::size_t>(k - 1)])) {
        return false;
      }
    }
    return true;
  }

  // the rays k < count whose angle is within `half_width` of `bearing` (in (-pi, pi]): for a
  // sorted scan found by binary search of the interval shifted by -2 pi, 0 and 2 pi (disjoint,
  // as half_width < pi); otherwise every ray
  template <int MaxRays>
  static void bearing_ranges(const RayScan<T, MaxRays>& scan, int count, bool sorted, T bearing,
                             T half_width, RayRanges& out) noexcept {
    if (!sorted || !(half_width < kPi<T>)) {
      out.n = 1;
      out.k0[0] = 0;
      out.k1[0] = count;
      return;
    }
    const auto last = static_cast<std::size_t>(count > 0 ? count - 1 : 0);
    const auto angle_of = [&scan](int k) {
      return scan.angle[static_cast<std::size_t>(k)];
    };
    for (int m = -1; m <= 1; ++m) {
      const T shift = T(2) * kPi<T> * T(m);
      const int k0 = detail::walk_to_bound(count, scan.angle[0], scan.angle[last], angle_of,
                                           bearing - half_width + shift, false);
      const int k1 = detail::walk_to_bound(count, scan.angle[0], scan.angle[last], angle_of,
                                           bearing + half_width + shift, true);
      if (k0 < k1) {
        out.k0[static_cast<std::size_t>(out.n)] = k0;
        out.k1[static_cast<std::size_t>(out.n)] = k1;
        ++out.n;
      }
    }
  }

  /// How far coarse_atan2 may be from std::atan2 [rad] (its polynomial is within 1.51e-3).
  static constexpr T kBearingError = T(2e-3);

  // atan2(y, x) within kBearingError, without a library call: octant reduction and
  // atan(t) ~ pi/4 t - t (|t| - 1)(0.2447 + 0.0663 |t|) on |t| <= 1; 0 at the origin
  static T coarse_atan2(T y, T x) noexcept {
    const T ax = std::abs(x);
    const T ay = std::abs(y);
    if (!(ax > T(0) || ay > T(0))) {
      return T(0);
    }
    const bool steep = ay > ax;
    const T t = steep ? ax / ay : ay / ax;  // in [0, 1]
    T a = kPi<T> / T(4) * t - t * (t - T(1)) * (T(0.2447) + T(0.0663) * t);
    a = steep ? kPi<T> / T(2) - a : a;
    a = x < T(0) ? kPi<T> - a : a;
    return y < T(0) ? -a : a;
  }

  // an upper bound of asin(x) for x in [0, 1): tan(asin x) = x / sqrt(1 - x^2) >= asin x, and
  // asin is convex, so below its chord (pi/2) x; the smaller of the two
  static T asin_upper_bound(T x) noexcept {
    const T by_tangent = x / std::sqrt(T(1) - x * x);
    const T by_chord = kPi<T> / T(2) * x;
    return by_tangent < by_chord ? by_tangent : by_chord;
  }

  /// Where return k's hit point lies against a neighbour's reach disc.
  enum class Reach : std::uint8_t { kOutside, kInside, kBorderline };

  // the usable range of return k (-inf counts as 0), or false for a ray without a return
  template <int MaxRays>
  static bool return_range(const RayScan<T, MaxRays>& scan, int k, T& r) noexcept {
    const auto ku = static_cast<std::size_t>(k);
    r = scan.range[ku];
    if (scan.hit[ku] == HitClass::kNone || !std::isfinite(scan.angle[ku]) || std::isnan(r) ||
        r == kInf<T>) {
      return false;
    }
    if (!(r > T(0))) {
      r = T(0);  // -inf: too close to measure
    }
    return true;
  }

  // the slack (1 mm, and 32 ulps of the coordinates for a float far out) by which a cheaper
  // test than excess_over_reach's exact one errs on the side of "measure it exactly"
  static T rounding_slack(const Pose2<T>& self, T r, T distance) noexcept {
    return T(1e-3) + T(32) * std::numeric_limits<T>::epsilon() *
                         (std::abs(self.x) + std::abs(self.y) + r + distance);
  }

  // excess_over_reach's decision, from the ray's robot-frame unit vector `dir` and the
  // neighbour's robot-frame centre `centre_R`: inside or outside only where the exact hit point
  // (world frame, its own sine and cosine) cannot decide otherwise, which the slack (far above
  // the few ulps the two frames differ by) makes sure of; else kBorderline
  template <int MaxRays>
  static Reach reach_by_direction(const Pose2<T>& self, const RayScan<T, MaxRays>& scan, int k,
                                  const Vec2<T>& dir, const Vec2<T>& centre_R, T distance, T reach,
                                  T depth) noexcept {
    T r;
    if (!return_range(scan, k, r)) {
      return Reach::kOutside;
    }
    const T slack = rounding_slack(self, r, distance);
    if (std::abs(r - distance) > reach + slack) {
      return Reach::kOutside;  // excess_over_reach's first test, as it is
    }
    const T d2 = (r * dir - centre_R).squaredNorm();
    const T outer = reach + slack;
    if (d2 > outer * outer) {
      return Reach::kOutside;
    }
    // how far the hit point lies beyond the foot of the centre along the ray (the rounding of
    // the world frame's is within the same slack)
    const T beyond = r - centre_R.dot(dir);
    if (beyond > depth + slack) {
      return Reach::kOutside;
    }
    const T inner = reach - slack;
    return inner > T(0) && d2 < inner * inner && beyond < depth - slack ? Reach::kInside
                                                                        : Reach::kBorderline;
  }

  // how far the hit point of return k (range along its ray from `self`; -inf counts as 0) lies
  // beyond `reach` of `centre`, `distance` from `self` [m, <= 0]; false for a ray without a
  // return, outside reach, or more than params_.depth beyond the foot of the centre
  template <int MaxRays>
  bool excess_over_reach(const Pose2<T>& self, const RayScan<T, MaxRays>& scan, int k,
                         const Vec2<T>& centre, T distance, T reach, T& excess) const noexcept {
    const auto ku = static_cast<std::size_t>(k);
    T r;
    if (!return_range(scan, k, r)) {
      return false;
    }
    // the hit point is at least |r - distance| from the centre (triangle inequality): a return
    // well short of the disc or beyond it (a wall behind, a nearer robot) is outside reach
    // without its sine and cosine, which were most of a crowd's step (issue #21). The slack
    // exceeds the rounding of the exact test below, so no label changes.
    if (std::abs(r - distance) > reach + rounding_slack(self, r, distance)) {
      return false;
    }
    const Vec2<T> u = unit(self.theta + scan.angle[ku]);
    const Vec2<T> hit = self.position() + r * u;
    const T d2 = (hit - centre).squaredNorm();
    if (!(d2 <= reach * reach)) {
      return false;  // the common case, without a square root
    }
    if ((hit - centre).dot(u) > params_.depth) {
      return false;  // beyond the foot of the centre: behind or beside the neighbour
    }
    excess = std::sqrt(d2) - reach;
    return true;
  }

  void store(int i, const NeighbourMessage<T>& m) noexcept {
    Entry& e = entries_[static_cast<std::size_t>(i)];
    e.used = true;
    e.msg = m;
    sync(i);
  }

  // the entry's prediction to m's stamp moved toward m by `smoothing`; m as it is when the
  // entry is stale
  void blend(Entry& e, const NeighbourMessage<T>& m) noexcept {
    Pose2<T> p;
    if (!predict(e, m.stamp, p)) {
      e.msg = m;
      return;
    }
    const T k = params_.smoothing;
    NeighbourMessage<T> out = m;
    out.pose.x = p.x + k * (m.pose.x - p.x);
    out.pose.y = p.y + k * (m.pose.y - p.y);
    out.pose.theta = wrap(p.theta + k * wrap(m.pose.theta - p.theta));
    e.msg = out;
  }

  // entry e's prediction to `now` is surely farther than `horizon` from `at`: it moves at most
  // |v| * age from its stamp (an arc is no longer than its length), so its centre need not be
  // predicted (a sine and a cosine) for classify() to skip it. Errs on "predict it" by more
  // than the prediction's rounding.
  bool beyond_horizon(const Entry& e, T now, const Vec2<T>& at, T horizon) const noexcept {
    const T age = now - e.msg.stamp;
    if (!(age <= params_.stale_time) || !(horizon < kInf<T>)) {
      return false;  // predict() decides
    }
    const T travel = std::abs(e.msg.v) * (age > T(0) ? age : T(0));
    // an arc's rounding grows as v / omega: up to ~4e-7 of the travel at the straight-segment
    // threshold (omega * age = 1e-9)
    const T reach = horizon + travel + T(1e-3) + T(1e-6) * travel +
                    T(32) * std::numeric_limits<T>::epsilon() *
                        (std::abs(at.x()) + std::abs(at.y()) + std::abs(e.msg.pose.x) +
                         std::abs(e.msg.pose.y) + horizon + travel);
    return (e.msg.pose.position() - at).squaredNorm() > reach * reach;
  }

  // constant (v, omega) from the stamp to `now`; a message from the future is taken as now
  bool predict(const Entry& e, T now, Pose2<T>& out) const noexcept {
    if (!std::isfinite(now)) {
      return false;
    }
    const T age = now - e.msg.stamp;
    if (!(age <= params_.stale_time)) {
      return false;
    }
    const Pose2<T> p =
        integrate_unicycle(e.msg.pose, Command<T>{e.msg.v, e.msg.omega}, age > T(0) ? age : T(0));
    if (!p.finite()) {
      return false;
    }
    out = p;
    return true;
  }

  NeighbourParams<T> params_{};
  std::array<Entry, Capacity> entries_{};

  /// what receive() scans of each entry, packed (a crowd sends a robot dozens of messages per
  /// tick, each looked up among all entries): the ids (-1: unused), and stamp and last position
  struct Key {
    T stamp = T(0);
    T x = T(0);
    T y = T(0);
  };

  std::array<std::int32_t, Capacity> ids_ = filled_ids();
  std::array<Key, Capacity> keys_{};

  /// What receive() asks of the whole table for a message it does not know, kept up to date
  /// as entries change: a crowd's receiver hears more robots than it keeps, and scanned the
  /// table again for the same answers on every message it then dropped (issue #21). The entry
  /// farthest from farthest_from_ (squared distance farthest_d2_; -1: not known). Whether an
  /// entry may be unused (false: none is), and a lower bound of the used entries' stamps.
  int farthest_ = -1;
  T farthest_d2_ = T(-1);
  Vec2<T> farthest_from_{};
  bool any_unused_ = true;
  T oldest_stamp_ = kInf<T>;

  static constexpr std::array<std::int32_t, Capacity> filled_ids() noexcept {
    std::array<std::int32_t, Capacity> ids{};
    for (auto& id : ids) {
      id = -1;
    }
    return ids;
  }

  // the entry of `id` (>= 0), or -1
  int slot_of(std::int32_t id) const noexcept {
    for (int i = 0; i < Capacity; ++i) {
      if (ids_[static_cast<std::size_t>(i)] == id) {
        return i;
      }
    }
    return -1;
  }

  // the first entry, in index order, that is unused or stale for a message stamped `stamp`;
  // -1 when none is. An entry is stale when stamp - its stamp > stale_time: if the oldest is
  // not, none is (a difference of doubles only grows as what is subtracted shrinks). The scan
  // makes any_unused_ and oldest_stamp_ exact again.
  int free_or_stale_slot(T stamp) noexcept {
    if (!any_unused_ && !(stamp - oldest_stamp_ > params_.stale_time)) {
      return -1;
    }
    int first = -1;
    bool unused = false;
    T oldest = kInf<T>;
    for (int i = 0; i < Capacity; ++i) {
      const auto iu = static_cast<std::size_t>(i);
      const bool vacant = ids_[iu] < 0;
      if (vacant) {
        unused = true;
      } else {
        oldest = std::min(oldest, keys_[iu].stamp);
      }
      if (first < 0 && (vacant || stamp - keys_[iu].stamp > params_.stale_time)) {
        first = i;
      }
    }
    any_unused_ = unused;
    oldest_stamp_ = oldest;
    return first;
  }

  void sync(int i) noexcept {
    const auto iu = static_cast<std::size_t>(i);
    const Entry& e = entries_[iu];
    ids_[iu] = e.used ? e.msg.id : -1;
    keys_[iu] = Key{e.msg.stamp, e.msg.pose.x, e.msg.pose.y};
    if (e.used) {
      oldest_stamp_ = std::min(oldest_stamp_, e.msg.stamp);
    } else {
      any_unused_ = true;
    }
    // the farthest entry stays known unless it is the one that moved (then it may not be)
    if (farthest_ == i) {
      farthest_ = -1;
    } else if (farthest_ >= 0) {
      const T d2 = (Vec2<T>(keys_[iu].x, keys_[iu].y) - farthest_from_).squaredNorm();
      if (d2 > farthest_d2_ || (d2 == farthest_d2_ && i < farthest_)) {
        farthest_ = i;  // the scan's answer: the first of the farthest
        farthest_d2_ = d2;
      }
    }
  }
};

}  // namespace vpf
