// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// Internal: the heading laws that turn the VP field into (v, omega) (method.md §2.6): the
/// default resultant law, and the paper's literal sum of heading corrections
/// (omega_mode = kPaperSum). Not API: may change without notice.

#include <cmath>

#include <vpf/config.hpp>
#include <vpf/detail/robots.hpp>
#include <vpf/params.hpp>
#include <vpf/types.hpp>

namespace vpf::detail {

/// The top speed toward a goal `rho_g` away [m]: the VP attraction's v_max (1 - exp(-rho_g /
/// rho_GR)) (eqs 11, 12), which the local planners take as their speed limit near the goal.
template <class T>
T goal_speed(const Params<T>& p, T rho_g) noexcept {
  return p.v_max * (T(1) - std::exp(-rho_g / p.rho_gr));
}

/// Maps a desired velocity of the robot centre to (v, omega) with the resultant law (§2.6).
template <class T>
Command<T> map_resultant(const Vec2<T>& v_r, T theta, const Params<T>& p) noexcept {
  Command<T> cmd;
  const Vec2<T> h = unit(theta);
  cmd.v = clamp(v_r.dot(h), p.v_min, p.v_max);
  if (v_r.norm() > T(1e-6)) {
    const T dth = wrap(std::atan2(v_r.y(), v_r.x()) - theta);
    cmd.omega = clamp(p.k_h * dth / p.tau_h, -p.omega_max, p.omega_max);
  }
  return cmd;
}

/// The paper's heading law (omega_mode = kPaperSum, §2.6): the heading corrections toward the
/// goal `g` (faded by f_g), the obstacle term `o` (weight w_o) and the robot term, summed and
/// divided by tau_h, clamped to +-omega_max. `theta` is the robot heading [rad].
template <class T>
T paper_sum_omega(const Vec2<T>& g, T f_g, const Vec2<T>& o, T w_o, const RobotTerm<T>& robot,
                  T theta, const Params<T>& p) noexcept {
  T omega = p.k_h * (T(1) - f_g) * wrap(std::atan2(g.y(), g.x()) - theta);
  if (w_o > T(0)) {
    omega += p.k_o * w_o * wrap(std::atan2(o.y(), o.x()) - theta);
  }
  if (robot.weight > T(0)) {
    omega +=
        p.k_o * robot.weight * wrap(std::atan2(robot.velocity.y(), robot.velocity.x()) - theta);
  }
  return clamp(omega / p.tau_h, -p.omega_max, p.omega_max);
}

}  // namespace vpf::detail
