// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// FollowerController: the leader-follower controller (method.md §4): the separation-bearing
/// (l-psi) law on the offset point (§4.1-§4.2) driven by the leader estimate
/// (leader_estimator.hpp, §4.3), the VP obstacle and robot terms added to it (§4.4), and slot
/// seeking with a GoalController toward a stopped leader's slot (§7). Also FormationSlot.

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <type_traits>

#include <vpf/config.hpp>
#include <vpf/detail/obstacles.hpp>
#include <vpf/detail/rays.hpp>
#include <vpf/detail/robots.hpp>
#include <vpf/detail/safety.hpp>
#include <vpf/goal_controller.hpp>
#include <vpf/leader_estimator.hpp>
#include <vpf/neighbour_state.hpp>
#include <vpf/params.hpp>
#include <vpf/scan.hpp>
#include <vpf/status.hpp>
#include <vpf/step_info.hpp>
#include <vpf/types.hpp>
#include <vpf/workspace.hpp>

namespace vpf {

/// A follower's slot relative to its leader: separation l_d [m], bearing psi_d [rad] from the
/// leader heading to the line leader -> follower's controlled point (pi = directly behind).
template <class T>
struct FormationSlot {
  T range = T(1);
  T bearing = kPi<T>;
};

/// Leader-follower controller (§4): the separation-bearing (l-psi) law on the offset point,
/// driven by an estimate of the leader built from range/bearing measurements, plus the VP
/// obstacle and inter-robot terms so that the formation deforms around obstacles.
/// The follower never knows the leader's goal. It keeps one leader estimate per robot it
/// tracks (LeaderObservation::robot_id; two at a time: its own leader and a chain target),
/// so switching to the robot in front while the leader is occluded and back again does not
/// throw away what it knew about the leader.
/// @tparam S where the step's scratch lives (vpf::Scratch, as GoalController's);
/// @tparam MaxHistory the trap-detection history of its slot seeking (GoalController's).
template <class T, int MaxRays = 360, int MaxClusters = 32, Scratch S = Scratch::kOwn,
          int MaxHistory = 512>
class FollowerController {
  static_assert(std::is_floating_point_v<T>, "T must be a floating-point type");
  static constexpr int kTracked = 2;

 public:
  /// The scratch a step uses (vpf::Workspace), its slot seeking's too.
  using Work = Workspace<T, MaxRays, MaxClusters>;

  explicit FollowerController(const Params<T>& params = default_follower_params<T>()) noexcept {
    set_params(params);
  }

  /// Replaces the parameters and forgets all state.
  void set_params(const Params<T>& params) noexcept {
    params_ = params;
    params_status_ = validate(params);
    reset();
  }

  /// Forgets the leader estimate and the obstacle latches.
  void reset() noexcept {
    field_.reset();
    info_ = StepInfo<T>{};
    for (int i = 0; i < kTracked; ++i) {
      const auto iu = static_cast<std::size_t>(i);
      estimators_[iu].reset();
      tracked_id_[iu] = std::numeric_limits<std::int32_t>::min();
      last_used_[iu] = T(0);
    }
    current_ = 0;
    clock_ = T(0);
    seeking_ = false;
    seek_delivered_ = false;
    leader_still_time_ = T(0);
  }

  const Params<T>& params() const noexcept { return params_; }

  const StepInfo<T>& info() const noexcept { return info_; }

  /// The estimate of the robot followed in the last step.
  const LeaderEstimate<T>& leader_estimate() const noexcept {
    return estimators_[static_cast<std::size_t>(current_)].estimate();
  }

  /// The estimate of robot `id` if it is tracked, else nullptr.
  const LeaderEstimate<T>* estimate_of(std::int32_t id) const noexcept {
    for (int i = 0; i < kTracked; ++i) {
      if (tracked_id_[static_cast<std::size_t>(i)] == id) {
        return &estimators_[static_cast<std::size_t>(i)].estimate();
      }
    }
    return nullptr;
  }

