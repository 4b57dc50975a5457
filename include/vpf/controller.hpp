// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// Goal-seeking controller (velocity potential, method.md §2-§3, or the APF baseline, §6.1)
/// and the leader-follower controller (§4). Both turn a range scan and a pose into (v, omega).
///
/// Firmware contract: no heap, no exceptions, no I/O; all state is inline and explicit
/// (reset() forgets it); every input, however bad, yields a finite command with
/// |v| <= v_max and |omega| <= omega_max, or a stop with a Status saying why.

#include <array>
#include <cstdint>
#include <limits>

#include <vpf/detail/obstacles.hpp>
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
  kWaiting,      ///< AGV: stopped because something is within its safety distance ahead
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
    case Mode::kWaiting:
      return "waiting";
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
  int clusters = 0;                                         ///< obstacle clusters in the window
  int circulation_episodes = 0;                             ///< trap-escape episodes since reset()
  bool circulation_failed = false;  ///< an episode ended by T_circ timeout (a failure, §2.7)
  bool engaged = false;             ///< an obstacle has been inside the window recently
  T formation_error_l = T(0);       ///< follower: l - l_d [m]
  T formation_error_psi = T(0);     ///< follower: wrap(psi_d - psi) [rad]
  bool leader_visible = false;      ///< follower: the leader was observed this tick
};

/// A follower's measurement of its leader (method.md §4.3), in the follower's robot frame.
template <class T>
struct LeaderObservation {
  bool visible = false;        ///< false: occluded or out of range (dead reckoning)
  T range = T(0);              ///< distance from follower centre to leader centre [m]
  T bearing = T(0);            ///< direction of the leader in the follower frame [rad]
  bool has_heading = false;    ///< relative heading measured ('relhead')
  T relative_heading = T(0);   ///< theta_L - theta_F [rad]
  std::int32_t robot_id = -1;  ///< which robot was observed (one estimate per robot)
  bool oracle = false;         ///< debugging only: the true leader state below is used
  Pose2<T> oracle_pose{};      ///< true leader pose (oracle only)
  T oracle_v = T(0);           ///< true leader speed [m/s] (oracle only)
  T oracle_omega = T(0);       ///< true leader turn rate [rad/s] (oracle only)
};

/// A follower's slot relative to its leader: separation l_d [m], bearing psi_d [rad] from the
/// leader heading to the line leader -> follower's controlled point (pi = directly behind).
template <class T>
struct FormationSlot {
  T range = T(1);
  T bearing = kPi<T>;
};

/// The follower's estimate of its leader (§4.3).
template <class T>
struct LeaderEstimate {
  bool valid = false;                  ///< at least one observation so far
  Vec2<T> position = Vec2<T>::Zero();  ///< p_L in the world [m]
  T heading = T(0);                    ///< theta_L [rad]
  T speed = T(0);                      ///< v_L [m/s]
  T turn_rate = T(0);                  ///< omega_L [rad/s]
  T occluded_time = T(0);              ///< time since the last observation [s]
};

namespace detail {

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

/// Last line of defence: a finite command within the limits, or a stop.
template <class T>
Command<T> bounded(Command<T> cmd, const Params<T>& p) noexcept {
  if (!all_finite(cmd.v, cmd.omega)) {
    return {};
  }
  cmd.v = clamp(cmd.v, -p.v_max, p.v_max);
  cmd.omega = clamp(cmd.omega, -p.omega_max, p.omega_max);
  return cmd;
}

/// Minimum clearance to static and robot returns of a scan.
template <class T, int N>
void scan_clearances(const RayScan<T, N>& scan, T radius, T& c_static, T& c_robot) noexcept {
  c_static = std::numeric_limits<T>::infinity();
  c_robot = std::numeric_limits<T>::infinity();
  for (int k = 0; k < scan.count; ++k) {
    T r;
    bool has_return;
    if (!ray_range(scan, k, r, has_return) || !has_return) {
      continue;
    }
    if (scan.hit[static_cast<std::size_t>(k)] == HitClass::kRobot) {
      c_robot = std::min(c_robot, r - radius);
    } else {
      c_static = std::min(c_static, r - radius);
    }
  }
}

}  // namespace detail

/// Goal-seeking controller for a leader or a robot travelling alone.
///
/// Params::method selects the velocity-potential law (default) or the APF baseline; the VP
/// ablations are parameters (k_t = 0: no vortex; escape = false: the paper's reactive law;
/// omega_mode = kPaperSum: the paper's literal heading law). The APF never circulates.
/// @tparam MaxRays scan capacity; @tparam MaxClusters obstacle clusters kept per tick.
template <class T, int MaxRays = 360, int MaxClusters = 32>
class GoalController {
  static_assert(std::is_floating_point_v<T>, "T must be a floating-point type");

