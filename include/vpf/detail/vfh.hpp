// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// Internal: VFH+ (Ulrich & Borenstein 1998), the baseline that GoalController runs for
/// Params::method = kVfh (issue #23). Not API: may change without notice.
///
/// From the scan alone (a bare laser: every return is an obstacle, static or robot):
/// 1. Primary polar histogram, kVfhSectors sectors of 5 degrees in the world frame (so that
///    the hysteresis below compares like with like while the robot turns). A return at distance d
///    within the active window vfh_window adds m = 1 - (d / vfh_window)^2, scaled by the angle its
///    ray covers over the sector width (so the histogram does not grow with the ray count), to
///    every sector within the enlargement angle asin((radius + c_stop) / d) of its bearing.
/// 2. Binary histogram with hysteresis: blocked above vfh_tau_high, free below vfh_tau_low,
///    as in the last tick in between.
/// 3. Masked histogram: the sectors beyond a return that blocks the turning circle of the
///    present speed on its side (radius v / omega_max, enlarged by radius + c_stop).
/// 4. Valleys of free sectors; a valley wider than kVfhWideValley sectors offers its two
///    edges' inner directions (half that width in) and the goal direction if it lies between,
///    a narrower one its centre. The cost vfh_mu_goal * |c - goal| + vfh_mu_heading * |c -
///    heading| + vfh_mu_previous * |c - previous direction| (sectors) chooses; the defaults
///    5 : 2 : 2 are the paper's goal-oriented mu1, mu2, mu3.
/// 5. The command: the chosen direction at v_max * (1 - min(H_c, vfh_h_m) / vfh_h_m), slowed
///    near the goal like the VP attraction, mapped to (v, omega) with the resultant law.
/// With every sector masked it stands and turns toward the goal.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>

#include <vpf/config.hpp>
#include <vpf/detail/heading.hpp>
#include <vpf/detail/rays.hpp>
#include <vpf/params.hpp>
#include <vpf/scan.hpp>
#include <vpf/step_info.hpp>
#include <vpf/types.hpp>

namespace vpf::detail {

inline constexpr int kVfhSectors = 72;     ///< 5-degree sectors
inline constexpr int kVfhWideValley = 16;  ///< s_max: a valley this wide is wide [sectors]

/// The VFH+ histograms and the direction chosen last, kept between ticks.
template <class T>
class VfhPlus {
 public:
  void reset() noexcept {
    blocked_.fill(false);
    has_previous_ = false;
    previous_W_ = T(0);
  }

  /// The primary histogram of the last command(): sector k is centred on the world direction
  /// k * 5 degrees (counter-clockwise from +x).
  const std::array<T, kVfhSectors>& primary() const noexcept { return primary_; }

  /// The binary histogram of the last command() (true: blocked), sectors as in primary().
  const std::array<bool, kVfhSectors>& blocked() const noexcept { return blocked_; }

  /// The direction chosen last, in the world frame [rad]; valid after a command that found one.
  T chosen_direction() const noexcept { return previous_W_; }

