// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// Internal: reading a scan (method.md §1, §2.2 step 1): the usable range of a ray (REP-117
/// values), the structure check of a scan, and the window weight w(rho; R) every term uses.
/// Not API: may change without notice.

#include <cmath>
#include <cstddef>
#include <limits>

#include <vpf/config.hpp>
#include <vpf/scan.hpp>
#include <vpf/status.hpp>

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

/// Usable range of ray k: -inf (too close) is 0, NaN (invalid) returns false, +inf or a
/// kNone hit is "no return" (returns true with `has_return` false).
template <class T, int N>
bool ray_range(const RayScan<T, N>& scan, int k, T& range, bool& has_return) noexcept {
  const auto i = static_cast<std::size_t>(k);
  const T r = scan.range[i];
  if (std::isnan(r) || !std::isfinite(scan.angle[i])) {
    return false;
  }
  if (r == -std::numeric_limits<T>::infinity()) {
    range = T(0);
    has_return = scan.hit[i] != HitClass::kNone;
    return true;
  }
  has_return = scan.hit[i] != HitClass::kNone && std::isfinite(r);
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