 public:
  /// Longest trap-detection history, in control periods (T_p / T_c must not exceed it).
  static constexpr int kMaxHistory = 512;

  explicit GoalController(const Params<T>& params = default_params<T>()) noexcept {
    set_params(params);
  }

  /// Replaces the parameters and forgets all state. Invalid parameters make every step()
  /// return kInvalidParams and a stop.
  void set_params(const Params<T>& params) noexcept {
    params_ = params;
    params_status_ = validate(params);
    if (params_status_ == Status::kOk &&
        !(params.trap_window / params.control_period <= T(kMaxHistory))) {
      params_status_ = Status::kInvalidParams;
    }
    history_len_ = params_status_ == Status::kOk
                       ? static_cast<int>(std::lround(params.trap_window / params.control_period))
                       : 1;
    reset();
  }

  /// Forgets all state kept between ticks: clusters and sign latches, engagement, trap
  /// history, circulation, the delivered latch.
  void reset() noexcept {
    field_.reset();
    stationary_.reset();
    standing_wait_ = T(0);
    info_ = StepInfo<T>{};
    delivered_ = false;
    history_count_ = 0;
    history_head_ = 0;
    circulating_ = false;
    circulation_time_ = T(0);
    d_hit_ = T(0);
    last_tangent_ = Vec2<T>::Zero();
    hand_ = 1;
    episodes_ = 0;
    hit_point_ = Vec2<T>::Zero();
    end_point_ = Vec2<T>::Zero();
    hand_failed_ = false;
    margin_ = T(0);
    stall_point_ = Vec2<T>::Zero();
    stall_time_ = T(0);
    stalls_ = 0;
    last_position_ = Vec2<T>::Zero();
    path_ = T(0);
    crumbs_ = 0;
    crumb_spacing_ = T(0);
  }

  /// Parameters in use.
  const Params<T>& params() const noexcept { return params_; }

  /// Diagnostics of the last step.
  const StepInfo<T>& info() const noexcept { return info_; }

  /// One control step.
  /// @param pose_W robot pose in the world [m, m, rad]
  /// @param goal_W goal position in the world [m]
  /// @param scan range scan in the robot frame (REP-117 ranges)
  /// @param dt time since the previous step [s], > 0 (normally Params::control_period)
  /// @param out the command; a stop unless the status is usable (kOk, kClusterOverflow)
  /// @return kOk, kDelivered (latched until reset()), or why the robot stopped.
  [[nodiscard]] Status step(const Pose2<T>& pose_W, const Vec2<T>& goal_W,
                            const RayScan<T, MaxRays>& scan_in, T dt, Command<T>& out) noexcept {
    out = Command<T>{};
    const int episodes = info_.circulation_episodes;
    const bool failed = info_.circulation_failed;
    info_ = StepInfo<T>{};
    info_.circulation_episodes = episodes;
    info_.circulation_failed = failed;
    const Status input = check_inputs(pose_W, goal_W, scan_in, dt);
    if (input != Status::kOk) {
      return finish(input, Mode::kStopped);
    }
    detail::scan_clearances(scan_in, params_.radius, info_.clearance_static, info_.clearance_robot);
    const Params<T>& p = params_;
    // robots standing still count as static geometry from here on
    const RayScan<T, MaxRays>& scan = stationary_.classify(pose_W, scan_in, p, dt);
    const Vec2<T> d = goal_W - pose_W.position();
    const T rho_g = d.norm();
    if (delivered_ || rho_g < p.eps_goal) {
      delivered_ = true;
      return finish(Status::kDelivered, Mode::kDelivered);
    }
    const Vec2<T> g = d / rho_g;
    const detail::RobotTerm<T> robot = detail::robot_term(pose_W, scan, p);
    Command<T> cmd;
    Mode mode = Mode::kFree;
    bool overflow = false;
    if (p.method == Method::kApf) {
      cmd = apf_command(pose_W, goal_W, scan, robot, mode);
    } else {
      cmd = vp_command(pose_W, g, rho_g, scan, robot, dt, mode, overflow);
    }
    cmd.v = detail::safety_limit(scan, p, cmd.v);
    out = detail::bounded(cmd, p);
    return finish(overflow ? Status::kClusterOverflow : Status::kOk, mode);
  }

