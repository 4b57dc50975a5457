// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// What a robot's own firmware knows of the robots around it (method.md §3, issue #19): a
/// fixed-capacity NeighbourTable filled from a radio broadcast (each neighbour's pose and
/// velocity), predicted forward at constant velocity between messages, and the classifier that
/// labels the returns of an unlabelled range scan: a return whose hit point lies within
/// r_j + margin of the predicted centre of neighbour j is a return of robot j.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <type_traits>

#include <vpf/config.hpp>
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
                  p.smoothing <= T(1);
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
    int free_slot = -1;
    for (int i = 0; i < Capacity; ++i) {
      const Key& key = keys_[static_cast<std::size_t>(i)];
      const bool used = key.id >= 0;
      if (used && key.id == m.id) {
        if (m.stamp >= key.stamp) {
          blend(entries_[static_cast<std::size_t>(i)], m);  // older messages are ignored
          sync(i);
        }
        return Status::kOk;
      }
      const bool stale = used && m.stamp - key.stamp > params_.stale_time;
      if (free_slot < 0 && (!used || stale)) {
        free_slot = i;
      }
    }
    if (free_slot >= 0) {
      store(free_slot, m);
      return Status::kOk;
    }
    // full of fresh entries: the nearest Capacity neighbours are kept (compared by squared
    // distance: a crowd overflows the table on every message, and roots would dominate)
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
    if (farthest >= 0 && (m.pose.position() - p_W_self).squaredNorm() < far_d2) {
      store(farthest, m);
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
  /// r_j + margin of the predicted centre of a fresh neighbour j becomes kRobot with id j (the
  /// nearest such neighbour's surface wins), every other return becomes kStatic with id -1;
  /// no-return (kNone, +inf) and invalid (NaN) rays are left as they are. The labels the scan
  /// came with are ignored. On kNonFiniteInput (`self` or `now` not finite) or kInvalidParams
  /// every return is kStatic: an unlabelled scan, which every controller accepts.
  template <int MaxRays>
  [[nodiscard]] Status classify(const Pose2<T>& self, T now,
                                RayScan<T, MaxRays>& scan) const noexcept {
    const int count = scan.count < 0 ? 0 : (scan.count > MaxRays ? MaxRays : scan.count);
    for (int k = 0; k < count; ++k) {
      const auto ku = static_cast<std::size_t>(k);
      if (scan.hit[ku] != HitClass::kNone) {
        scan.hit[ku] = HitClass::kStatic;
      }
      scan.robot_id[ku] = -1;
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
      Pose2<T> p;
      if (!e.used || !predict(e, now, p)) {
        continue;
      }
      const T r = e.msg.radius > T(0) ? e.msg.radius : params_.radius;
      const auto nu = static_cast<std::size_t>(n);
      centre[nu] = p.position();
      reach[nu] = r + params_.margin;
      id[nu] = e.msg.id;
      const Vec2<T> d = centre[nu] - self.position();
      const T dist = d.norm();
      if (dist <= horizon + reach[nu]) {
        distance[nu] = dist;
        bearing[nu] = wrap(std::atan2(d.y(), d.x()) - self.theta);
        // a ray farther than asin(reach / dist) from the bearing passes the disc by; the slack
        // covers the rounding of the hit point, so skipping such rays never changes a label
        half_width[nu] =
            dist > T(1.01) * reach[nu] ? std::asin(reach[nu] / dist) + T(1e-3) : T(4) * kPi<T>;
        ++n;
      }
    }
    if (n == 0) {
      return Status::kOk;
    }
    // neighbour by neighbour over the rays of its bearing interval only; robot_id holds the
    // index of the nearest neighbour found so far (the lowest index wins a tie, as j ascends)
    const bool sorted = sorted_in_two_turns(scan, count);
    // best[k]: ray k's excess over the reach of neighbour robot_id[k] (set with it, read only
    // where it is set: no initialisation, and no second hit point for the same comparison)
    std::array<T, MaxRays> best;  // NOLINT(cppcoreguidelines-pro-type-member-init)
    for (int j = 0; j < n; ++j) {
      const auto ju = static_cast<std::size_t>(j);
      RayRanges ranges;
      bearing_ranges(scan, count, sorted, bearing[ju], half_width[ju], ranges);
      for (int q = 0; q < ranges.n; ++q) {
        const auto qu = static_cast<std::size_t>(q);
        for (int k = ranges.k0[qu]; k < ranges.k1[qu]; ++k) {
          T excess;
          if (!excess_over_reach(self, scan, k, centre[ju], distance[ju], reach[ju], excess)) {
            continue;
          }
          const auto ku = static_cast<std::size_t>(k);
          if (scan.robot_id[ku] < 0 || excess < best[ku]) {
            scan.robot_id[ku] = j;
            best[ku] = excess;
          }
        }
      }
    }
    for (int k = 0; k < count; ++k) {
      const auto ku = static_cast<std::size_t>(k);
      if (scan.robot_id[ku] >= 0) {
        scan.hit[ku] = HitClass::kRobot;
        scan.robot_id[ku] = id[static_cast<std::size_t>(scan.robot_id[ku])];
      }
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
    const auto first = scan.angle.begin();
    const auto last = first + count;
    for (int m = -1; m <= 1; ++m) {
      const T shift = T(2) * kPi<T> * T(m);
      const auto k0 =
          static_cast<int>(std::lower_bound(first, last, bearing - half_width + shift) - first);
      const auto k1 =
          static_cast<int>(std::upper_bound(first, last, bearing + half_width + shift) - first);
      if (k0 < k1) {
        out.k0[static_cast<std::size_t>(out.n)] = k0;
        out.k1[static_cast<std::size_t>(out.n)] = k1;
        ++out.n;
      }
    }
  }

  // how far the hit point of return k (range along its ray from `self`; -inf counts as 0) lies
  // beyond `reach` of `centre`, `distance` from `self` [m, <= 0]; false for a ray without a
  // return or outside reach
  template <int MaxRays>
  static bool excess_over_reach(const Pose2<T>& self, const RayScan<T, MaxRays>& scan, int k,
                                const Vec2<T>& centre, T distance, T reach, T& excess) noexcept {
    const auto ku = static_cast<std::size_t>(k);
    T r = scan.range[ku];
    if (scan.hit[ku] == HitClass::kNone || !std::isfinite(scan.angle[ku]) || std::isnan(r) ||
        r == kInf<T>) {
      return false;
    }
    if (!(r > T(0))) {
      r = T(0);  // -inf: too close to measure
    }
    // the hit point is at least |r - distance| from the centre (triangle inequality): a return
    // well short of the disc or beyond it (a wall behind, a nearer robot) is outside reach
    // without its sine and cosine, which were most of a crowd's step (issue #21). The slack
    // (1 mm, and 32 ulps of the coordinates for a float far out) exceeds the rounding of the
    // exact test below, so no label changes.
    const T slack = T(1e-3) + T(32) * std::numeric_limits<T>::epsilon() *
                                  (std::abs(self.x) + std::abs(self.y) + r + distance);
    if (std::abs(r - distance) > reach + slack) {
      return false;
    }
    const Vec2<T> hit = self.position() + r * unit(self.theta + scan.angle[ku]);
    const T d2 = (hit - centre).squaredNorm();
    if (!(d2 <= reach * reach)) {
      return false;  // the common case, without a square root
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
  /// tick, each looked up among all entries): id (-1: unused), stamp, last position
  struct Key {
    std::int32_t id = -1;
    T stamp = T(0);
    T x = T(0);
    T y = T(0);
  };

  std::array<Key, Capacity> keys_{};

  void sync(int i) noexcept {
    const Entry& e = entries_[static_cast<std::size_t>(i)];
    keys_[static_cast<std::size_t>(i)] =
        Key{e.used ? e.msg.id : -1, e.msg.stamp, e.msg.pose.x, e.msg.pose.y};
  }
};

}  // namespace vpf
