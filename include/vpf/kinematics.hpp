// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// Unicycle kinematics: exact arc integration and the differential-drive wheel mapping.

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