 private:
  Status check_inputs(const Pose2<T>& pose_W, const Vec2<T>& goal_W,
                      const RayScan<T, MaxRays>& scan, T dt) const noexcept {
    if (params_status_ != Status::kOk) {
      return params_status_;
    }
    if (!std::isfinite(dt) || !(dt > T(0))) {
      return Status::kInvalidDt;
    }
    if (!pose_W.finite() || !all_finite(goal_W.x(), goal_W.y())) {
      return Status::kNonFiniteInput;
    }
    return detail::check_scan(scan);
  }

  Status finish(Status s, Mode m) noexcept {
    info_.status = s;
    info_.mode = m;
    info_.engaged = field_.engaged();
    return s;
  }

  // §2: attraction + spiral vortices + robots, optional circulation, then (v, omega)
  Command<T> vp_command(const Pose2<T>& pose, const Vec2<T>& g, T rho_g,
                        const RayScan<T, MaxRays>& scan, const detail::RobotTerm<T>& robot, T dt,
                        Mode& mode, bool& overflow) noexcept {
    const Params<T>& p = params_;
    // eqs 11, 12, 15, 21: uniform flow toward the goal, slowed near it
    const T f_g = std::exp(-rho_g / p.rho_gr);
    Vec2<T> a = p.k_a * p.v_max * (T(1) - f_g) * g;
    detail::ObstacleTerm<T> obs = field_.update(pose, scan, g, p, p.k_n, p.k_t, dt);
    overflow = obs.overflow;
    info_.clusters = obs.clusters;
    Vec2<T> o = obs.velocity;
    T w_o = obs.weight;
    // §2.5: obstacle terms fade faster than the attraction near the goal (GNRON)
    if (p.gnron) {
      const T r = std::min(T(1), rho_g / p.rho_gr);
      o *= r * r;
      w_o *= r * r;
    }
    const bool traffic = in_traffic(robot, dt);
    if (p.escape && circulation(pose, g, rho_g, f_g, scan, obs, traffic, dt, a, o)) {
      mode = Mode::kCirculate;
    } else if (w_o > T(0) || robot.weight > T(0)) {
      mode = Mode::kAvoid;
    }
    const Vec2<T> v_r = a + o + robot.velocity;
    Command<T> cmd = detail::map_resultant(v_r, pose.theta, p);
    if (p.omega_mode == OmegaMode::kPaperSum && mode != Mode::kCirculate) {
      T omega = p.k_h * (T(1) - f_g) * wrap(std::atan2(g.y(), g.x()) - pose.theta);
      if (w_o > T(0)) {
        omega += p.k_o * w_o * wrap(std::atan2(o.y(), o.x()) - pose.theta);
      }
      if (robot.weight > T(0)) {
        omega += p.k_o * robot.weight *
                 wrap(std::atan2(robot.velocity.y(), robot.velocity.x()) - pose.theta);
      }
      cmd.omega = clamp(omega / p.tau_h, -p.omega_max, p.omega_max);
    }
    if (p.speed_mode == SpeedMode::kMagnitude && w_o <= T(0) && robot.weight <= T(0)) {
      cmd.v = std::min(p.v_max, v_r.norm());
    }
    return cmd;
  }

  // A robot close ahead holds this one back: waiting in traffic is not a trap (§2.7). A moving
  // one always counts. One that stands (static geometry by now) counts for traffic_patience:
  // in a jam the queue ahead stands for seconds at a time, and boundary following around it
  // takes the robot out of its lane into the crossing flows (warehouse_1000: most of the
  // robot-time was circulation); a robot parked for good ahead is an obstacle like any other.
  bool in_traffic(const detail::RobotTerm<T>& robot, T dt) noexcept {
    const Params<T>& p = params_;
    if (robot.clearance_ahead < p.traffic_clearance) {
      standing_wait_ = T(0);
      return true;
    }
    if (!(stationary_.standing_ahead() < p.traffic_clearance)) {
      standing_wait_ = T(0);
      return false;
    }
    standing_wait_ += dt;
    return standing_wait_ < p.traffic_patience;
  }