  /// One control step toward `slot` of the observed leader. A non-finite measurement counts
  /// as "not visible" (dead reckoning); a follower that never saw its leader stops
  /// (kLeaderUnknown).
  template <Scratch Own = S, std::enable_if_t<Own == Scratch::kOwn, int> = 0>
  [[nodiscard]] Status step(const Pose2<T>& pose_W, const LeaderObservation<T>& leader,
                            const FormationSlot<T>& slot, const RayScan<T, MaxRays>& scan, T dt,
                            Command<T>& out) noexcept {
    return step(pose_W, leader, slot, scan, Neighbours<T>{}, dt, out);
  }

  /// One control step told of the robots around (their states in the frame of `pose_W`); only
  /// kOrca reads them (GoalController::step). The controller's own workspace.
  template <Scratch Own = S, std::enable_if_t<Own == Scratch::kOwn, int> = 0>
  [[nodiscard]] Status step(const Pose2<T>& pose_W, const LeaderObservation<T>& leader,
                            const FormationSlot<T>& slot, const RayScan<T, MaxRays>& scan,
                            const Neighbours<T>& neighbours, T dt, Command<T>& out) noexcept {
    return step(pose_W, leader, slot, scan, neighbours, dt, out, own_work_);
  }

  /// The same step with `work` as its scratch (GoalController::step).
  [[nodiscard]] Status step(const Pose2<T>& pose_W, const LeaderObservation<T>& leader,
                            const FormationSlot<T>& slot, const RayScan<T, MaxRays>& scan,
                            const Neighbours<T>& neighbours, T dt, Command<T>& out,
                            Work& work) noexcept {
    out = Command<T>{};
    info_ = StepInfo<T>{};
    Status s = params_status_;
    if (s == Status::kOk && (!std::isfinite(dt) || !(dt > T(0)))) {
      s = Status::kInvalidDt;
    }
    if (s == Status::kOk && (!pose_W.finite() || !all_finite(slot.range, slot.bearing))) {
      s = Status::kNonFiniteInput;
    }
    if (s == Status::kOk) {
      s = detail::check_scan(scan);
    }
    if (s != Status::kOk) {
      return finish(s, Mode::kStopped);
    }
    detail::scan_clearances(scan, params_.radius, info_.clearance_static, info_.clearance_robot);
    const LeaderEstimate<T>& e = track(pose_W, leader, dt);
    if (!e.valid) {
      return finish(Status::kLeaderUnknown, Mode::kStopped);
    }
    const Params<T>& p = params_;
    if (is_local_planner(p.method)) {
      return to_slot_point(pose_W, e, slot, scan, neighbours, dt, out, work);
    }
    if (slot_seek(pose_W, e, slot, scan, neighbours, dt, out, work)) {
      return finish(info_.status, info_.mode);
    }
    // §4.1-4.2: geometry of the offset point and the linearizing law in point-velocity form
    const Vec2<T> h = unit(pose_W.theta);
    const Vec2<T> p_f = pose_W.position() + p.offset_d * h;
    const Vec2<T> rel = p_f - e.position;
    const T l = rel.norm();
    const T psi = l > T(1e-9) ? wrap(std::atan2(rel.y(), rel.x()) - e.heading) : slot.bearing;
    const T beta = e.heading + psi;
    const bool holding = e.occluded_time > p.dead_reckon_time;
    const T v_l = holding ? T(0) : e.speed;
    const T w_l = holding ? T(0) : e.turn_rate;
    const T psi_err = wrap(slot.bearing - psi);
    Vec2<T> u_f = v_l * unit(e.heading) + p.a1 * (slot.range - l) * unit(beta) +
                  l * (w_l + p.a2 * psi_err) * perp(Vec2<T>(unit(beta)));
    const T n_u = u_f.norm();
    if (n_u > p.v_max) {
      u_f *= p.v_max / n_u;
    }
    // §4.4: tangent signs refer to the direction of the leader
    const Vec2<T> to_leader = e.position - pose_W.position();
    const T n_l = to_leader.norm();
    const Vec2<T> g_ref = n_l > T(1e-9) ? Vec2<T>(to_leader / n_l) : h;
    const detail::ObstacleTerm<T> obs = field_.update(
        pose_W, scan, g_ref, group_sign_rule(p.vortex_sign), p, p.k_n, p.k_t, dt, work.field);
    const detail::RobotTerm<T> robot = detail::robot_term(pose_W, scan, p);
    const Vec2<T> u = u_f + obs.velocity + robot.velocity;
    Command<T> cmd;
    cmd.v = clamp(u.dot(h), p.v_min, p.v_max);
    cmd.omega = clamp(u.dot(perp(h)) / p.offset_d, -p.omega_max, p.omega_max);
    cmd.v = detail::safety_limit(scan, p, cmd.v, work.directions.of(scan), cmd.omega);
    out = detail::bounded(cmd, p);
    info_.clusters = obs.clusters;
    info_.formation_error_l = l - slot.range;
    info_.formation_error_psi = psi_err;
    const Mode mode = (obs.weight > T(0) || robot.weight > T(0)) ? Mode::kAvoid : Mode::kFollow;
    return finish(obs.overflow ? Status::kClusterOverflow : Status::kOk, mode);
  }

