// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// Internal: the APF baseline (method.md §6.1) that GoalController runs for
/// Params::method = kApf: conic-quadratic attraction, FIRAS repulsion from the closest static
/// return, plus the inter-robot term, mapped with the resultant law. It never circulates.
/// Not API: may change without notice.

#include <algorithm>
#include <cstddef>
#include <limits>

#include <vpf/config.hpp>
#include <vpf/detail/heading.hpp>
#include <vpf/detail/rays.hpp>
#include <vpf/detail/robots.hpp>
#include <vpf/params.hpp>
#include <vpf/scan.hpp>
#include <vpf/step_info.hpp>
#include <vpf/types.hpp>

namespace vpf::detail {

/// One APF command toward `goal` (world frame); sets `mode` to kAvoid while a static return
/// within apf_rho0 or a robot pushes, else leaves it.
template <class T, int N>
Command<T> apf_command(const Pose2<T>& pose, const Vec2<T>& goal, const RayScan<T, N>& scan,
                       const RobotTerm<T>& robot, const Params<T>& p, Mode& mode) noexcept {
  const Vec2<T> d = goal - pose.position();
  const T rho_g = d.norm();
  const T k_att = p.v_max / p.apf_d_star;
  Vec2<T> f =
      rho_g <= p.apf_d_star ? Vec2<T>(k_att * d) : Vec2<T>(k_att * p.apf_d_star * d / rho_g);
  T c_min = std::numeric_limits<T>::infinity();
  int closest = -1;
  for (int k = 0; k < scan.count; ++k) {
    T r;
    bool has_return;
    if (scan.hit[static_cast<std::size_t>(k)] != HitClass::kStatic ||
        !ray_range(scan, k, r, has_return) || !has_return) {
      continue;
    }
    if (r - p.radius < c_min) {
      c_min = r - p.radius;
      closest = k;
    }
  }
  if (closest >= 0 && c_min < p.apf_rho0) {
    const T c = std::max(c_min, p.rho_floor);
    const Vec2<T> n = -unit(pose.theta + scan.angle[static_cast<std::size_t>(closest)]);
    f += p.apf_eta * (T(1) / c - T(1) / p.apf_rho0) / (c * c) * n;
    mode = Mode::kAvoid;
  }
  if (robot.weight > T(0)) {
    mode = Mode::kAvoid;
  }
  return map_resultant(Vec2<T>(f + robot.velocity), pose.theta, p);
}

}  // namespace vpf::detail
