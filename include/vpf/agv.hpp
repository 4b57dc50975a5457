// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// The AGV baseline (issue #8): an automated guided vehicle that follows a fixed route (a
/// polyline, like a floor trace) at cruise speed and stops while anything is within its safety
/// distance ahead. What plants use today; it never leaves its route, so a blocked route means
/// waiting until the obstacle goes away.

#include <array>
#include <cstdint>
#include <limits>

#include <vpf/controller.hpp>
#include <vpf/detail/rays.hpp>
#include <vpf/detail/route.hpp>
#include <vpf/detail/safety.hpp>
#include <vpf/params.hpp>
#include <vpf/scan.hpp>
#include <vpf/status.hpp>
#include <vpf/types.hpp>

namespace vpf {

/// Route follower with a safety stop. Uses Params: v_max (cruise), omega_max, k_h, tau_h,
/// eps_goal (end of route), radius, agv_lookahead, agv_safety_distance, agv_safety_sector.
/// @tparam MaxWaypoints compile-time capacity of the route.
template <class T, int MaxRays = 360, int MaxWaypoints = 64>
class AgvController {
  static_assert(MaxWaypoints >= 2, "a route needs at least two waypoints");

 public:
  explicit AgvController(const Params<T>& params = default_params<T>()) noexcept
      : params_(params), params_status_(validate(params)) {}

  /// Sets the route (world frame [m]). kInvalidParams for fewer than 2 or more than
  /// MaxWaypoints points, or non-finite ones; the route is then empty and step() stops.
  [[nodiscard]] Status set_route(const Vec2<T>* points, int count) noexcept {
    count_ = 0;
    reset();
    if (points == nullptr || count < 2 || count > MaxWaypoints) {
      return Status::kInvalidParams;
    }
    for (int i = 0; i < count; ++i) {
      if (!all_finite(points[i].x(), points[i].y())) {
        return Status::kInvalidParams;
      }
      route_[static_cast<std::size_t>(i)] = points[i];
    }
    count_ = count;
    return Status::kOk;
  }

  /// Back to the start of the route; forgets waiting time.
  void reset() noexcept {
    segment_ = 0;
    delivered_ = false;
    info_ = StepInfo<T>{};
    waiting_time_ = T(0);
  }

  const StepInfo<T>& info() const noexcept { return info_; }

  /// Total time spent stopped by the safety rule since reset() [s].
  T waiting_time() const noexcept { return waiting_time_; }

  /// One step along the route.
  [[nodiscard]] Status step(const Pose2<T>& pose_W, const RayScan<T, MaxRays>& scan, T dt,
                            Command<T>& out) noexcept {
    out = Command<T>{};
    info_ = StepInfo<T>{};
    Status s = params_status_;
    if (s == Status::kOk && count_ < 2) {
      s = Status::kInvalidParams;
    }
    if (s == Status::kOk && (!std::isfinite(dt) || !(dt > T(0)))) {
      s = Status::kInvalidDt;
    }
    if (s == Status::kOk && !pose_W.finite()) {
      s = Status::kNonFiniteInput;
    }
    if (s == Status::kOk) {
      s = detail::check_scan(scan);
    }
    if (s != Status::kOk) {
      return finish(s, Mode::kStopped);
    }
    const Params<T>& p = params_;
    detail::scan_clearances(scan, p.radius, info_.clearance_static, info_.clearance_robot);
    const Vec2<T> pos = pose_W.position();
    const Vec2<T>& end = route_[static_cast<std::size_t>(count_ - 1)];
    if (delivered_ || (segment_ == count_ - 2 && (end - pos).norm() < p.eps_goal)) {
      delivered_ = true;
      return finish(Status::kDelivered, Mode::kDelivered);
    }
    segment_ = detail::advance_segment(route_.data(), count_, segment_, pos);
    // safety: anything (static or robot) within the safety distance ahead stops the vehicle
    for (int k = 0; k < scan.count; ++k) {
      T r;
      bool has_return;
      if (!detail::ray_range(scan, k, r, has_return) || !has_return) {
        continue;
      }
      if (std::abs(wrap(scan.angle[static_cast<std::size_t>(k)])) < p.agv_safety_sector &&
          r - p.radius < p.agv_safety_distance) {
        waiting_time_ += dt;
        return finish(Status::kOk, Mode::kWaiting);
      }
    }
    // pure pursuit toward the look-ahead point on the route
    const Vec2<T> target =
        detail::route_lookahead(route_.data(), count_, segment_, pos, p.agv_lookahead);
    const Vec2<T> d = target - pos;
    const T dth = d.norm() > T(1e-9) ? wrap(std::atan2(d.y(), d.x()) - pose_W.theta) : T(0);
    const T to_end = (end - pos).norm();
    const T slow = std::min(T(1), to_end / p.rho_gr);  // arrive without overshoot
    Command<T> cmd;
    cmd.v = p.v_max * slow * std::max(T(0), std::cos(dth));
    cmd.omega = clamp(p.k_h * dth / p.tau_h, -p.omega_max, p.omega_max);
    out = detail::bounded(cmd, p);
    return finish(Status::kOk, Mode::kFree);
  }

 private:
  Status finish(Status s, Mode m) noexcept {
    info_.status = s;
    info_.mode = m;
    return s;
  }

  Params<T> params_{};
  Status params_status_ = Status::kOk;
  StepInfo<T> info_{};
  std::array<Vec2<T>, MaxWaypoints> route_{};
  int count_ = 0;
  int segment_ = 0;
  bool delivered_ = false;
  T waiting_time_ = T(0);
};

}  // namespace vpf
