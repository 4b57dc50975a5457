// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// Goal-seeking controller (velocity potential or APF) and the follower controller.
/// (Interface frozen; implementation in progress.)

#include <cstdint>

#include <vpf/params.hpp>
#include <vpf/scan.hpp>
#include <vpf/status.hpp>
#include <vpf/types.hpp>

namespace vpf {

/// What a controller is doing this tick.
enum class Mode : std::uint8_t {
  kStopped = 0,  ///< unusable input: stop
  kFree,         ///< nothing inside a safety window
  kAvoid,        ///< obstacle or robot terms active
  kCirculate,    ///< trap escape: boundary following (§2.7)
  kDelivered,    ///< at the goal, latched stop
  kFollow,       ///< follower tracking its slot
};

/// Lower-case name of a mode for CSV.
constexpr const char* to_string(Mode m) noexcept {
  switch (m) {
    case Mode::kStopped:
      return "stopped";
    case Mode::kFree:
      return "free";
    case Mode::kAvoid:
      return "avoid";
    case Mode::kCirculate:
      return "circulate";
    case Mode::kDelivered:
      return "delivered";
    case Mode::kFollow:
      return "follow";
  }
  return "unknown";
}

/// Diagnostics of the last step.
template <class T>
struct StepInfo {
  Status status = Status::kOk;
  Mode mode = Mode::kStopped;
  T clearance_static = std::numeric_limits<T>::infinity();  ///< min clearance to static returns [m]
  T clearance_robot = std::numeric_limits<T>::infinity();   ///< min clearance to robot returns [m]
  int clusters = 0;               ///< obstacle clusters in the window
  int circulation_episodes = 0;   ///< trap-escape episodes since reset()
  bool engaged = false;           ///< an obstacle has been inside the window recently
  T formation_error_l = T(0);     ///< follower: l - l_d [m]
  T formation_error_psi = T(0);   ///< follower: wrap(psi_d - psi) [rad]
};

/// A follower's measurement of its leader (method.md §4.3), in the follower's robot frame.
template <class T>
struct LeaderObservation {
  bool visible = false;       ///< false: occluded or out of range (dead reckoning)
  T range = T(0);             ///< distance from follower centre to leader centre [m]
  T bearing = T(0);           ///< direction of the leader in the follower frame [rad]
  bool has_heading = false;   ///< relative heading measured ('relhead')
  T relative_heading = T(0);  ///< theta_L - theta_F [rad]
  bool oracle = false;        ///< debugging only: the true leader state below is used
  Pose2<T> oracle_pose{};     ///< true leader pose (oracle only)
  T oracle_v = T(0);          ///< true leader speed [m/s] (oracle only)
  T oracle_omega = T(0);      ///< true leader turn rate [rad/s] (oracle only)
};

/// A follower's slot relative to its leader: separation l_d [m], bearing psi_d [rad] from the
/// leader heading to the line leader -> follower's controlled point (pi = directly behind).
template <class T>
struct FormationSlot {
  T range = T(1);
  T bearing = kPi<T>;
};

/// Goal-seeking controller for a leader or a robot travelling alone.
template <class T, int MaxRays = 360, int MaxClusters = 32>
class GoalController {
 public:
  explicit GoalController(const Params<T>& params = default_params<T>()) noexcept
      : params_(params) {}

  /// Forgets all state kept between ticks (clusters, latches, trap history).
  void reset() noexcept { info_ = StepInfo<T>{}; }

  /// Parameters in use.
  const Params<T>& params() const noexcept { return params_; }

  /// One control step. Writes a finite command to `out` for any input; see Status.
  [[nodiscard]] Status step(const Pose2<T>& pose_W, const Vec2<T>& goal_W,
                            const RayScan<T, MaxRays>& scan, T dt, Command<T>& out) noexcept {
    (void)scan;
    (void)dt;
    const Vec2<T> d = goal_W - pose_W.position();
    const T rho = d.norm();
    if (rho < params_.eps_goal) {
      out = {};
      info_.mode = Mode::kDelivered;
      return info_.status = Status::kDelivered;
    }
    const T dth = wrap(std::atan2(d.y(), d.x()) - pose_W.theta);
    out.v = clamp(params_.v_max * (T(1) - std::exp(-rho / params_.rho_gr)) * std::cos(dth),
                  T(0), params_.v_max);
    out.omega = clamp(params_.k_h * dth / params_.tau_h, -params_.omega_max, params_.omega_max);
    info_.mode = Mode::kFree;
    return info_.status = Status::kOk;
  }

  /// Diagnostics of the last step.
  const StepInfo<T>& info() const noexcept { return info_; }

 private:
  Params<T> params_;
  StepInfo<T> info_;
};

/// Follower controller: l-psi formation law plus VP obstacle and robot terms (§4).
template <class T, int MaxRays = 360, int MaxClusters = 32>
class FollowerController {
 public:
  explicit FollowerController(const Params<T>& params = default_follower_params<T>()) noexcept
      : params_(params) {}

  void reset() noexcept { info_ = StepInfo<T>{}; }

  const Params<T>& params() const noexcept { return params_; }

  /// One control step toward `slot` behind the observed leader.
  [[nodiscard]] Status step(const Pose2<T>& pose_W, const LeaderObservation<T>& leader,
                            const FormationSlot<T>& slot, const RayScan<T, MaxRays>& scan, T dt,
                            Command<T>& out) noexcept {
    (void)pose_W;
    (void)leader;
    (void)slot;
    (void)scan;
    (void)dt;
    out = {};
    info_.mode = Mode::kFollow;
    return info_.status = Status::kOk;
  }

  const StepInfo<T>& info() const noexcept { return info_; }

 private:
  Params<T> params_;
  StepInfo<T> info_;
};

}  // namespace vpf
