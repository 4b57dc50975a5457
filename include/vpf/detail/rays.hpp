// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// Internal: reading a scan (method.md §1, §2.2 step 1): the usable range of a ray (REP-117
/// values), the structure check of a scan, and the window weight w(rho; R) every term uses.
/// Not API: may change without notice.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <limits>

#include <vpf/config.hpp>
#include <vpf/scan.hpp>
#include <vpf/status.hpp>
#include <vpf/types.hpp>

namespace vpf::detail {

/// Continuous window weight w(rho; R) = (exp(-rho/R) - 1/e)/(1 - 1/e) for rho < R, else 0.
/// 1 at contact (and below), 0 at and beyond R (continuous version of eq. 14).
template <class T>
T window_weight(T rho, T window) noexcept {
  if (!(rho < window)) {
    return T(0);
  }
  const T e1 = T(0.36787944117144233);
  const T r = rho < T(0) ? T(0) : rho;
  return (std::exp(-r / window) - e1) / (T(1) - e1);
}

/// The unit directions unit(angle[k]) of a scan's rays in the robot frame, kept from one scan
/// to the next and recomputed only for a ray whose angle changed bit for bit. A laser's angles
/// are the same in every scan, so a step pays a comparison a ray instead of a sin and a cos,
/// and gets the very same directions (issue #21). Scratch (vpf::Workspace): whichever one a
/// step uses, the directions are those of its scan.
template <class T, int N>
class RayDirections {
 public:
  /// unit(scan.angle[k]) for k < scan.count; valid until the next call.
  const Vec2<T>* of(const RayScan<T, N>& scan) noexcept {
    // the common case first: every angle as cached, one block compare (issue #21: the compare
    // ray by ray was 3 % of a step)
    if (scan.count > 0 && scan.count <= known_ &&
        std::memcmp(angle_.data(), scan.angle.data(),
                    static_cast<std::size_t>(scan.count) * sizeof(T)) == 0) {
      return unit_.data();
    }
    for (int k = 0; k < scan.count; ++k) {
      const auto ku = static_cast<std::size_t>(k);
      if (k >= known_ || std::memcmp(&angle_[ku], &scan.angle[ku], sizeof(T)) != 0) {
        angle_[ku] = scan.angle[ku];
        unit_[ku] = unit(angle_[ku]);
      }
    }
    known_ = std::max(known_, scan.count);
    return unit_.data();
  }

 private:
  std::array<T, static_cast<std::size_t>(N)> angle_{};
  std::array<Vec2<T>, static_cast<std::size_t>(N)> unit_{};
  int known_ = 0;  ///< entries below this hold unit(angle_) of the angle they keep
};

/// std::lower_bound (upper: std::upper_bound) of x among n sorted angles angle_of(0..n-1) that
/// run from `first` to `last`, walked to from where evenly spaced angles put x: a laser's are,
/// so the walk is a step or two where a binary search is a string of cache misses (issue #21).
/// Exact for any sorted angles: the spacing only picks where the walk starts.
template <class T, class AngleOf>
int walk_to_bound(int n, T first, T last, const AngleOf& angle_of, T x, bool upper) noexcept {
  const auto before = [&angle_of, x, upper](int i) {
    const T a = angle_of(i);
    return upper ? !(x < a) : a < x;
  };
  int g = 0;
  if (n > 1) {
    const T span = last - first;
    const T f = span > T(0) ? (x - first) / span * T(n - 1) : T(0);
    g = f > T(0) ? (f < T(n) ? static_cast<int>(f) : n) : 0;
  }
  while (g > 0 && !before(g - 1)) {
    --g;
  }
  while (g < n && before(g)) {
    ++g;
  }
  return g;
}

/// Usable range of ray k: -inf (too close) is 0, NaN (invalid) returns false, +inf or a
/// kNone hit is "no return" (returns true with `has_return` false).
template <class T, int N>
bool ray_range(const RayScan<T, N>& scan, int k, T& range, bool& has_return) noexcept {
  const auto i = static_cast<std::size_t>(k);
  const T r = scan.range[i];
  if (std::isnan(r) || !std::isfinite(scan.angle[i])) {
    return false;
  }
  // one rule for -inf (a return at 0) and the rest, without a branch on it (issue #21: this
  // function is read for every ray by every pass of a step): r is not NaN, so r < +inf is
  // finite or -inf, and -inf < 0 is clamped to 0
  has_return = scan.hit[i] != HitClass::kNone && r < std::numeric_limits<T>::infinity();
  range = has_return ? (r < T(0) ? T(0) : r) : std::numeric_limits<T>::infinity();
  return true;
}

/// Checks the structure of a scan (count, finite sorted angles). Ranges may be anything.
template <class T, int N>
Status check_scan(const RayScan<T, N>& scan) noexcept {
  if (scan.overflow || scan.count > N) {
    return Status::kScanOverflow;
  }
  if (scan.count < 0 || !(scan.range_max > T(0)) || !std::isfinite(scan.range_max)) {
    return Status::kInvalidScan;
  }
  for (int k = 0; k < scan.count; ++k) {
    const T a = scan.angle[static_cast<std::size_t>(k)];
    if (!std::isfinite(a) || a < -T(2) * kPi<T> || a > T(2) * kPi<T>) {
      return Status::kInvalidScan;
    }
    if (k > 0 && a < scan.angle[static_cast<std::size_t>(k - 1)]) {
      return Status::kInvalidScan;
    }
  }
  return Status::kOk;
}

}  // namespace vpf::detail