  // §2.7: detect a trap from missing progress, then follow the boundary until the goal is
  // closer than where the trap was hit and the way to it is free. Returns true while
  // circulating, with a and o replaced.
  bool circulation(const Pose2<T>& pose, const Vec2<T>& g, T rho_g, T f_g,
                   const RayScan<T, MaxRays>& scan, const detail::ObstacleTerm<T>& obs,
                   bool traffic, T dt, Vec2<T>& a, Vec2<T>& o) noexcept {
    const Params<T>& p = params_;
    // ticks spent behind another robot are left out of the progress window: in a crowd the
    // missing progress is a queue, and boundary following around a station lined with
    // parked robots only blocks the queue further (the robot term is what resolves it)
    if (!traffic) {
      push_history(rho_g, p.v_max * (T(1) - f_g) * dt);
    }
    if (!circulating_ && !traffic && field_.engaged() && rho_g > p.rho_gr &&
        history_count_ == history_len_) {
      const T progress = oldest_rho() - rho_g;
      if (progress < p.trap_progress * expected_sum()) {
        start_episode(pose, rho_g, obs);
      }
    }
    if (!circulating_) {
      return false;
    }
    circulation_time_ += dt;
    if ((rho_g < d_hit_ - margin_ && goal_ray_free(pose, g, rho_g, scan)) ||
        circulation_time_ > p.circulation_timeout) {
      const bool timeout = circulation_time_ > p.circulation_timeout;
      if (timeout) {
        info_.circulation_failed = true;
      }
      end_episode(pose, timeout);
      return false;
    }
    if (stalled(pose, dt)) {
      if (stalls_ == 1) {
        // standing at a gap it cannot pass: go back along the boundary with the other hand
        hand_ = static_cast<std::int8_t>(-hand_);
        last_tangent_ = -last_tangent_;
        crumbs_ = 0;
        crumb_spacing_ = p.loop_radius;
      } else {
        // stalled both ways: hand back to the reactive law
        end_episode(pose, true);
        return false;
      }
    }
    a = Vec2<T>::Zero();
    const int f = followed_cluster(obs);
    if (f >= 0) {
      // follow cluster f at clearance c_ref with the episode's hand; closer clusters on the
      // other side only push (a corridor narrower than 2 c_ref: both walls balance)
      const detail::Cluster<T>& cl = field_.cluster(f);
      const Vec2<T> t = hand_tangent(cl);
      Vec2<T> u = t + clamp(p.k_c * (p.c_ref - cl.clearance) / p.c_ref, T(-1), T(1)) * cl.normal;
      for (int c = 0; c < field_.count(); ++c) {
        const detail::Cluster<T>& other = field_.cluster(c);
        if (c != f && other.clearance < p.c_ref) {
          u += std::min(T(1), p.k_c * (p.c_ref - other.clearance) / p.c_ref) * other.normal;
        }
      }
      o = p.v_max * u / std::max(T(1), u.norm());
      last_tangent_ = t;
      track_loop(pose);
    } else {
      // lost the wall: turn back toward the side it was on
      const Vec2<T> t = last_tangent_.norm() > T(0) ? last_tangent_ : g;
      o = T(0.5) * p.v_max * rotate(t, -T(hand_) * kPi<T> / T(4));
      track_loop(pose);
    }
    // turned back at a stall and still closer than c_stop to anything (not only ahead): creep,
    // as the safety layer does ahead. Its sector misses obstacles beside the robot, and the
    // turn at the tight spot swings the robot's side into them.
    if (stalls_ > 0 && info_.clearance_static < p.c_stop) {
      o *= std::min(T(1), T(0.1) * p.v_max / std::max(o.norm(), std::numeric_limits<T>::min()));
    }
    return true;
  }

  void start_episode(const Pose2<T>& pose, T rho_g, const detail::ObstacleTerm<T>& obs) noexcept {
    const Params<T>& p = params_;
    circulating_ = true;
    d_hit_ = rho_g;
    circulation_time_ = T(0);
    ++info_.circulation_episodes;
    // one hand for the whole episode, the closest cluster's latched (goal-side) one: following
    // the closest cluster with its own sign hops between clusters of a pocket whose signs
    // differ and loops in the free space between them (method.md §7). Trapped again where
    // the last episode began: that hand did not get out, take the other (Bug2's switch).
    // Trapped again where the last one left (it ended next to an obstacle whose own latched
    // sign sends the robot back): the same boundary goes on, keep the hand and the hit point,
    // else the episodes alternate between mirrored corners.
    const Vec2<T> x = pose.position();
    const bool again = episodes_ > 0 && (x - hit_point_).norm() < p.rho_or;
    const bool goes_on = episodes_ > 0 && !hand_failed_ && (x - end_point_).norm() < p.loop_radius;
    if (again) {
      hand_ = static_cast<std::int8_t>(-hand_);
    } else if (!goes_on) {
      hand_ = obs.closest >= 0 ? field_.cluster(obs.closest).sign : std::int8_t{1};
    }
    ++episodes_;
    if (!goes_on || again) {
      hit_point_ = x;
    }
    // ... and go on further before leaving again: there the reactive law turned back
    margin_ = goes_on && !again ? T(2) * std::max(margin_, p.leave_margin) : p.leave_margin;
    stall_point_ = x;
    stall_time_ = T(0);
    stalls_ = 0;
    last_tangent_ = unit(pose.theta);
    last_position_ = x;
    path_ = T(0);
    crumbs_ = 0;
    crumb_spacing_ = p.loop_radius;
  }

