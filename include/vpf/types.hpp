// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// Value types of the core: 2-D vectors, poses, commands.
///
/// Frames: W is the world (x right, y up), R the robot (x forward, y left). A name carries its
/// frame when it is not obvious (p_WR: robot position in the world). Units: SI and radians.
/// Compile every translation unit that shares these types with the same -m flags (Eigen
/// alignment); the 2-D types used here are not over-aligned, so they are safe under SSE and AVX.

#include <Eigen/Core>

#include <vpf/config.hpp>

namespace vpf {

/// A 2-D vector [m or m/s] that is never over-aligned (safe in any struct, any ABI).
template <class T>
using Vec2 = Eigen::Matrix<T, 2, 1, Eigen::DontAlign>;

/// Unit vector e(a) = (cos a, sin a).
template <class T>
Vec2<T> unit(T a) noexcept {
  return Vec2<T>(std::cos(a), std::sin(a));
}

/// v rotated by +pi/2: e_perp.
template <class T>
Vec2<T> perp(const Vec2<T>& v) noexcept {
  return Vec2<T>(-v.y(), v.x());
}

/// v rotated by angle a [rad].
template <class T>
Vec2<T> rotate(const Vec2<T>& v, T a) noexcept {
  const T c = std::cos(a);
  const T s = std::sin(a);
  return Vec2<T>(c * v.x() - s * v.y(), s * v.x() + c * v.y());
}

/// Planar pose of a robot in the world: position [m] and heading theta [rad].
template <class T>
struct Pose2 {
  T x = T(0);      ///< [m]
  T y = T(0);      ///< [m]
  T theta = T(0);  ///< heading [rad], counter-clockwise from world +x

  /// Position as a vector [m].
  Vec2<T> position() const noexcept { return Vec2<T>(x, y); }

  /// True when x, y and theta are finite.
  bool finite() const noexcept { return all_finite(x, y, theta); }
};

/// Unicycle command: forward speed v [m/s] and turn rate omega [rad/s].
template <class T>
struct Command {
  T v = T(0);      ///< forward speed [m/s]
  T omega = T(0);  ///< turn rate [rad/s], counter-clockwise positive
};

}  // namespace vpf
