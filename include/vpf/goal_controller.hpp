// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// GoalController: the goal-seeking controller of a leader or a robot travelling alone. The VP
/// goal law (method.md §2.1-§2.6: attraction, spiral-vortex obstacle terms, robot term, GNRON
/// fade, heading law) with the optional trap escape (§2.7, detail/escape.hpp), or a baseline:
/// the APF (§6.1, detail/apf.hpp), DWA (detail/dwa.hpp), VFH+ (detail/vfh.hpp) or ORCA
/// (detail/orca.hpp). All of them end in the safety layer (§2.6, detail/safety.hpp).

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <type_traits>

#include <vpf/config.hpp>
#include <vpf/detail/apf.hpp>
#include <vpf/detail/dwa.hpp>
#include <vpf/detail/escape.hpp>
#include <vpf/detail/heading.hpp>
#include <vpf/detail/obstacles.hpp>
#include <vpf/detail/orca.hpp>
#include <vpf/detail/rays.hpp>
#include <vpf/detail/robots.hpp>
#include <vpf/detail/safety.hpp>
#include <vpf/detail/vfh.hpp>
#include <vpf/local_map.hpp>
#include <vpf/neighbour_state.hpp>
#include <vpf/params.hpp>
#include <vpf/scan.hpp>
#include <vpf/status.hpp>
#include <vpf/step_info.hpp>
#include <vpf/types.hpp>
#include <vpf/workspace.hpp>

namespace vpf {

/// Goal-seeking controller for a leader or a robot travelling alone.
///
/// Params::method selects the velocity-potential law (default) or a baseline; the VP
/// ablations are parameters (k_t = 0: no vortex; escape = false: the paper's reactive law;
/// omega_mode = kPaperSum: the paper's literal heading law). The baselines never circulate.
/// @tparam MaxRays scan capacity; @tparam MaxClusters obstacle clusters kept per tick;
/// @tparam S where the step's scratch lives (vpf::Scratch; kShared: every step is handed a
/// Workspace, and the controller is its state alone, a few kilobytes);
/// @tparam MaxHistory the longest trap-detection history, in control periods;
/// @tparam MapCells the side of the memory mode's map (vpf::LocalMap), in cells.
template <class T, int MaxRays = 360, int MaxClusters = 32, Scratch S = Scratch::kOwn,
          int MaxHistory = 512, int MapCells = 128>
class GoalController {
  static_assert(std::is_floating_point_v<T>, "T must be a floating-point type");

 public:
  /// The scratch a step uses (vpf::Workspace).
  using Work = Workspace<T, MaxRays, MaxClusters>;

  /// Longest trap-detection history, in control periods (T_p / T_c must not exceed it).
  static constexpr int kMaxHistory = MaxHistory;

  /// The memory mode's map and its scratch (Params::memory).
  using Map = LocalMap<T, MapCells>;
  using MapWork = typename Map::Scratch;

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
    escape_.set_history_len(
        params_status_ == Status::kOk
            ? static_cast<int>(std::lround(params.trap_window / params.control_period))
            : 1);
    reset();
  }

  /// Capacity of set_own_group().
  static constexpr int kMaxOwnGroup = 16;

  /// This robot's own formation, by the ids its scan's robot returns carry (a leader's
  /// followers, and theirs). The sign rules kTraffic and kIsland do not count them as someone
  /// to meet: a leader that turns round in a dead end faces its own column, which is not
  /// traffic (docs/method-extensions.md §1.7). Kept by reset() and set_params(). False, and
  /// the group unchanged, for count < 0, count > kMaxOwnGroup or a null `ids` with count > 0.
  bool set_own_group(const std::int32_t* ids, int count) noexcept {
    if (count < 0 || count > kMaxOwnGroup || (ids == nullptr && count > 0)) {
      return false;
    }
    for (int k = 0; k < count; ++k) {
      own_group_[static_cast<std::size_t>(k)] = ids[k];
    }
    own_count_ = count;
    return true;
  }

  /// Forgets all state kept between ticks: clusters and sign latches, engagement, trap
  /// history, circulation, the delivered latch.
  void reset() noexcept {
    field_.reset();
    stationary_.reset();
    standing_wait_ = T(0);
    info_ = StepInfo<T>{};
    delivered_ = false;
    final_line_ = false;
    last_omega_ = T(0);
    last_v_ = T(0);
    escape_.reset();
    vfh_.reset();
    if (map_ != nullptr) {
      map_->set_cell_size(params_.memory_cell);
    }
    way_progress_ = T(0);
    has_previous_ = false;
  }