  // Ends the episode; `failed`: its hand did not get out (loop, stall, timeout).
  void end_episode(const Pose2<T>& pose, bool failed) noexcept {
    circulating_ = false;
    history_count_ = 0;
    history_head_ = 0;
    end_point_ = pose.position();
    hand_failed_ = failed;
  }

  // No-progress check: the loop check only sees the robot come back onto its path, and trap
  // detection is paused, so a robot the boundary follower holds still (a gap narrower than
  // it can pass, both walls pushing) would wait until T_circ. True once per stall_time spent
  // within c_ref of one point; counts the stalls of this episode.
  bool stalled(const Pose2<T>& pose, T dt) noexcept {
    const Params<T>& p = params_;
    if (!(p.stall_time > T(0))) {
      return false;
    }
    const Vec2<T> x = pose.position();
    if ((x - stall_point_).norm() > p.c_ref) {
      stall_point_ = x;
      stall_time_ = T(0);
      return false;
    }
    stall_time_ += dt;
    if (stall_time_ <= p.stall_time) {
      return false;
    }
    stall_time_ = T(0);
    ++stalls_;
    return true;
  }

  Vec2<T> hand_tangent(const detail::Cluster<T>& cl) const noexcept {
    return hand_ > 0 ? perp(cl.normal) : Vec2<T>(-perp(cl.normal));
  }

  // The closest cluster whose hand tangent does not send the robot back the way it came
  // (more than 120 degrees from the last tangent): with a fixed hand, the wall on the other
  // side of a corridor would reverse the robot every time it got closer than the followed
  // one. An inner corner (tangent turned 90 degrees) is taken. None such: the closest.
  int followed_cluster(const detail::ObstacleTerm<T>& obs) const noexcept {
    int best = -1;
    T best_c = std::numeric_limits<T>::infinity();
    for (int c = 0; c < field_.count(); ++c) {
      const detail::Cluster<T>& cl = field_.cluster(c);
      if (hand_tangent(cl).dot(last_tangent_) > T(-0.5) && cl.clearance < best_c) {
        best_c = cl.clearance;
        best = c;
      }
    }
    return best >= 0 ? best : obs.closest;
  }

  // Bug2's loop check: back on the episode's own path, going the same way, the boundary this
  // hand follows closes on itself without a way out: the episode ends, and the next one (the
  // reactive law brings the robot back to the trap) takes the other hand.
  void track_loop(const Pose2<T>& pose) noexcept {
    const Params<T>& p = params_;
    const Vec2<T> x = pose.position();
    const T step = (x - last_position_).norm();
    last_position_ = x;
    path_ += step;
    if (!(p.loop_radius > T(0))) {
      return;
    }
    for (int i = 0; i < crumbs_; ++i) {
      const auto iu = static_cast<std::size_t>(i);
      if (path_ - crumb_path_[iu] > T(8) * p.loop_radius &&
          (x - crumb_pos_[iu]).norm() < p.loop_radius &&
          crumb_dir_[iu].dot(last_tangent_) > T(0.5)) {
        end_episode(pose, true);
        return;
      }
    }
    if (crumbs_ == 0 ||
        path_ - crumb_path_[static_cast<std::size_t>(crumbs_ - 1)] >= crumb_spacing_) {
      if (crumbs_ == kCrumbs) {
        // full: keep every other one at twice the spacing (bounded memory, any path length)
        for (int i = 0; i < kCrumbs / 2; ++i) {
          const auto d = static_cast<std::size_t>(i);
          const auto src = static_cast<std::size_t>(2 * i);
          crumb_pos_[d] = crumb_pos_[src];
          crumb_dir_[d] = crumb_dir_[src];
          crumb_path_[d] = crumb_path_[src];
        }
        crumbs_ = kCrumbs / 2;
        crumb_spacing_ *= T(2);
      }
      const auto c = static_cast<std::size_t>(crumbs_);
      crumb_pos_[c] = x;
      crumb_dir_[c] = last_tangent_;
      crumb_path_[c] = path_;
      ++crumbs_;
    }
  }

