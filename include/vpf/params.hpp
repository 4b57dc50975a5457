// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// Parameters of the controllers with the defaults of method.md §9, and their validation.

#include <cstdint>

#include <vpf/config.hpp>
#include <vpf/status.hpp>

namespace vpf {

/// How omega is computed from the combined field (method.md §2.6).
enum class OmegaMode : std::uint8_t {
  kResultant = 0,  ///< track the direction of the resultant velocity (default)
  kPaperSum = 1,   ///< the paper's summed heading corrections (fidelity comparisons only)
};

/// How v is computed from the combined field (method.md §2.6).
enum class SpeedMode : std::uint8_t {
  kProjection = 0,  ///< v = v_r . heading (default)
  kMagnitude = 1,   ///< v = min(v_max, |v_r|) while nothing is in either safety window
};

/// Which obstacle clusters contribute (method.md §2.3).
enum class ObstacleMode : std::uint8_t {
  kAllClusters = 0,  ///< sum over clusters: opposite walls cancel (default)
  kClosest = 1,      ///< only the cluster holding the closest return (the paper's single ray)
};

/// Which way a spiral vortex turns around a newly seen obstacle cluster (s_C, method.md §2.4).
enum class VortexSign : std::uint8_t {
  kGoal = 0,              ///< the side of the goal, free space on a tie (§2.4; default)
  kCounterClockwise = 1,  ///< always +1: every robot turns right at an obstacle, as at a robot
  kClockwise = 2,         ///< always -1: every robot turns left
  kTraffic = 3,  ///< kCounterClockwise while a moving robot return is in the front half-plane
                 ///< (someone to meet: turn right, as at a robot), else kGoal
  kIsland = 4,   ///< as kTraffic, with standing robots too, but the crowd's sense only round an
                 ///< island (an outline that ends within a few metres, as a station's does)
};

/// Which law drives a goal-seeking robot.
enum class Method : std::uint8_t {
  kVelocityPotential = 0,  ///< uniform flow + spiral vortices (the paper)
  kApf = 1,                ///< Khatib-style artificial potential field baseline (§6.1)
  kDwa = 2,                ///< dynamic window approach baseline (Fox et al. 1997; issue #23)
  kVfh = 3,                ///< VFH+ baseline (Ulrich & Borenstein 1998; issue #23)
  kOrca = 4,  ///< ORCA baseline (van den Berg et al. 2011; issue #23): needs the neighbours
};

/// The local planners of the head-to-head (issue #23): a follower drives to its slot point
/// with them as its goal, where the VP and APF laws have the l-psi law.
constexpr bool is_local_planner(Method m) noexcept {
  return m == Method::kDwa || m == Method::kVfh || m == Method::kOrca;
}

/// Every gain and threshold of the core. Lengths [m], times [s], speeds [m/s], VP gains [m^2/s].
/// Get one from default_params() and edit it; validate() before use (step() does too).
template <class T>
struct Params {
  Method method = Method::kVelocityPotential;  ///< goal-seeking law
  // robot
  T radius = T(0.25);         ///< body radius r [m], > 0
  T v_max = T(0.4);           ///< forward speed limit [m/s], > 0
  T v_min = T(0);             ///< lowest forward speed [m/s], 0 = no reversing, <= v_max
  T omega_max = T(1.0);       ///< turn-rate limit [rad/s], > 0
  T control_period = T(0.1);  ///< T_c [s], > 0; the rate step() is called at
  // attraction (eqs 11, 12, 15, 21)
  T k_a = T(1);          ///< attraction gain (eq. 21 forces 1)
  T rho_gr = T(0.5);     ///< goal slow-down length scale rho_GR [m], > 0
  T eps_goal = T(0.05);  ///< goal tolerance eps_G [m], > 0
  bool gnron = true;     ///< attenuate obstacle terms near the goal (§2.5)
  // static obstacles (§2.2-2.4)
  T rho_or = T(0.8);      ///< safety window on clearance rho_OR [m], > 0
  T k_n = T(0.10);        ///< normal (source) gain [m^2/s], >= 0
  T k_t = T(0.20);        ///< tangential (vortex) gain [m^2/s], >= 0
  T rho_floor = T(0.02);  ///< floor on rho in 1/rho [m], > 0
  T d_link = T(0.6);      ///< hit points closer than this join one cluster [m], > 0
  T d_assoc = T(0.3);     ///< association radius across ticks [m], >= 0
  T tau_tie = T(0.1);     ///< |tangent . goal| below this is a tie, in [0, 1)
  bool gap_close = true;  ///< merge clusters across see-through sub-robot gaps (§2.2 2b)
  ObstacleMode obstacle_mode = ObstacleMode::kAllClusters;  ///< cluster combination
  VortexSign vortex_sign = VortexSign::kGoal;  ///< the vortex's sense around a new cluster:
                                               ///< the goal's side, or a crowd's traffic rule
  T release_factor = T(1.2);  ///< engagement drops beyond release_factor*rho_OR ...
  T release_time = T(1.0);    ///< ... for this long [s]
  // heading law (§2.6)
  OmegaMode omega_mode = OmegaMode::kResultant;   ///< omega law
  SpeedMode speed_mode = SpeedMode::kProjection;  ///< v law
  T k_h = T(1);                                   ///< heading gain (the paper's k_a of eq. 23)
  T tau_h = T(0.5);                               ///< heading time constant [s], > 0
  T k_o = T(3);                                   ///< obstacle heading gain of paper_sum
  // safety layer (§2.6)
  T c_stop = T(0.05);                       ///< front clearance below which v = 0 [m], >= 0
  T c_slow = T(0.3);                        ///< slow-down band above c_stop [m], >= 0 (0 = off)
  T safety_sector = T(1.0471975511965976);  ///< half-angle of the front sector [rad], (0, pi]
  T slide_clearance = T(0.1);  ///< a return closer than this: the VP velocity loses its part
                               ///< into it, up to two such returns (slide along contact; in an
                               ///< escape robot returns only) [m], >= 0 (0 = off)
  bool safety_arc = true;      ///< the swept corridor also follows the arc of the command's turn
  // the drive (issue #19): the robot's own figures, not gains; set them from the drive's
  // datasheet (the simulator takes them from [actuators]). The defaults are an ideal drive.
  T a_brake = T(0);          ///< deceleration the drive is sure to give [m/s^2], >= 0 (0 = at once)
  T command_latency = T(0);  ///< from the scan to the wheels taking a command [s], >= 0
  T turn_accel = T(0);  ///< angular acceleration the drive gives [rad/s^2], >= 0 (0 = at once);
                        ///< with a_brake, the dynamic window of kDwa
  // inter-robot term (§3)
  T rho_rr = T(0.5);         ///< inter-robot window on clearance [m], > 0
  T k_nr = T(0.20);          ///< inter-robot normal gain [m^2/s], >= 0
  T k_tr = T(0.10);          ///< inter-robot "keep right" tangential gain [m^2/s], >= 0
  T stationary_time = T(2);  ///< goal-seeking robots: a robot return whose implied centre moved
                             ///< less than est_v_threshold * this over this long is treated as
                             ///< static geometry [s], >= 0 (0 = off: all robots keep right)
  // trap escape / circulation (§2.7)
  bool escape = true;        ///< enable the circulation mode
  T trap_window = T(8);      ///< T_p [s], > control_period
  T trap_progress = T(0.2);  ///< kappa in (0, 1)
  T leave_margin = T(0.2);   ///< delta [m], >= 0
  T c_ref = T(0.15);  ///< boundary-following clearance [m], > 0 (0.4 in method.md: in clutter
                      ///< it keeps the robot off the gaps that lead out of a pocket)
  T k_c = T(1.5);     ///< boundary-following gain, >= 0
  T circulation_timeout = T(200);  ///< T_circ [s], > 0
  T loop_radius = T(0.3);          ///< back on the episode's own path within this: a loop, the
                           ///< episode ends and the next takes the other hand [m]; >= 0 (0 = off)
  T traffic_clearance = T(0.5);  ///< a robot ahead (|alpha| < 90 deg) closer than this is
                                 ///< traffic: the tick does not count toward trap detection
                                 ///< [m], >= 0 (0 = off, the method's §2.7 as written)
  T traffic_patience = T(8);     ///< a robot standing within traffic_clearance ahead (one seen
                                 ///< as static geometry, stationary_time) is traffic too, for
                                 ///< this long; then waiting for it counts toward trap detection
                                 ///< (it may be parked for good) [s], >= 0 (0 = never traffic).
                                 ///< stationary_time + this + trap_window (18 s) is how long the
                                 ///< escape can take to start: keep it under the simulator's
                                 ///< stuck_time (20 s)
  T stall_time = T(20);  ///< circulating without moving c_ref for this long: stalled (a gap it
                         ///< cannot pass); the episode takes the other hand, the second time it
                         ///< ends [s]; >= 0 (0 = off)
  T traffic_exit_time = T(8);  ///< an escape episode that traffic (traffic_clearance,
                               ///< traffic_patience) holds this long without a break ends, not
                               ///< failed: a crowd holds the robot, not a trap [s]; >= 0 (0 = off)
  // memory mode (method.md §2.9, vpf/local_map.hpp): a local map of the robot's own scans,
  // and the wavefront on it, choose the way round what it has seen. Needs a map attached to
  // the controller (GoalController::attach_memory); without one it is off.
  bool memory = false;        ///< steer by the local map's wavefront where it sees a detour
  T memory_cell = T(0.15);    ///< the map's cell size [m], > 0
  T memory_lookahead = T(3);  ///< how far along the wavefront's way it aims [m], > 0
  // APF baseline (§6.1)
  T apf_d_star = T(1.0);  ///< conic/quadratic switch distance [m], > 0
  T apf_rho0 = T(0.8);    ///< repulsion range [m], > 0
  T apf_eta = T(0.009);   ///< repulsion gain [m^3/s], >= 0
  // DWA baseline (issue #23, detail/dwa.hpp; weights: Fox et al. 1997's alpha, beta, gamma)
  T dwa_horizon = T(2);          ///< arcs are followed, and must be free, this long [s], > 0
  T dwa_w_heading = T(2);        ///< weight of the goal heading at the arc's end, >= 0
  T dwa_w_clearance = T(0.2);    ///< weight of the free arc length, >= 0
  T dwa_w_speed = T(0.2);        ///< weight of the speed, >= 0
  T dwa_clearance_cap = T(1.0);  ///< free arc length that scores full clearance [m], > 0
  // VFH+ baseline (issue #23, detail/vfh.hpp; weights: Ulrich & Borenstein 1998's mu1..mu3)
  T vfh_window = T(2.0);     ///< active window: returns closer than this count [m], > 0
  T vfh_tau_low = T(0.15);   ///< a sector's density below this frees it, >= 0
  T vfh_tau_high = T(0.3);   ///< ... above this blocks it (hysteresis), >= vfh_tau_low
  T vfh_h_m = T(2.0);        ///< density of the chosen sector that stops the robot, > 0
  T vfh_mu_goal = T(5);      ///< cost weight of the angle to the goal, >= 0
  T vfh_mu_heading = T(2);   ///< ... to the robot's heading, >= 0
  T vfh_mu_previous = T(2);  ///< ... to the direction chosen last, >= 0
  // ORCA baseline (issue #23, detail/orca.hpp)
  T orca_horizon = T(2);         ///< velocity obstacles of neighbours are truncated here [s], > 0
  T orca_horizon_static = T(1);  ///< ... of the scan's point obstacles [s], > 0
  T orca_margin = T(0.05);       ///< added to each radius: the drive's tracking error [m], >= 0
  // leader-follower (§4)
  T offset_d = T(0.2);          ///< controlled point ahead of the axle d [m], > 0
  T a1 = T(0.8);                ///< separation gain [1/s], > 0
  T a2 = T(0.8);                ///< bearing gain [1/s], > 0
  T est_alpha = T(0.3);         ///< leader velocity filter weight in (0, 1]
  T est_v_threshold = T(0.05);  ///< below this the rb estimator holds the heading [m/s]
  T slot_seek_time = T(2);      ///< leader still this long: seek the slot with the VP goal
                                ///< controller and escape [s]; 0 = never (paper-faithful)
  T slot_seek_near = T(0.3);    ///< within this of the slot the l-psi law takes over [m], > 0
  T est_window = T(1.5);        ///< leader velocity: least-squares fit over this window [s], > 0
  T dead_reckon_time = T(3);    ///< dead-reckon an occluded leader this long, then hold [s]
  // AGV baseline (issue #8): a fixed floor trace, stop while anything is close ahead
  T agv_lookahead = T(0.5);        ///< pure-pursuit look-ahead along the route [m], > 0
  T agv_safety_distance = T(0.5);  ///< stop while a return is closer than this ahead [m], > 0
  T agv_safety_sector = T(0.5235987755982988);  ///< half-angle of "ahead" [rad], (0, pi]
};

/// The defaults of method.md §9 for a leader or single robot.
template <class T>
constexpr Params<T> default_params() noexcept {
  return Params<T>{};
}

/// The defaults for a follower: 25 % faster than its leader so that it can catch up (§1).
template <class T>
constexpr Params<T> default_follower_params() noexcept {
  Params<T> p{};
  p.v_max = T(0.5);
  return p;
}

namespace detail {
template <class T>
constexpr bool positive(T x) noexcept {
  return std::isfinite(x) && x > T(0);
}

template <class T>
constexpr bool non_negative(T x) noexcept {
  return std::isfinite(x) && x >= T(0);
}
}  // namespace detail

/// Checks every field's range (see the field comments). Returns kOk or kInvalidParams.
template <class T>
[[nodiscard]] Status validate(const Params<T>& p) noexcept {
  using detail::non_negative;
  using detail::positive;
  const bool ok =
      positive(p.radius) && positive(p.v_max) && non_negative(p.v_min) && p.v_min <= p.v_max &&
      positive(p.omega_max) && positive(p.control_period) && non_negative(p.k_a) &&
      positive(p.rho_gr) && positive(p.eps_goal) && positive(p.rho_or) && non_negative(p.k_n) &&
      non_negative(p.k_t) && positive(p.rho_floor) && positive(p.d_link) &&
      non_negative(p.d_assoc) && non_negative(p.tau_tie) && p.tau_tie < T(1) &&
      p.release_factor >= T(1) && std::isfinite(p.release_factor) && non_negative(p.release_time) &&
      non_negative(p.k_h) && positive(p.tau_h) && non_negative(p.k_o) && non_negative(p.c_stop) &&
      non_negative(p.c_slow) && positive(p.safety_sector) && p.safety_sector <= kPi<T> &&
      non_negative(p.slide_clearance) && non_negative(p.a_brake) &&
      non_negative(p.command_latency) && positive(p.rho_rr) && non_negative(p.k_nr) &&
      non_negative(p.k_tr) && positive(p.trap_window) && p.trap_window > p.control_period &&
      positive(p.trap_progress) && p.trap_progress < T(1) && non_negative(p.leave_margin) &&
      positive(p.c_ref) && non_negative(p.k_c) && positive(p.circulation_timeout) &&
      non_negative(p.loop_radius) && non_negative(p.traffic_clearance) &&
      non_negative(p.traffic_patience) && non_negative(p.stationary_time) &&
      non_negative(p.stall_time) && non_negative(p.traffic_exit_time) && positive(p.memory_cell) &&
      positive(p.memory_lookahead) && positive(p.apf_d_star) && positive(p.apf_rho0) &&
      non_negative(p.apf_eta) && non_negative(p.turn_accel) && positive(p.dwa_horizon) &&
      non_negative(p.dwa_w_heading) && non_negative(p.dwa_w_clearance) &&
      non_negative(p.dwa_w_speed) && positive(p.dwa_clearance_cap) && positive(p.vfh_window) &&
      non_negative(p.vfh_tau_low) && non_negative(p.vfh_tau_high) &&
      p.vfh_tau_low <= p.vfh_tau_high && positive(p.vfh_h_m) && non_negative(p.vfh_mu_goal) &&
      non_negative(p.vfh_mu_heading) && non_negative(p.vfh_mu_previous) &&
      positive(p.orca_horizon) && positive(p.orca_horizon_static) && non_negative(p.orca_margin) &&
      positive(p.offset_d) && positive(p.a1) && positive(p.a2) && positive(p.est_alpha) &&
      p.est_alpha <= T(1) && non_negative(p.est_v_threshold) && positive(p.est_window) &&
      non_negative(p.slot_seek_time) && positive(p.slot_seek_near) &&
      non_negative(p.dead_reckon_time) && positive(p.agv_lookahead) &&
      positive(p.agv_safety_distance) && positive(p.agv_safety_sector) &&
      p.agv_safety_sector <= kPi<T>;
  return ok ? Status::kOk : Status::kInvalidParams;
}

}  // namespace vpf