 private:
  Status finish(Status s, Mode m) noexcept {
    info_.status = s;
    info_.mode = m;
    info_.engaged = field_.engaged();
    info_.leader_visible = estimators_[static_cast<std::size_t>(current_)].visible();
    return s;
  }

  // A leader that has stopped (parked at its goal, or waiting) turns the slot into a fixed
  // point. Far from it, the follower drives there with the goal-seeking VP controller and
  // its trap escape, so that a pocket next to a station (method.md §7: "follower trapped
  // behind a wall", no follower escape in the paper) does not hold it; near it, the l-psi
  // law does the final alignment. Returns true when the goal controller produced `out`.
  bool slot_seek(const Pose2<T>& pose, const LeaderEstimate<T>& e, const FormationSlot<T>& slot,
                 const RayScan<T, MaxRays>& scan, const Neighbours<T>& neighbours, T dt,
                 Command<T>& out, Work& work) noexcept {
    const Params<T>& p = params_;
    if (!(p.slot_seek_time > T(0))) {
      return false;
    }
    // a leader held after dead reckoning is taken to stand, as the l-psi law below takes it
    const bool held = e.occluded_time > p.dead_reckon_time;
    leader_still_time_ = held || e.speed < p.est_v_threshold ? leader_still_time_ + dt : T(0);
    const Vec2<T> target = slot_point(e, slot);
    const T distance = (target - pose.position()).norm();
    const bool was = seeking_;
    if (leader_still_time_ < p.slot_seek_time || distance < p.slot_seek_near) {
      seeking_ = false;
    } else if (distance > T(2) * p.slot_seek_near) {
      seeking_ = true;
    }
    if (!seeking_) {
      return false;
    }
    if (!was) {
      seek_.set_params(seek_params());  // fresh latches and trap history for this approach
    }
    seek_step(pose, e, slot, target, scan, neighbours, dt, out, work);
    return true;
  }

  // the robot centre's place when the controlled point sits on the slot, heading as the leader
  Vec2<T> slot_point(const LeaderEstimate<T>& e, const FormationSlot<T>& slot) const noexcept {
    return e.position + slot.range * unit(e.heading + slot.bearing) -
           params_.offset_d * unit(e.heading);
  }

  // one step of the goal controller toward `target`; a delivery is no status of a follower
  void seek_step(const Pose2<T>& pose, const LeaderEstimate<T>& e, const FormationSlot<T>& slot,
                 const Vec2<T>& target, const RayScan<T, MaxRays>& scan,
                 const Neighbours<T>& neighbours, T dt, Command<T>& out, Work& work) noexcept {
    const Status st = seek_.step(pose, target, scan, neighbours, dt, out, work);
    seek_delivered_ = st == Status::kDelivered;
    info_ = seek_.info();
    info_.status = seek_delivered_ ? Status::kOk : st;
    info_.formation_error_l = T(0);
    info_.formation_error_psi = T(0);
    const Vec2<T> rel = pose.position() + params_.offset_d * unit(pose.theta) - e.position;
    if (rel.norm() > T(1e-9)) {
      info_.formation_error_l = rel.norm() - slot.range;
      info_.formation_error_psi =
          wrap(slot.bearing - wrap(std::atan2(rel.y(), rel.x()) - e.heading));
    }
  }