  // the ray nearest the goal bearing has no return, or more clearance than the goal needs
  bool goal_ray_free(const Pose2<T>& pose, const Vec2<T>& g, T rho_g,
                     const RayScan<T, MaxRays>& scan) const noexcept {
    const T bearing = wrap(std::atan2(g.y(), g.x()) - pose.theta);
    int best = -1;
    T best_d = std::numeric_limits<T>::infinity();
    for (int k = 0; k < scan.count; ++k) {
      const T dd = std::abs(wrap(scan.angle[static_cast<std::size_t>(k)] - bearing));
      if (dd < best_d) {
        best_d = dd;
        best = k;
      }
    }
    if (best < 0) {
      return true;
    }
    T r;
    bool has_return;
    if (!detail::ray_range(scan, best, r, has_return)) {
      return false;
    }
    return !has_return || (r - params_.radius) > std::min(rho_g, params_.rho_or);
  }

  // §6.1: conic-quadratic attraction, FIRAS repulsion from the closest static return
  Command<T> apf_command(const Pose2<T>& pose, const Vec2<T>& goal, const RayScan<T, MaxRays>& scan,
                         const detail::RobotTerm<T>& robot, Mode& mode) const noexcept {
    const Params<T>& p = params_;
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
          !detail::ray_range(scan, k, r, has_return) || !has_return) {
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
    return detail::map_resultant(Vec2<T>(f + robot.velocity), pose.theta, p);
  }

  void push_history(T rho, T expected) noexcept {
    const auto head = static_cast<std::size_t>(history_head_);
    history_rho_[head] = rho;
    history_expected_[head] = expected;
    history_head_ = (history_head_ + 1) % history_len_;
    history_count_ = std::min(history_count_ + 1, history_len_);
  }

  T oldest_rho() const noexcept {
    // the ring is full when asked: the oldest entry is the one about to be overwritten
    return history_rho_[static_cast<std::size_t>(history_head_)];
  }

  T expected_sum() const noexcept {
    T s = T(0);
    for (int i = 0; i < history_count_; ++i) {
      s += history_expected_[static_cast<std::size_t>(i)];
    }
    return s;
  }

  Params<T> params_{};
  Status params_status_ = Status::kOk;
  StepInfo<T> info_{};
  detail::ObstacleField<T, MaxRays, MaxClusters> field_{};
  detail::StationaryRobots<T, MaxRays> stationary_{};
  T standing_wait_ = T(0);  // how long a standing robot has been the traffic ahead [s]
  bool delivered_ = false;
  // trap detection history (ring of the last T_p/T_c ticks)
  int history_len_ = 1;
  int history_count_ = 0;
  int history_head_ = 0;
  std::array<T, kMaxHistory> history_rho_{};
  std::array<T, kMaxHistory> history_expected_{};
  // circulation state
  bool circulating_ = false;
  T circulation_time_ = T(0);
  T d_hit_ = T(0);
  Vec2<T> last_tangent_ = Vec2<T>::Zero();
  std::int8_t hand_ = 1;  // +1: tangent R(+pi/2) N, for the whole episode
  int episodes_ = 0;
  Vec2<T> hit_point_ = Vec2<T>::Zero();  // where the last episode began
  Vec2<T> end_point_ = Vec2<T>::Zero();  // where the last episode ended
  bool hand_failed_ = false;             // ... by the loop check, a stall or T_circ
  T margin_ = T(0);                      // this episode's leave margin
  // no-progress check
  Vec2<T> stall_point_ = Vec2<T>::Zero();
  T stall_time_ = T(0);
  int stalls_ = 0;
  Vec2<T> last_position_ = Vec2<T>::Zero();
  T path_ = T(0);  // path length of this episode [m]
  // breadcrumbs of this episode's path for the loop check
  static constexpr int kCrumbs = 64;
  int crumbs_ = 0;
  T crumb_spacing_ = T(0);
  std::array<Vec2<T>, kCrumbs> crumb_pos_{};
  std::array<Vec2<T>, kCrumbs> crumb_dir_{};
  std::array<T, kCrumbs> crumb_path_{};
};

/// Estimates a leader's position, heading, speed and turn rate from what a follower measures
/// (method.md §4.3): a least-squares line through the measured positions of the last
/// Params::est_window seconds gives position and velocity; the heading is measured ('relhead')
/// or the direction of that velocity above est_v_threshold, else held ('rb'); the turn rate
/// is filtered with est_alpha. While the leader is not visible it is dead-reckoned for
/// dead_reckon_time, then held. Bounded memory, no heap.
template <class T>
class LeaderEstimator {
 public:
  /// Measurements kept for the fit (a window of est_window/dt samples, at most this many).
  static constexpr int kSamples = 32;

  /// Forgets everything.
  void reset() noexcept { *this = LeaderEstimator{}; }

  /// The current estimate (valid once the leader was observed).
  const LeaderEstimate<T>& estimate() const noexcept { return estimate_; }

  /// True when the last update had a usable observation.
  bool visible() const noexcept { return visible_; }