  /// One VFH+ command toward `goal` (world frame); `v_now` is the speed commanded last.
  template <int N>
  Command<T> command(const Pose2<T>& pose, const Vec2<T>& goal, const RayScan<T, N>& scan, T v_now,
                     const Params<T>& p, Mode& mode) noexcept {
    const T r_safe = p.radius + p.c_stop;
    const T width = T(2) * kPi<T> / T(kVfhSectors);
    const T ray_share = ray_spacing(scan) / width;
    primary_.fill(T(0));
    // steps 1 and 3: the histogram and the turning-circle limits (relative angles)
    const T turn_r = std::max(v_now, T(0)) / p.omega_max;
    T limit_left = kPi<T>, limit_right = -kPi<T>;
    for (int k = 0; k < scan.count; ++k) {
      T r;
      bool has_return;
      if (!ray_range(scan, k, r, has_return) || !has_return || !(r < p.vfh_window)) {
        continue;
      }
      const T a = wrap(scan.angle[static_cast<std::size_t>(k)]);
      const T a_W = wrap(pose.theta + a);
      if (r - p.radius < p.rho_or) {
        mode = Mode::kAvoid;
      }
      const T ratio = r / p.vfh_window;
      const T m = (T(1) - ratio * ratio) * ray_share;
      const T gamma = r > r_safe ? std::asin(r_safe / r) : kPi<T> / T(2);
      const int lo = static_cast<int>(std::ceil((a_W - gamma) / width));
      const int hi = static_cast<int>(std::floor((a_W + gamma) / width));
      for (int s = lo; s <= hi; ++s) {
        primary_[static_cast<std::size_t>(sector(s))] += m;
      }
      const Vec2<T> q = r * unit(a);
      if (a >= T(0) && (q - Vec2<T>(T(0), turn_r)).norm() < turn_r + r_safe) {
        limit_left = std::min(limit_left, a);
      }
      if (a < T(0) && (q - Vec2<T>(T(0), -turn_r)).norm() < turn_r + r_safe) {
        limit_right = std::max(limit_right, a);
      }
    }
    // step 2: hysteresis; step 3: the mask
    std::array<bool, kVfhSectors> free{};
    for (int s = 0; s < kVfhSectors; ++s) {
      const auto su = static_cast<std::size_t>(s);
      const T h = primary_[su];
      blocked_[su] = h > p.vfh_tau_high ? true : (h < p.vfh_tau_low ? false : blocked_[su]);
      const T centre = wrap(T(s) * width - pose.theta);
      free[su] = !blocked_[su] && centre <= limit_left && centre >= limit_right;
    }
    const Vec2<T> d = goal - pose.position();
    const T goal_W = std::atan2(d.y(), d.x());
    const int k_goal = nearest_sector(goal_W, width);
    const int k_heading = nearest_sector(pose.theta, width);
    const int k_prev = has_previous_ ? nearest_sector(previous_W_, width) : 0;
    // step 4: valleys and their candidate directions
    T best_cost = std::numeric_limits<T>::infinity();
    int best = -1;
    auto consider = [&](int c) {
      c = sector(c);
      const T cost = p.vfh_mu_goal * T(gap(c, k_goal)) + p.vfh_mu_heading * T(gap(c, k_heading)) +
                     (has_previous_ ? p.vfh_mu_previous * T(gap(c, k_prev)) : T(0));
      if (cost < best_cost) {
        best_cost = cost;
        best = c;
      }
    };
    int start = -1;  // a blocked sector: valleys are read from just after it
    for (int s = 0; s < kVfhSectors && start < 0; ++s) {
      if (!free[static_cast<std::size_t>(s)]) {
        start = s;
      }
    }
    if (start < 0) {  // nothing in the way: the goal direction
      consider(k_goal);
    } else {
      for (int i = 1; i <= kVfhSectors; ++i) {
        const int s = start + i;
        if (!free[static_cast<std::size_t>(sector(s))]) {
          continue;
        }
        int e = s;  // the valley is s..e (unwrapped indices)
        while (e + 1 < start + kVfhSectors && free[static_cast<std::size_t>(sector(e + 1))]) {
          ++e;
        }
        const int size = e - s + 1;
        if (size > kVfhWideValley) {
          consider(s + kVfhWideValley / 2);
          consider(e - kVfhWideValley / 2);
          const int g = s + ((k_goal - s) % kVfhSectors + kVfhSectors) % kVfhSectors;
          if (g >= s + kVfhWideValley / 2 && g <= e - kVfhWideValley / 2) {
            consider(g);
          }
        } else {
          consider((s + e) / 2);
        }
        i = e - start;
      }
    }
    if (best < 0) {  // boxed in: stand and turn toward the goal
      const T goal_rel = wrap(goal_W - pose.theta);
      return Command<T>{T(0), clamp(p.k_h * goal_rel / p.tau_h, -p.omega_max, p.omega_max)};
    }
    // step 5
    const T direction_W = wrap(T(best) * width);
    has_previous_ = true;
    previous_W_ = direction_W;
    const T density = std::min(primary_[static_cast<std::size_t>(best)], p.vfh_h_m);
    const T speed =
        p.v_max * (T(1) - density / p.vfh_h_m) * (T(1) - std::exp(-d.norm() / p.rho_gr));
    return map_resultant(Vec2<T>(speed * unit(direction_W)), pose.theta, p);
  }

 private:
  static int sector(int s) noexcept { return ((s % kVfhSectors) + kVfhSectors) % kVfhSectors; }

  static int nearest_sector(T angle, T width) noexcept {
    return sector(static_cast<int>(std::lround(wrap(angle) / width)));
  }

  // circular distance between two sectors [sectors]
  static int gap(int a, int b) noexcept {
    const int d = std::abs(sector(a) - sector(b));
    return std::min(d, kVfhSectors - d);
  }

  // the mean angle between neighbouring rays (a full circle for a single ray)
  template <int N>
  static T ray_spacing(const RayScan<T, N>& scan) noexcept {
    if (scan.count < 2) {
      return T(2) * kPi<T>;
    }
    const T span = scan.angle[static_cast<std::size_t>(scan.count - 1)] - scan.angle[0];
    return scan.full_circle ? T(2) * kPi<T> / T(scan.count) : span / T(scan.count - 1);
  }

  std::array<T, kVfhSectors> primary_{};
  std::array<bool, kVfhSectors> blocked_{};
  bool has_previous_ = false;
  T previous_W_ = T(0);
};

}  // namespace vpf::detail
