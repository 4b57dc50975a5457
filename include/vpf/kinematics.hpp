// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// Unicycle kinematics: exact arc integration and the differential-drive wheel mapping.

#include <algorithm>

#include <vpf/config.hpp>
#include <vpf/types.hpp>

namespace vpf {

/// Integrates x' = v cos th, y' = v sin th, th' = omega exactly over dt [s] (a circular arc).
/// Non-finite inputs return the pose unchanged.
template <class T>
Pose2<T> integrate_unicycle(const Pose2<T>& pose, const Command<T>& cmd, T dt) noexcept {
  if (!pose.finite() || !all_finite(cmd.v, cmd.omega, dt)) {
    return pose;
  }
  const T dth = cmd.omega * dt;
  Pose2<T> out = pose;
  if (std::abs(dth) < T(1e-9)) {
    // straight segment (second-order exact for tiny turns)
    const T mid = pose.theta + T(0.5) * dth;
    out.x += cmd.v * dt * std::cos(mid);
    out.y += cmd.v * dt * std::sin(mid);
  } else {
    const T r = cmd.v / cmd.omega;
    out.x += r * (std::sin(pose.theta + dth) - std::sin(pose.theta));
    out.y -= r * (std::cos(pose.theta + dth) - std::cos(pose.theta));
  }
  out.theta = wrap(pose.theta + dth);
  return out;
}

}  // namespace vpf

namespace vpf {

/// Differential-drive wheel speeds [m/s] of a command for track width b [m].
template <class T>
struct WheelSpeeds {
  T left = T(0);
  T right = T(0);
};

/// v_R = v + omega b/2, v_L = v - omega b/2 (method.md §1).
template <class T>
WheelSpeeds<T> to_wheels(const Command<T>& cmd, T track_width) noexcept {
  const T half = T(0.5) * cmd.omega * track_width;
  return {cmd.v - half, cmd.v + half};
}

/// Scales v and omega by the same factor so that no wheel exceeds wheel_max [m/s]; the path
/// curvature omega/v is unchanged. Non-finite or non-positive limits give a stop.
template <class T>
Command<T> saturate_wheels(const Command<T>& cmd, T track_width, T wheel_max) noexcept {
  if (!all_finite(cmd.v, cmd.omega, track_width, wheel_max) || wheel_max <= T(0) ||
      track_width < T(0)) {
    return {};
  }
  const WheelSpeeds<T> w = to_wheels(cmd, track_width);
  const T scale = std::max(T(1), std::max(std::abs(w.left), std::abs(w.right)) / wheel_max);
  return {cmd.v / scale, cmd.omega / scale};
}

/// Limits the change from `previous` to `wanted` to a_max [m/s^2] and alpha_max [rad/s^2]
/// over dt [s]. A non-positive limit disables that limit; invalid dt returns `previous`.
template <class T>
Command<T> limit_acceleration(const Command<T>& previous, const Command<T>& wanted, T a_max,
                              T alpha_max, T dt) noexcept {
  if (!all_finite(previous.v, previous.omega, wanted.v, wanted.omega, dt) || dt <= T(0)) {
    return previous;
  }
  Command<T> out = wanted;
  if (std::isfinite(a_max) && a_max > T(0)) {
    out.v = clamp(wanted.v, previous.v - a_max * dt, previous.v + a_max * dt);
  }
  if (std::isfinite(alpha_max) && alpha_max > T(0)) {
    out.omega =
        clamp(wanted.omega, previous.omega - alpha_max * dt, previous.omega + alpha_max * dt);
  }
  return out;
}

}  // namespace vpf