  /// Advances the estimate by dt [s] with observation `z` taken from `pose_F`.
  void update(const Pose2<T>& pose_F, const LeaderObservation<T>& z, T dt,
              const Params<T>& p) noexcept {
    LeaderEstimate<T>& e = estimate_;
    clock_ += dt;
    if (z.oracle) {
      visible_ = false;
      if (z.oracle_pose.finite() && all_finite(z.oracle_v, z.oracle_omega)) {
        e.valid = true;
        e.position = z.oracle_pose.position();
        e.heading = z.oracle_pose.theta;
        e.speed = z.oracle_v;
        e.turn_rate = z.oracle_omega;
        e.occluded_time = T(0);
        visible_ = true;
      }
      return;
    }
    const bool usable = z.visible && pose_F.finite() && all_finite(z.range, z.bearing) &&
                        z.range >= T(0) && (!z.has_heading || std::isfinite(z.relative_heading));
    if (!usable) {
      visible_ = false;
      coast(dt, p);
      return;
    }
    const Vec2<T> m = pose_F.position() + z.range * unit(pose_F.theta + z.bearing);
    const bool first = !e.valid;
    push_sample(m);
    // finite differences of noisy positions (sigma 2 cm at 10 Hz) would give +-0.2 m/s of
    // velocity noise, enough to spin the heading estimate of a leader that has stopped
    Vec2<T> fitted = m;
    Vec2<T> velocity = Vec2<T>::Zero();
    T speed_sigma = T(0);
    fit(p, fitted, velocity, speed_sigma);
    e.valid = true;
    T heading = e.heading;
    if (z.has_heading) {
      heading = wrap(pose_F.theta + z.relative_heading);
    } else if (first) {
      heading = pose_F.theta;  // nothing better yet: formations start aligned
    } else if (velocity.norm() > std::max(p.est_v_threshold, T(4) * speed_sigma)) {
      // only a velocity well above its own noise, three ticks running, says where the
      // leader is heading, and the more so the faster it is; a stopped leader keeps the
      // heading it had, and no estimate turns faster than omega_max
      if (++moving_ticks_ >= 3) {
        const T speed = velocity.norm();
        const T floor = std::max(p.est_v_threshold, T(4) * speed_sigma);
        const T weight = clamp((speed - floor) / speed, T(0), T(1));
        const T turn = wrap(std::atan2(velocity.y(), velocity.x()) - e.heading) * weight;
        heading = wrap(e.heading + clamp(turn, -p.omega_max * dt, p.omega_max * dt));
      }
    }
    if (!(velocity.norm() > std::max(p.est_v_threshold, T(4) * speed_sigma))) {
      moving_ticks_ = 0;
    }
    if (first) {
      e.turn_rate = T(0);
    } else {
      const T a = p.est_alpha;
      e.turn_rate = (T(1) - a) * e.turn_rate + a * wrap(heading - e.heading) / dt;
    }
    e.heading = heading;
    e.position = fitted;
    e.speed = velocity.norm();
    e.occluded_time = T(0);
    visible_ = true;
  }

  /// Dead-reckons over dt [s] without an observation (a gap in tracking).
  void coast(T dt, const Params<T>& p) noexcept {
    LeaderEstimate<T>& e = estimate_;
    if (!e.valid || !(dt > T(0))) {
      return;
    }
    const T before = e.occluded_time;
    e.occluded_time += dt;
    const T moving = std::max(T(0), std::min(e.occluded_time, p.dead_reckon_time) - before);
    if (moving > T(0)) {
      e.position += e.speed * moving * unit(e.heading);
      e.heading = wrap(e.heading + e.turn_rate * moving);
    }
  }

 private:
  void push_sample(const Vec2<T>& m) noexcept {
    const auto head = static_cast<std::size_t>(head_);
    sample_pos_[head] = m;
    sample_time_[head] = clock_;
    head_ = (head_ + 1) % kSamples;
    count_ = std::min(count_ + 1, kSamples);
  }