  /// Gives the memory mode (Params::memory) its map and the scratch of its wavefront, both
  /// the caller's: they must outlive the controller's steps, and no other controller may use
  /// them (the scratch may be shared by controllers stepped in turn). Forgets the map.
  /// Without them the memory mode is off.
  void attach_memory(Map& map, MapWork& scratch) noexcept {
    map_ = &map;
    map_work_ = &scratch;
    map_->set_cell_size(params_.memory_cell);
    way_progress_ = T(0);
    has_previous_ = false;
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
  template <Scratch Own = S, std::enable_if_t<Own == Scratch::kOwn, int> = 0>
  [[nodiscard]] Status step(const Pose2<T>& pose_W, const Vec2<T>& goal_W,
                            const RayScan<T, MaxRays>& scan_in, T dt, Command<T>& out) noexcept {
    return step(pose_W, goal_W, scan_in, Neighbours<T>{}, dt, out);
  }

  /// One control step told of the robots around (their states in the frame of `pose_W`, e.g.
  /// from NeighbourTable::states()). Only kOrca reads them; the other laws see the robots in
  /// the scan alone. Invalid entries (not finite) are skipped. The controller's own workspace.
  template <Scratch Own = S, std::enable_if_t<Own == Scratch::kOwn, int> = 0>
  [[nodiscard]] Status step(const Pose2<T>& pose_W, const Vec2<T>& goal_W,
                            const RayScan<T, MaxRays>& scan_in, const Neighbours<T>& neighbours,
                            T dt, Command<T>& out) noexcept {
    return step(pose_W, goal_W, scan_in, neighbours, dt, out, own_work_);
  }

  /// The same step with `work` as its scratch: any workspace that no other step uses at the
  /// same time (its contents never change the result).
  [[nodiscard]] Status step(const Pose2<T>& pose_W, const Vec2<T>& goal_W,
                            const RayScan<T, MaxRays>& scan_in, const Neighbours<T>& neighbours,
                            T dt, Command<T>& out, Work& work) noexcept {
    out = Command<T>{};
    const Command<T> in_flight{last_v_, last_omega_};
    const T omega_in_flight = last_omega_;
    last_omega_ = T(0);  // whatever this step returns is what will be in flight next
    last_v_ = T(0);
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
    // the rays' unit vectors, once a step: the classified scan has the input's angles
    const Vec2<T>* const dirs = work.directions.of(scan_in);
    // robots standing still count as static geometry from here on
    const RayScan<T, MaxRays>& scan =
        stationary_.classify(pose_W, scan_in, p, dt, work.stationary, dirs);
    const Vec2<T> d = goal_W - pose_W.position();
    const T rho_g = d.norm();
    const bool was_on_line = final_line_;
    final_line_ = on_final_line(pose_W, d, rho_g);
    if (delivered_ || rho_g < p.eps_goal ||
        (was_on_line && passed_on_final_line(pose_W, d, rho_g))) {
      delivered_ = true;
      return finish(Status::kDelivered, Mode::kDelivered);
    }
    const Vec2<T> g = d / rho_g;
    const detail::RobotTerm<T> robot = detail::robot_term(pose_W, scan, p);
    Command<T> cmd;
    Mode mode = Mode::kFree;
    bool overflow = false;
    if (p.method == Method::kApf) {
      cmd = detail::apf_command(pose_W, goal_W, scan, robot, p, mode);
    } else if (p.method == Method::kDwa) {
      cmd = detail::dwa_command(pose_W, goal_W, scan, in_flight, p, work.points, mode);
    } else if (p.method == Method::kVfh) {
      cmd = vfh_.command(pose_W, goal_W, scan, in_flight.v, p, mode);
    } else if (p.method == Method::kOrca) {
      // the raw labels: a return of a listed neighbour is that neighbour's, standing or not
      cmd = detail::orca_command(pose_W, goal_W, scan_in, neighbours, in_flight, p, mode);
    } else {
      cmd = vp_command(pose_W, goal_W, g, rho_g, scan, dirs, robot, dt, omega_in_flight, mode,
                       overflow, work);
    }
    if (final_line_) {
      cmd.omega = T(0);
    }
    cmd.v = detail::safety_limit(scan, p, cmd.v, dirs, cmd.omega);
    out = detail::bounded(cmd, p);
    last_omega_ = out.omega;
    last_v_ = out.v;
    return finish(overflow ? Status::kClusterOverflow : Status::kOk, mode);
  }

 private:
  /// The final approach (issue #19): a goal within rho_gr that lies ahead and within eps_goal
  /// of the heading line is reached by driving straight on (no turn), and the line is kept
  /// while the goal stays within 2 eps_goal of it. Steering at the last centimetres turns a
  /// localised robot around: a fix that moves its estimate 2 cm sideways at 10 cm from the
  /// goal swings the goal's bearing by 0.2 rad, and it arrived turned by up to 70 degrees
  /// (narrow_passage, localisation sigma 3 cm), which turns its formation's slots with it.
  bool on_final_line(const Pose2<T>& pose_W, const Vec2<T>& to_goal, T rho_g) const noexcept {
    const Vec2<T> h = unit(pose_W.theta);
    const T keep = final_line_ ? T(2) : T(1);
    return rho_g < params_.rho_gr && to_goal.dot(h) > T(0) &&
           std::abs(to_goal.dot(perp(h))) < keep * params_.eps_goal;
  }

  /// On the final line the goal has come abeam: the robot passed it within 2 eps_goal, as
  /// close as its line lets it, and is there (turning back would not get it closer).
  bool passed_on_final_line(const Pose2<T>& pose_W, const Vec2<T>& to_goal,
                            T rho_g) const noexcept {
    return to_goal.dot(unit(pose_W.theta)) <= T(0) && rho_g < T(2) * params_.eps_goal;
  }

  /// A robot return in the front half-plane (|alpha| < pi/2) that is not of the own group
  /// (set_own_group): someone to meet. kTraffic counts moving robots only; kIsland standing
  /// ones too (classified static by then, they keep their robot_id): a robot standing in a
  /// crowd is traffic that will move again, and where the warehouse's flows cross most of the
  /// robots in view stand.
  bool meets_someone_ahead(const RayScan<T, MaxRays>& scan, const detail::RobotTerm<T>& robot,
                           bool standing_too) const noexcept {
    if (own_count_ == 0 && std::isfinite(robot.clearance_ahead)) {
      return true;
    }
    if (own_count_ == 0 && !standing_too) {
      return false;
    }
    const auto own_begin = own_group_.begin();
    const auto own_end = own_begin + own_count_;
    for (int k = 0; k < scan.count; ++k) {
      const auto ku = static_cast<std::size_t>(k);
      const bool robot_return =
          scan.hit[ku] == HitClass::kRobot || (standing_too && scan.robot_id[ku] >= 0);
      T r;
      bool has_return;
      if (robot_return && detail::ray_range(scan, k, r, has_return) && has_return &&
          std::abs(wrap(scan.angle[ku])) < kPi<T> / T(2) &&
          std::find(own_begin, own_end, scan.robot_id[ku]) == own_end) {
        return true;
      }
    }
    return false;
  }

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
  // `dirs`: unit(scan.angle[k]) (RayDirections::of)
  Command<T> vp_command(const Pose2<T>& pose, const Vec2<T>& goal, const Vec2<T>& g, T rho_g,
                        const RayScan<T, MaxRays>& scan, const Vec2<T>* dirs,
                        const detail::RobotTerm<T>& robot, T dt, T omega_in_flight, Mode& mode,
                        bool& overflow, Work& work) noexcept {
    const Params<T>& p = params_;
    // §2.9: where the map says the straight line is blocked, its way round is the goal
    // direction of the flow and of the vortices' sign rule; its length is the progress
    Vec2<T> way = Vec2<T>::Zero();
    const T to_go = remember(pose, goal, rho_g, scan, way);
    const Vec2<T> g_flow = way.squaredNorm() > T(0) ? way : g;
    // eqs 11, 12, 15, 21: uniform flow toward the goal, slowed near it
    const T f_g = std::exp(-rho_g / p.rho_gr);
    Vec2<T> a = p.k_a * p.v_max * (T(1) - f_g) * g_flow;
    // kTraffic, kIsland: with a moving robot in view ahead (kIsland: or a standing one), the
    // crowd's rule (turn right, as at a robot; kIsland only round an island); alone, the goal's.
    // Four flows crossing between stations met head-on at every corner when each took its
    // goal's side; a robot alone in a gap or a pocket needs its goal's side (one sense for all
    // sent narrow_passage's leader round the wrong end of its wall). Any range: a robot seen
    // late is the one met round the station that hid it. kIsland keeps walls on the goal's
    // side: passed counter-clockwise, a corridor's wall pushed robots into the ones they met.
    const bool to_meet =
        (p.vortex_sign == VortexSign::kTraffic || p.vortex_sign == VortexSign::kIsland) &&
        meets_someone_ahead(scan, robot, p.vortex_sign == VortexSign::kIsland);
    const VortexSign sign_rule = detail::resolve_sign_rule(p.vortex_sign, to_meet);
    detail::ObstacleTerm<T> obs =
        field_.update(pose, scan, g_flow, sign_rule, p, p.k_n, p.k_t, dt, work.field);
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
    if (p.escape &&
        escape_.update(pose, g, rho_g, to_go, way, f_g, scan, field_.clusters(work.field), obs,
                       traffic, dt, p, info_, a, o, dirs)) {
      mode = Mode::kCirculate;
    } else if (w_o > T(0) || robot.weight > T(0)) {
      mode = Mode::kAvoid;
    }
    // sliding along contact (§5.4 of docs/method-extensions.md); in an escape only where a
    // robot is in the band: the boundary following keeps its own distance to the wall it
    // follows, and slid along it the robot ran into gaps narrower than itself and stood there
    // until the stall rule turned it back (clutter seed 76 timed out so; 97 instead of 99 of
    // 100). Next to robots the escape needs it: without, the warehouse loses robots to knots.
    const Vec2<T> v_r = detail::slide_along_contact<T, MaxRays>(
        a + o + robot.velocity, pose, scan, p,
        mode == Mode::kCirculate ? info_.clearance_robot
                                 : std::min(info_.clearance_static, info_.clearance_robot));
    // the heading this command will meet: the turn still in flight (the last command, for
    // command_latency) is on its way; steering from the heading of the scan overshoots and
    // the boundary following of an escape oscillates (issue #19)
    const T theta = wrap(pose.theta + omega_in_flight * p.command_latency);
    Command<T> cmd = detail::map_resultant(v_r, theta, p);
    if (p.omega_mode == OmegaMode::kPaperSum && mode != Mode::kCirculate) {
      cmd.omega = detail::paper_sum_omega(g, f_g, o, w_o, robot, theta, p);
    }
    if (p.speed_mode == SpeedMode::kMagnitude && w_o <= T(0) && robot.weight <= T(0)) {
      cmd.v = std::min(p.v_max, v_r.norm());
    }
    return cmd;
  }

  // The memory mode's tick (§2.9): writes the scan into the map and reads the wavefront.
  // Returns the distance whose shrinking is progress: rho_g without memory; with it, the sum
  // of what each tick descended on that tick's map (a wall newly seen lengthens the way, but
  // is no step back, and must not look like a trap); `way`: set to the map's direction where
  // it sees a detour.
  T remember(const Pose2<T>& pose, const Vec2<T>& goal, T rho_g, const RayScan<T, MaxRays>& scan,
             Vec2<T>& way) noexcept {
    const Params<T>& p = params_;
    if (!p.memory || map_ == nullptr) {
      return rho_g;
    }
    map_->integrate(pose, scan);
    const Vec2<T> x = pose.position();
    const MapGuide<T> guide = map_->guide(x, has_previous_ ? previous_ : x, goal, p.radius,
                                          p.memory_lookahead, *map_work_);
    if (guide.valid) {
      way_progress_ -= has_previous_ ? guide.cost_from_previous - guide.cost : T(0);
      if (guide.detour) {
        way = guide.direction;
      }
    } else {
      // walled in on the map (what it saw has moved on): forget it, and see afresh
      way_progress_ -= has_previous_ ? previous_rho_ - rho_g : T(0);
      map_->reset();
    }
    previous_ = x;
    previous_rho_ = rho_g;
    has_previous_ = true;
    return way_progress_;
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

  Params<T> params_{};
  Status params_status_ = Status::kOk;
  std::array<std::int32_t, static_cast<std::size_t>(kMaxOwnGroup)> own_group_{};
  int own_count_ = 0;
  StepInfo<T> info_{};
  detail::ObstacleField<T, MaxRays, MaxClusters> field_{};
  detail::StationaryRobots<T, MaxRays> stationary_{};
  T standing_wait_ = T(0);  // how long a standing robot has been the traffic ahead [s]
  bool delivered_ = false;
  bool final_line_ = false;   ///< driving straight at the goal (on_final_line)
  T last_omega_ = T(0);       ///< the turn rate commanded last (still in flight: vp_command)
  T last_v_ = T(0);           ///< the speed commanded last (DWA's window, VFH+'s turn circle)
  detail::VfhPlus<T> vfh_{};  ///< VFH+'s hysteresis and last direction (method kVfh)
  // trap detection and circulation (§2.7)
  detail::TrapEscape<T, MaxRays, MaxClusters, kMaxHistory> escape_{};
  detail::OwnWorkspace<Work, S> own_work_{};  ///< the scratch of Scratch::kOwn
  // memory mode (§2.9): the caller's map and scratch, and the progress along its way
  Map* map_ = nullptr;
  MapWork* map_work_ = nullptr;
  T way_progress_ = T(0);  ///< minus the way descended so far [m]
  Vec2<T> previous_ = Vec2<T>::Zero();
  T previous_rho_ = T(0);
  bool has_previous_ = false;
};

}  // namespace vpf