  /// A follower's vortex sense: kTraffic and kIsland are the goal rule. The robots ahead of a
  /// follower are its own group, not traffic to meet (with the crowd's sense, narrow_passage's last
  /// follower timed out in 3 of 100 seeds under the formation law, and in seed 8 under the slot
  /// seeker).
  static constexpr VortexSign group_sign_rule(VortexSign s) noexcept {
    return detail::resolve_sign_rule(s, false);
  }

  /// The slot seeker's parameters: the follower's own, with group_sign_rule().
  Params<T> seek_params() const noexcept {
    Params<T> q = params_;
    q.vortex_sign = group_sign_rule(q.vortex_sign);
    return q;
  }

  // The local planners (issue #23) have no formation law: the slot point is their goal, one
  // that moves with the leader. Standing on it is no delivery: the goal controller's latch is
  // let go once the slot has moved on by 2 eps_goal.
  Status to_slot_point(const Pose2<T>& pose, const LeaderEstimate<T>& e,
                       const FormationSlot<T>& slot, const RayScan<T, MaxRays>& scan,
                       const Neighbours<T>& neighbours, T dt, Command<T>& out,
                       Work& work) noexcept {
    if (!seeking_) {
      seek_.set_params(seek_params());
      seeking_ = true;
    }
    const Vec2<T> target = slot_point(e, slot);
    if (seek_delivered_ && (target - pose.position()).norm() > T(2) * params_.eps_goal) {
      seek_.reset();
    }
    seek_step(pose, e, slot, target, scan, neighbours, dt, out, work);
    return finish(info_.status, info_.mode);
  }

  // the estimator of the observed robot: found, or the least recently used one taken over;
  // time it was not updated counts as occlusion (dead reckoning, then hold)
  const LeaderEstimate<T>& track(const Pose2<T>& pose, const LeaderObservation<T>& z,
                                 T dt) noexcept {
    clock_ += dt;
    int slot = -1;
    for (int i = 0; i < kTracked; ++i) {
      if (tracked_id_[static_cast<std::size_t>(i)] == z.robot_id) {
        slot = i;
      }
    }
    if (slot < 0) {
      slot = last_used_[0] <= last_used_[1] ? 0 : 1;
      const auto su = static_cast<std::size_t>(slot);
      estimators_[su].reset();
      tracked_id_[su] = z.robot_id;
      last_used_[su] = clock_ - dt;
    }
    const auto su = static_cast<std::size_t>(slot);
    estimators_[su].coast(clock_ - dt - last_used_[su], params_);
    estimators_[su].update(pose, z, dt, params_);
    last_used_[su] = clock_;
    current_ = slot;
    return estimators_[su].estimate();
  }

  Params<T> params_{};
  Status params_status_ = Status::kOk;
  StepInfo<T> info_{};
  detail::ObstacleField<T, MaxRays, MaxClusters> field_{};
  // one estimator per tracked robot (own leader, chain target), least recently used evicted
  std::array<LeaderEstimator<T>, kTracked> estimators_{};
  std::array<std::int32_t, kTracked> tracked_id_{};
  std::array<T, kTracked> last_used_{};
  int current_ = 0;
  T clock_ = T(0);
  // slot seeking toward a stopped leader's slot (in this follower's workspace)
  GoalController<T, MaxRays, MaxClusters, Scratch::kShared, MaxHistory> seek_{};
  bool seeking_ = false;
  bool seek_delivered_ = false;  ///< seek_ has latched its delivery (to_slot_point)
  T leader_still_time_ = T(0);
  detail::OwnWorkspace<Work, S> own_work_{};  ///< the scratch of Scratch::kOwn
};

}  // namespace vpf