  // position at the newest sample and velocity of the least-squares line over the window,
  // with the standard error of each velocity component from the fit's residuals
  void fit(const Params<T>& p, Vec2<T>& position, Vec2<T>& velocity,
           T& velocity_sigma) const noexcept {
    T st = T(0);
    T n = T(0);
    Vec2<T> sp = Vec2<T>::Zero();
    for (int i = 0; i < count_; ++i) {
      const auto iu = static_cast<std::size_t>(i);
      if (clock_ - sample_time_[iu] <= p.est_window + T(1e-6)) {
        st += sample_time_[iu] - clock_;
        sp += sample_pos_[iu];
        n += T(1);
      }
    }
    if (n < T(3)) {
      return;  // too few: raw position, no velocity
    }
    const T mt = st / n;
    const Vec2<T> mp = sp / n;
    T stt = T(0);
    Vec2<T> stp = Vec2<T>::Zero();
    for (int i = 0; i < count_; ++i) {
      const auto iu = static_cast<std::size_t>(i);
      if (clock_ - sample_time_[iu] <= p.est_window + T(1e-6)) {
        const T d = sample_time_[iu] - clock_ - mt;
        stt += d * d;
        stp += d * (sample_pos_[iu] - mp);
      }
    }
    if (!(stt > T(0))) {
      return;
    }
    velocity = stp / stt;
    position = mp - velocity * mt;
    T residual = T(0);
    for (int i = 0; i < count_; ++i) {
      const auto iu = static_cast<std::size_t>(i);
      if (clock_ - sample_time_[iu] <= p.est_window + T(1e-6)) {
        const T d = sample_time_[iu] - clock_ - mt;
        residual += (sample_pos_[iu] - (mp + d * velocity)).squaredNorm();
      }
    }
    velocity_sigma = std::sqrt(residual / (T(2) * (n - T(2))) / stt);
  }

  LeaderEstimate<T> estimate_{};
  bool visible_ = false;
  int moving_ticks_ = 0;
  T clock_ = T(0);
  int head_ = 0;
  int count_ = 0;
  std::array<Vec2<T>, kSamples> sample_pos_{};
  std::array<T, kSamples> sample_time_{};
};

/// Leader-follower controller (§4): the separation-bearing (l-psi) law on the offset point,
/// driven by an estimate of the leader built from range/bearing measurements, plus the VP
/// obstacle and inter-robot terms so that the formation deforms around obstacles.
/// The follower never knows the leader's goal. It keeps one leader estimate per robot it
/// tracks (LeaderObservation::robot_id; two at a time: its own leader and a chain target),
/// so switching to the robot in front while the leader is occluded and back again does not
/// throw away what it knew about the leader.
template <class T, int MaxRays = 360, int MaxClusters = 32>
class FollowerController {
  static_assert(std::is_floating_point_v<T>, "T must be a floating-point type");
  static constexpr int kTracked = 2;

 public:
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
  [[nodiscard]] Status step(const Pose2<T>& pose_W, const LeaderObservation<T>& leader,
                            const FormationSlot<T>& slot, const RayScan<T, MaxRays>& scan, T dt,
                            Command<T>& out) noexcept {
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
    if (slot_seek(pose_W, e, slot, scan, dt, out)) {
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
    const detail::ObstacleTerm<T> obs = field_.update(pose_W, scan, g_ref, p, p.k_n, p.k_t, dt);
    const detail::RobotTerm<T> robot = detail::robot_term(pose_W, scan, p);
    const Vec2<T> u = u_f + obs.velocity + robot.velocity;
    Command<T> cmd;
    cmd.v = clamp(u.dot(h), p.v_min, p.v_max);
    cmd.omega = clamp(u.dot(perp(h)) / p.offset_d, -p.omega_max, p.omega_max);
    cmd.v = detail::safety_limit(scan, p, cmd.v);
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
                 const RayScan<T, MaxRays>& scan, T dt, Command<T>& out) noexcept {
    const Params<T>& p = params_;
    if (!(p.slot_seek_time > T(0))) {
      return false;
    }
    leader_still_time_ = e.speed < p.est_v_threshold ? leader_still_time_ + dt : T(0);
    // the robot centre's place when the controlled point sits on the slot, heading as the leader
    const Vec2<T> target =
        e.position + slot.range * unit(e.heading + slot.bearing) - p.offset_d * unit(e.heading);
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
      seek_.set_params(p);  // fresh latches and trap history for this approach
    }
    const Status st = seek_.step(pose, target, scan, dt, out);
    info_ = seek_.info();
    info_.status = st == Status::kDelivered ? Status::kOk : st;
    info_.formation_error_l = T(0);
    info_.formation_error_psi = T(0);
    const Vec2<T> rel = pose.position() + p.offset_d * unit(pose.theta) - e.position;
    if (rel.norm() > T(1e-9)) {
      info_.formation_error_l = rel.norm() - slot.range;
      info_.formation_error_psi =
          wrap(slot.bearing - wrap(std::atan2(rel.y(), rel.x()) - e.heading));
    }
    return true;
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
  // slot seeking toward a stopped leader's slot
  GoalController<T, MaxRays, MaxClusters> seek_{};
  bool seeking_ = false;
  T leader_still_time_ = T(0);
};

}  // namespace vpf
