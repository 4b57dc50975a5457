// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// Version, the overridable debug assertion, and scalar helpers of the core.
///
/// Units everywhere in vpf: SI (metres, seconds, m/s) and radians. Angles are counter-clockwise
/// from +x of the frame they are given in; wrap() maps them to (-pi, pi].

#include <cmath>
#include <limits>
#include <type_traits>

#define VPF_VERSION_MAJOR 0
#define VPF_VERSION_MINOR 1
#define VPF_VERSION_PATCH 0

/// Debug-only check of a programmer error. Firmware may define VPF_ASSERT before including vpf
/// to route it to its own fault handler; by default it is Eigen's assert (off under NDEBUG).
#ifndef VPF_ASSERT
#define VPF_ASSERT(cond) eigen_assert(cond)
#endif

namespace vpf {

/// pi in the scalar type T.
template <class T>
constexpr T kPi = T(3.141592653589793238462643383279502884L);

/// +infinity in the scalar type T: a ray with no return (REP-117).
template <class T>
constexpr T kInf = std::numeric_limits<T>::infinity();

/// Maps an angle [rad] to (-pi, pi]. Non-finite input is returned unchanged.
template <class T>
T wrap(T a) noexcept {
  static_assert(std::is_floating_point_v<T>, "T must be a floating-point type");
  if (!std::isfinite(a)) {
    return a;
  }
  if (a > -kPi<T> && a <= kPi<T>) {
    return a;
  }
  T r = std::fmod(a + kPi<T>, T(2) * kPi<T>);
  if (r <= T(0)) {
    r += T(2) * kPi<T>;
  }
  return r - kPi<T>;
}

/// Clamps x to [lo, hi]; NaN maps to lo (a safe, finite value).
template <class T>
T clamp(T x, T lo, T hi) noexcept {
  if (!(x >= lo)) {
    return lo;
  }
  return x > hi ? hi : x;
}

/// True when every argument is finite.
template <class... Ts>
bool all_finite(Ts... xs) noexcept {
  return (std::isfinite(xs) && ...);
}

}  // namespace vpf
