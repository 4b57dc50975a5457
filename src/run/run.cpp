// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
/// @file
/// run_seed() and Simulation: the control loop of method.md §1 and the mission bookkeeping of
/// issue #5.
///
/// Over 800 lines (the house limit without a reason, issue #18) because Simulation::Impl is one
/// tick over shared per-robot state (sensing, control, integration, outcomes and the formation
/// manager all read and write Bot); cutting it into files would spread one tick across them
/// without a smaller interface between the parts. TODO(#18): split once the tick has one.
///
/// One tick: scripted world events due now are applied; every robot senses the same world
/// snapshot and computes its command (robots do not move between sensing and control, so
/// sensing and control are interleaved per robot over one scan buffer without changing the
/// semantics; Simulation::observe() senses every robot first and step(commands) then controls
/// them, each with its own controller or an external command: one code path, the same
/// numbers); then all robots are integrated for T_c in `substeps` exact-arc sub-steps with
/// the clearance / collision check after every sub-step.
///
/// Outcome rules (per robot):
/// - success: a leader or single robot is delivered (its controller reports kDelivered; for
///   controller "agv" the end of its route);
///   a follower, after its leader succeeded, is in formation (|l - l_d| < 0.15 m,
///   |psi_d - psi| < 0.2 rad, |v| < 0.03 m/s, true geometry) or parked (moved < 0.05 m for
///   park_time) within 0.5 m of its slot. A robot without a goal and without a leader
///   succeeds at once.
/// - collision: its clearance to static geometry or another robot became negative (checked
///   after every sub-step) while it was not yet done; it is frozen at that sub-step and stays
///   an obstacle for the others. Every contact onset counts in `collisions`, also for robots
///   already done (a robot-robot contact counts once for each robot).
/// - stuck: not done, not circulating, and it stayed within stuck_distance of one point for
///   stuck_time (default 20 s: longer than the escape mode can take to start, 18 s at worst
///   with the default parameters: stationary_time 2 s before a robot that stopped ahead is
///   static, traffic_patience 8 s of waiting for it, then the 8 s trap window); it is stopped.
///   An AGV in its safety stop (Mode::kWaiting) is never stuck: it waits for the way to clear,
///   as a plant's vehicle does (its waiting time and `blocked` say what that cost).
/// - circulation_failed: a goal seeker's escape episode hit its time limit T_circ (method.md
///   §5.3 counts leaving circulation by timeout as a failure); it is stopped there.
/// - timeout: none of the above by t_max. In `paper` termination the run ends when the first
///   goal-seeking robot is delivered: followers then succeed if within 0.5 m of their slot,
///   every other robot that is not done gets "timeout".
///
/// Controller "agv" (issue #8): every robot whose controller is "agv", followers included, is an
/// independent vehicle on its own floor trace (RobotSpec::route). Without one, a single robot or
/// leader drives start -> goal; a follower drives start -> the spot of its slot with its leader
/// standing at the end of the leader's route, heading along its last segment. An AGV follower
/// has no leader in the run (no formation manager, no formation metrics); it succeeds at the end
/// of its route like any AGV.
///
/// Waiting and blocking (issue #8, every controller): a robot that is not done waits while its
/// commanded |v| < kWaitSpeed (an AGV's safety stop, a VP robot turning on the spot or held by
/// its safety layer). It is `blocked` when one such stop lasted stuck_time (20 s: what counts as
/// stuck for the others) or it was still stopped when the run ended without it done.
///
/// Formation manager (issue #5):
/// - Slots: one vpf::FormationManager per leader holds its direct followers' (l_d, psi_d)
///   slots in scenario order. When a follower is lost (stuck or collided) it gives up its slot
///   and the manager re-assigns the remaining followers (highest-priority slots first, fewest
///   moves; see formation.hpp for why).
/// - Occlusion: a follower that has not seen its own leader (line of sight and leader-sensor
///   range) for kRetargetTicks consecutive ticks re-targets by the core's chain rule
///   (vpf::chain_target): among the members of its group (same root leader) that it sees and
///   that are closer to the leader than itself and do not follow it (directly or down the
///   group's tree), the nearest one; it then holds the column
///   slot (l_d = 1.0 m, psi_d = pi, directly behind that robot). The leader position used is
///   the follower's own estimate, or the true one if it never saw its leader (the manager
///   knows the group's initial layout). It returns to its leader and slot once the leader
///   has been visible for kRetargetTicks consecutive ticks. The hysteresis keeps a flickering
///   line of sight from resetting the follower controller every tick (it is reset on every
///   change of target, because its leader estimate belongs to one robot). Without a
///   candidate the follower keeps its leader and dead-reckons (it is told "not visible").
/// - Blocking: a follower held still (|v| < 0.02 m/s) for 2 s while more than 0.3 m from its
///   slot (by its own estimate) chains the same way, and holds the chain for at least 8 s.
///   Why: two wedge followers reach a passage that fits one robot side by side and jam; the
///   one farther from the leader then falls in 1 m behind the other, which frees the way.

#include <algorithm>
#include <atomic>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>

#include <vpf/agv.hpp>
#include <vpf/controller.hpp>
#include <vpf/formation.hpp>
#include <vpf/kinematics.hpp>
#include <vpf/sim/controller_tap.hpp>
#include <vpf/sim/run.hpp>
#include <vpf/sim/scenario.hpp>

#include "common/rng.hpp"
#include "run/amr.hpp"
#include "run/mission.hpp"
#include "run/people.hpp"
#include "run/radio.hpp"
#include "run/robot_model.hpp"
#include "run/workers.hpp"
#include "world/clearance.hpp"
#include "world/sensor.hpp"
#include "world/world.hpp"

namespace vpf::sim {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kRetargetTicks = 3;
// a follower held still for 2 s more than 0.3 m from its slot is blocked (two followers
// jammed side by side at a passage narrower than both): it follows the robot in front for
// 8 s, which makes it back off and lets that one through (the wedge becomes a column)
constexpr int kBlockTicks = 20, kBlockHoldTicks = 80;
constexpr double kBlockSpeed = 0.02, kBlockError = 0.3;
constexpr double kFormL = 0.15, kFormPsi = 0.2, kFormV = 0.03;
constexpr double kParkDistance = 0.05, kSlotTolerance = 0.5;
constexpr int kMaxGroup = 16;        // followers per leader the formation manager handles
constexpr double kWaitSpeed = 0.02;  // |v| below this while not done counts as waiting [m/s]

// A robot's controller is its state alone: the step's scratch is its worker's, and its trap
// history as long as a scenario may ask (kMaxTrapHistory; issue #21)
using GoalCtl = vpf::GoalController<double, kMaxRays, 32, vpf::Scratch::kShared, kMaxTrapHistory>;
using FollowCtl =
    vpf::FollowerController<double, kMaxRays, 32, vpf::Scratch::kShared, kMaxTrapHistory>;
using Work = GoalCtl::Work;
static_assert(std::is_same_v<Work, FollowCtl::Work>, "one workspace serves both");
using Manager = vpf::FormationManager<double, kMaxGroup>;
using AgvCtl = vpf::AgvController<double, kMaxRays, 64>;

struct Anchor {
  Vec2d p{0, 0};
  double t = 0;

  void reset(const Vec2d& q, double time) {
    p = q;
    t = time;
  }

  /// Updates with the current position; returns how long it has stayed within `dist`.
  double still_for(const Vec2d& q, double time, double dist) {
    if ((q - p).norm() >= dist) {
      reset(q, time);
    }
    return time - t;
  }
};

struct Bot {
  const RobotSpec* spec = nullptr;
  int leader = -1;  ///< own leader (followers)
  int root = -1;    ///< root leader of the group (itself for non-followers)
  vpf::Params<double> params;
  std::unique_ptr<GoalCtl> goal_ctl;
  std::unique_ptr<GoalCtl::Map> memory;           ///< the memory mode's map (params.memory)
  std::unique_ptr<GoalCtl::MapWork> memory_work;  ///< ... and its wavefront's scratch
  std::unique_ptr<FollowCtl> follow_ctl;
  std::unique_ptr<AgvCtl> agv_ctl;    ///< controller "agv": the route follower (issue #8)
  std::unique_ptr<AmrNavigator> amr;  ///< controller "amr": its path on the map (issue #23)
  Rng laser_rng{0, 0, Purpose::kLaser};
  Rng leader_rng{0, 0, Purpose::kLeader};
  Rng chain_rng{0, 0, Purpose::kChain};
  Localiser loc;                   ///< the pose its controller gets (issue #19)
  Pose2d believed;                 ///< the pose loc gave last (its start before the first tick)
  double believed_time = 0;        ///< when [s]
  Drive drive;                     ///< how its wheels follow the commands
  vpf::Command<double> applied{};  ///< the velocity it drives with in this tick
  vpf::Command<double> cmd{};
  vpf::Command<double> prev_cmd{};
  vpf::Mode mode = vpf::Mode::kStopped;
  vpf::Status status = vpf::Status::kOk;
  // state of the mission
  Vec2d goal{0, 0};       ///< where it heads now: its goal, or its dock on a loop's way back
  Vec2d dock{0, 0};       ///< a continuous mission's dock: where it started
  bool homeward = false;  ///< continuous mission: on the way back to its dock
  int deliveries = 0;     ///< continuous mission: arrivals at its goal
  bool done = false;
  std::string outcome;
  double done_time = 0;
  int target = -1;           ///< robot currently followed
  Manager* group = nullptr;  ///< formation manager of its leader's group (nullptr: own slot)
  int group_index = -1;      ///< index in that manager
  int occluded_ticks = 0, visible_ticks = 0;
  int blocked_ticks = 0;     ///< ticks the follower has been held still away from its slot
  int block_hold_ticks = 0;  ///< ticks left following the robot in front after a block
  Anchor stuck_anchor, park_anchor;
  /// §5.3's stuck rule, reported beside the run's own: still in any mode while not done
  Anchor still_anchor;
  double longest_still = 0;  ///< [s] the longest such stillness
  bool in_contact = false;
  // metrics
  double path = 0;
  double min_cs = kInf, min_cr = kInf;
  double last_clearance = kInf;
  int collisions = 0;
  double sum_l2 = 0, max_l = 0, sum_psi2 = 0, max_psi = 0;
  int form_samples = 0;
  int circ_episodes = 0;
  double err_l = 0, err_psi = 0;  ///< true formation error this tick (followers)
  long wait_ticks = 0;            ///< ticks stopped while not done
  long stop_ticks = 0;            ///< length of the current stop [ticks]
  long longest_stop = 0;          ///< longest single stop [ticks]
  Vec2d route_end{0, 0};          ///< AGV: the end of its route (external commands' goal)
};

/// The slot a follower holds now: the manager's assignment, or its scenario slot.
vpf::FormationSlot<double> own_slot(const Bot& b) {
  if (b.group != nullptr) {
    return b.group->slot_of(b.group_index);
  }
  vpf::FormationSlot<double> s;
  s.range = b.spec->slot_range;
  s.bearing = b.spec->slot_bearing;
  return s;
}

/// True formation geometry of follower f w.r.t. robot l and slot (range, bearing).
void formation_error(const Pose2d& pf, const Pose2d& pl, double d, double l_d, double psi_d,
                     double& err_l, double& err_psi, double& slot_dist) {
  const Vec2d pfp = pf.position() + d * vpf::unit(pf.theta);
  const Vec2d r = pfp - pl.position();
  const double l = r.norm();
  const double psi = vpf::wrap(std::atan2(r.y(), r.x()) - pl.theta);
  err_l = l - l_d;
  err_psi = vpf::wrap(psi_d - psi);
  const Vec2d slot = pl.position() + l_d * vpf::unit(pl.theta + psi_d);
  slot_dist = (pfp - slot).norm();
}

}  // namespace

/// State of one running seed (see Simulation).
struct Simulation::Impl {
  /// a procedural family's scenario of this seed (scenario_for_seed); empty for a fixed layout
  const std::optional<Scenario> laid_out;
  const Scenario& scenario;
  const std::uint64_t seed;
  const RunOptions options;
  const std::size_t n;
  const double tc;
  int substeps = 1;
  double h = 0;
  long max_ticks = 0;
  std::vector<Pose2d> starts;
  std::unique_ptr<World> world;
  std::unique_ptr<People> people;     ///< the pedestrians (the people family), else empty
  std::unique_ptr<AmrMaps> amr_maps;  ///< the plant's map for controller "amr" (issue #23)
  std::vector<Bot> bots;
  std::vector<std::unique_ptr<Manager>> managers;
  std::vector<Vec2d> centres;
  std::vector<double> radii;
  RobotIndex robot_index;
  std::vector<std::pair<double, double>> clearances;  ///< check_clearance: (static, robot) [m]
  std::size_t next_event = 0;
  std::vector<const WorldEvent*> pending;
  /// run_seed(): the robot being sensed and controlled, one per worker
  std::vector<Observation> current = std::vector<Observation>(1);
  /// the controllers' scratch, one per worker (a step's contents never outlive it)
  std::vector<std::unique_ptr<Work>> work;
  /// with RunOptions::threads > 1: the seed's workers (sense and control, the radio)
  std::unique_ptr<Workers> workers;
  std::vector<Observation> observations;  ///< observe(): every robot's, this tick
  bool observed = false;                  ///< observations are this tick's, not yet stepped
  std::unique_ptr<Radio> radio;           ///< only when a robot listens (labels "neighbours")
  std::vector<RadioState> radio_states;   ///< what every robot broadcasts this tick
  std::vector<TrajectorySample> trajectory;
  double t = 0;
  long tick = 0;
  bool finished = false;
  bool paper_stop = false;
  std::atomic<bool> goal_delivered_now{false};  ///< set by workers

  Impl(const Scenario& s, std::uint64_t sd, const RunOptions& o)
      : laid_out(s.layout.family == LayoutSpec::Family::kNone
                     ? std::nullopt
                     : std::optional<Scenario>(scenario_for_seed(s, sd)))
      , scenario(laid_out ? *laid_out : s)
      , seed(sd)
      , options(o)
      , n(scenario.robots.size())
      , tc(scenario.control_period) {
    if (!(std::isfinite(tc) && tc > 0)) {
      throw std::invalid_argument("run_seed: control_period must be finite and > 0");
    }
    choose_substeps();
    // checked before the cast: a tick count beyond long is undefined behaviour, and it used to
    // come out negative (zero ticks, a negative time_s) for control_period = 1e-17
    const double ticks = ticks_per_seed(scenario.termination.t_max, tc);
    if (!(ticks >= 0 && ticks <= static_cast<double>(kMaxTicksPerSeed))) {
      throw std::invalid_argument("run_seed: ceil(t_max / control_period) must be 0.." +
                                  std::to_string(kMaxTicksPerSeed) + " ticks");
    }
    max_ticks = static_cast<long>(ticks);
    build_world();
    build_robots();
    build_groups();
    build_radio();
    check_tap();
    if (options.threads > 1) {
      workers = std::make_unique<Workers>(options.threads);
      world->set_scan_threads(options.threads);
      current.resize(static_cast<std::size_t>(options.threads));
    }
    work.resize(current.size());
    for (auto& w : work) {
      w = std::make_unique<Work>();
    }
    radii.resize(n);
    centres.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      radii[i] = world->robot_radius(static_cast<int>(i));
    }
    check_clearance(0.0);
  }

  /// The scenario's sub-steps, raised if needed so that no robot moves more than r/4 per
  /// sub-step (then no collision with a thin wall can be missed; clearance_test proves it).
  void choose_substeps() {
    substeps = std::max(scenario.substeps, 1);
    for (const auto& r : scenario.robots) {
      const double vmax = std::max(std::abs(r.params.v_max), std::abs(r.params.v_min));
      const double need = std::ceil(vmax * tc / (0.25 * r.params.radius) - 1e-9);
      if (std::isfinite(need) && need > substeps && need < 1e4) {
        substeps = static_cast<int>(need);
      }
    }
    h = tc / static_cast<double>(substeps);
  }

  /// Per-seed set-up: starts, clutter, world.
  void build_world() {
    starts = randomized_starts(scenario, seed);
    const std::vector<Obstacle> clutter = generate_clutter(scenario, starts, seed);
    Scenario placed = scenario;  // copy with this seed's starts (World reads spec.start)
    for (std::size_t i = 0; i < n; ++i) {
      placed.robots[i].start = starts[i];
    }
    world = std::make_unique<World>(placed, clutter);
    people = std::make_unique<People>(scenario, seed);
  }

  /// Index of the robot called `name` other than `self`, or -1.
  int index_of(const std::string& name, std::size_t self) const {
    for (std::size_t j = 0; j < n; ++j) {
      if (j != self && scenario.robots[j].name == name) {
        return static_cast<int>(j);
      }
    }
    return -1;
  }

  /// The floor trace of AGV i (see the top): its route, or start -> goal, or for a follower
  /// start -> its slot at the end of its leader's route (leaders come first in `routes`).
  std::vector<Vec2d> agv_route(std::size_t i, const std::vector<std::vector<Vec2d>>& routes) const {
    const RobotSpec& s = scenario.robots[i];
    if (s.route.size() >= 2) {
      return s.route;
    }
    if (s.has_goal) {
      return {starts[i].position(), s.goal};
    }
    const int l = index_of(s.leader, i);
    if (l < 0) {
      return {};  // nowhere to go: every step is a stop
    }
    // the leader's trace even when the leader itself is not an AGV (no cycles: this ends)
    const std::size_t li = static_cast<std::size_t>(l);
    const std::vector<Vec2d> lr = routes[li].size() >= 2 ? routes[li] : agv_route(li, routes);
    if (lr.size() < 2) {
      return {};
    }
    const Vec2d end = lr.back();
    const Vec2d last = end - lr[lr.size() - 2];
    const double heading = std::atan2(last.y(), last.x());
    return {starts[i].position(), end + s.slot_range * vpf::unit(heading + s.slot_bearing)};
  }

  /// Robots, their controllers and random streams.
  void build_robots() {
    bots.resize(n);
    std::vector<std::vector<Vec2d>> routes(n);  // AGV routes (leaders before their followers)
    for (std::size_t i = 0; i < n; ++i) {
      Bot& b = bots[i];
      b.spec = &scenario.robots[i];
      b.params = resolve_params(*b.spec, tc);
      b.goal = b.spec->goal;
      b.dock = starts[i].position();
      const std::uint64_t key = robot_key(b.spec->name.c_str());
      b.laser_rng = Rng(seed, key, Purpose::kLaser);
      b.leader_rng = Rng(seed, key, Purpose::kLeader);
      b.chain_rng = Rng(seed, key, Purpose::kChain);
      b.loc = Localiser(b.spec->localisation, tc, Rng(seed, key, Purpose::kLocalisation));
      b.drive = Drive(b.spec->actuators, tc);
      if (b.spec->controller == "agv") {
        routes[i] = agv_route(i, routes);
        b.route_end = routes[i].empty() ? starts[i].position() : routes[i].back();
        b.agv_ctl = std::make_unique<AgvCtl>(b.params);
        // an invalid route makes every step a stop (kInvalidParams): reported as data
        (void)b.agv_ctl->set_route(routes[i].data(), static_cast<int>(routes[i].size()));
      } else if (b.spec->role == RobotSpec::Role::kFollower) {
        b.leader = index_of(b.spec->leader, i);
        b.follow_ctl = std::make_unique<FollowCtl>(b.params);
      } else {
        b.goal_ctl = std::make_unique<GoalCtl>(b.params);
        if (b.params.memory) {
          b.memory = std::make_unique<GoalCtl::Map>();
          b.memory_work = std::make_unique<GoalCtl::MapWork>();
          b.goal_ctl->attach_memory(*b.memory, *b.memory_work);
        }
        if (b.spec->controller == "amr" && b.spec->has_goal) {
          if (!amr_maps) {
            // the plant's map is its floor: pedestrians are not on it
            amr_maps = std::make_unique<AmrMaps>(people->empty() ? world->geoms() : people->walls(),
                                                 scenario.world_min, scenario.world_max);
          }
          const double r = b.params.radius, stop = b.params.c_stop;
          b.amr = std::make_unique<AmrNavigator>(
              *amr_maps, std::vector<double>{r + stop + b.spec->amr.margin, r + stop, r},
              starts[i].position(), b.spec->goal, b.spec->amr);
        }
      }
      b.target = b.leader;
      b.stuck_anchor.reset(starts[i].position(), 0);
      b.still_anchor.reset(starts[i].position(), 0);
      b.park_anchor.reset(starts[i].position(), 0);
      b.believed = starts[i];
    }
    for (std::size_t i = 0; i < n; ++i) {
      // root leader of each group (bounded walk; a follower without a valid leader is its own)
      int k = static_cast<int>(i);
      for (std::size_t hop = 0; hop <= n; ++hop) {
        const int up = bots[static_cast<std::size_t>(k)].leader;
        if (up < 0) {
          break;
        }
        k = up;
      }
      bots[i].root = k;
    }
    // a leader's own column is not traffic to meet (GoalController::set_own_group); a group
    // beyond its capacity keeps none, and every robot ahead counts. One pass over the robots:
    // a crowd of thousands has no groups.
    std::vector<std::vector<std::int32_t>> own(n);
    for (std::size_t i = 0; i < n; ++i) {
      const auto root = static_cast<std::size_t>(bots[i].root);
      if (root != i) {
        own[root].push_back(static_cast<std::int32_t>(i));
      }
    }
    for (std::size_t j = 0; j < n; ++j) {
      if (bots[j].goal_ctl != nullptr && !own[j].empty()) {
        (void)bots[j].goal_ctl->set_own_group(own[j].data(), static_cast<int>(own[j].size()));
      }
    }
    for (auto& b : bots) {
      const bool no_task =
          b.agv_ctl == nullptr &&
          (b.spec->role == RobotSpec::Role::kFollower ? b.leader < 0 : !b.spec->has_goal);
      if (no_task) {
        b.done = true;
        b.outcome = "success";
        b.mode = vpf::Mode::kDelivered;
        b.status = vpf::Status::kDelivered;
      }
    }
  }

  /// One formation manager per leader with its direct followers, slots in scenario order.
  void build_groups() {
    managers.resize(n);
    for (std::size_t j = 0; j < n; ++j) {
      std::vector<int> ids;
      std::vector<vpf::FormationSlot<double>> slots;
      for (std::size_t i = 0; i < n; ++i) {
        if (bots[i].leader == static_cast<int>(j)) {
          ids.push_back(static_cast<int>(i));
          vpf::FormationSlot<double> sl;
          sl.range = scenario.robots[i].slot_range;
          sl.bearing = scenario.robots[i].slot_bearing;
          slots.push_back(sl);
        }
      }
      if (ids.empty() || ids.size() > static_cast<std::size_t>(kMaxGroup)) {
        continue;
      }
      auto m = std::make_unique<Manager>();
      if (m->configure(static_cast<int>(j), ids.data(), slots.data(),
                       static_cast<int>(ids.size())) != vpf::Status::kOk) {
        continue;
      }
      for (std::size_t k = 0; k < ids.size(); ++k) {
        Bot& f = bots[static_cast<std::size_t>(ids[k])];
        f.group = m.get();
        f.group_index = static_cast<int>(k);
      }
      managers[j] = std::move(m);
    }
  }

  /// The radio, when some robot classifies its scan from what it hears (issue #19).
  void build_radio() {
    std::vector<bool> listens(n);
    for (std::size_t i = 0; i < n; ++i) {
      // ORCA is told of its neighbours by radio whatever its scan labels are
      listens[i] = scenario.robots[i].sensor.labels == SensorSpec::Labels::kNeighbours ||
                   scenario.robots[i].params.method == vpf::Method::kOrca;
    }
    if (std::find(listens.begin(), listens.end(), true) != listens.end()) {
      radio = std::make_unique<Radio>(scenario, seed, listens);
      radio_states.resize(n);
    }
  }

  /// Broadcasts and receptions of this tick, before control: every robot sends what it
  /// believes, the pose its localisation gave in the last tick (one tick stale, stamped with
  /// that tick's time) and its last command. A robot that is done stands where it stopped and
  /// keeps sending that pose, now stamped and with zero velocity.
  void tick_radio() {
    if (!radio) {
      return;
    }
    for (std::size_t i = 0; i < n; ++i) {
      RadioState& s = radio_states[i];
      const Bot& b = bots[i];
      s.pose = world->robot_pose(static_cast<int>(i));
      s.sent_pose = b.believed;
      s.sent_stamp = b.done ? t : b.believed_time;
      s.v = b.done ? 0.0 : b.prev_cmd.v;
      s.omega = b.done ? 0.0 : b.prev_cmd.omega;
      s.radius = b.params.radius;
    }
    radio->tick(t, radio_states, workers.get());
  }

  /// A follower that is lost (stuck, collided) frees its slot: the others are re-assigned from
  /// the poses the group's robots believe they have (what they would tell each other by radio).
  void lose(Bot& b) {
    if (b.group == nullptr || !b.group->active(b.group_index)) {
      return;
    }
    std::vector<Vec2d> pos(static_cast<std::size_t>(b.group->follower_count()));
    for (const Bot& other : bots) {
      if (other.group == b.group) {
        pos[static_cast<std::size_t>(other.group_index)] = other.believed.position();
      }
    }
    b.group->mark_lost(b.group_index, bots[static_cast<std::size_t>(b.leader)].believed,
                       pos.data());
  }

  void finish_robot(Bot& b, const char* outcome, double time) {
    b.done = true;
    b.outcome = outcome;
    b.done_time = time;
    b.cmd = {};
  }

  /// Clearance of every robot in the current world; a contact ends the robot where it is.
  void check_clearance(double time) {
    for (std::size_t i = 0; i < n; ++i) {
      centres[i] = world->robot_pose(static_cast<int>(i)).position();
    }
    robot_index.build(centres, radii);
    // the exact distances (read-only queries: on the workers when there are some), then the
    // outcomes in robot order
    clearances.resize(n);
    const auto measure = [&](int /*worker*/, std::size_t i) {
      clearances[i] = {world->nearest_static(centres[i], radii[i]).clearance,
                       robot_index.nearest(static_cast<int>(i)).clearance};
    };
    for_each_index(workers.get(), n, measure);
    for (std::size_t i = 0; i < n; ++i) {
      Bot& b = bots[i];
      const double cs = clearances[i].first;
      const double cr = clearances[i].second;
      b.min_cs = std::min(b.min_cs, cs);
      b.min_cr = std::min(b.min_cr, cr);
      b.last_clearance = std::min(cs, cr);
      const bool contact = cs < 0 || cr < 0;
      if (contact && !b.in_contact) {
        ++b.collisions;
      }
      b.in_contact = contact;
      if (contact && !b.done) {
        finish_robot(b, "collision", time);
        b.mode = vpf::Mode::kStopped;
        lose(b);
      }
    }
  }

  /// World events due now (robots learn of them only through their sensors).
  void apply_events() {
    const auto& events = scenario.events;
    while (next_event < events.size() && events[next_event].time_s <= t + 1e-9) {
      pending.push_back(&events[next_event]);
      ++next_event;
    }
    for (auto it = pending.begin(); it != pending.end();) {
      const bool applied = apply_event(*world, **it, kAppearMargin);
      it = applied ? pending.erase(it) : it + 1;
    }
    world->sync();
  }

  /// The tapped robot exists and, when the tap drives it, is a goal seeker of the vpf family.
  void check_tap() const {
    if (options.controller_tap == nullptr) {
      return;
    }
    const int r = options.controller_tap_robot;
    if (r < 0 || static_cast<std::size_t>(r) >= n) {
      throw std::invalid_argument("run_seed: controller_tap_robot " + std::to_string(r) +
                                  " is not a robot of the scenario");
    }
    const Bot& b = bots[static_cast<std::size_t>(r)];
    if (b.agv_ctl || b.amr) {
      throw std::invalid_argument("run_seed: robot " + b.spec->name + ": controller " +
                                  b.spec->controller +
                                  " cannot be tapped (goal seekers and followers)");
    }
    if (b.params.method == vpf::Method::kOrca) {
      throw std::invalid_argument("run_seed: robot " + b.spec->name +
                                  ": controller orca cannot be tapped (the tap stream carries no "
                                  "neighbour table)");
    }
    if (options.controller_tap->replaces() && b.follow_ctl) {
      throw std::invalid_argument("run_seed: robot " + b.spec->name +
                                  " is a follower: only a goal seeker's commands can come from "
                                  "a controller tap");
    }
  }

  void control_goal_seeker(Bot& b, const Pose2d& pose, const Scan& scan,
                           const vpf::Neighbours<double>& neighbours, Work& ws) {
    vpf::Status st = vpf::Status::kOk;
    if (b.agv_ctl) {
      st = b.agv_ctl->step(pose, scan, tc, b.cmd);
      b.mode = b.agv_ctl->info().mode;
    } else {
      const Vec2d goal = b.amr ? b.amr->waypoint(pose, t, scan) : b.goal;
      st = b.goal_ctl->step(pose, goal, scan, neighbours, tc, b.cmd, ws);
      const auto& info = b.goal_ctl->info();
      if (info.mode == vpf::Mode::kCirculate && b.mode != vpf::Mode::kCirculate) {
        ++b.circ_episodes;
      }
      b.circ_episodes = std::max(b.circ_episodes, info.circulation_episodes);
      b.mode = info.mode;
    }
    settle_goal_seeker(b, st, b.goal_ctl && b.goal_ctl->info().circulation_failed);
  }

  /// A goal seeker's outcome from its step: delivered, or failed by an escape's timeout. In a
  /// continuous mission an arrival is not an end: the robot turns to its next leg.
  void settle_goal_seeker(Bot& b, vpf::Status st, bool circulation_failed) {
    b.status = st;
    if (st == vpf::Status::kDelivered &&
        scenario.termination.mode == Termination::Mode::kContinuous && b.goal_ctl) {
      next_leg(b);
    } else if (st == vpf::Status::kDelivered) {
      finish_robot(b, "success", t);
      goal_delivered_now = true;
    } else if (circulation_failed) {
      // an escape ended by T_circ is a failure of its own (method.md §5.3): the robot stops
      finish_robot(b, "circulation_failed", t);
      lose(b);
    }
  }

  /// Continuous mission: an arrival at the goal delivers a pallet and sends the robot back to
  /// its dock; an arrival at the dock loads the next pallet for the same goal. The controller
  /// starts the leg afresh (its trap history and escape belong to the leg's goal).
  static void next_leg(Bot& b) {
    if (!b.homeward) {
      ++b.deliveries;
    }
    b.homeward = !b.homeward;
    b.goal = b.homeward ? b.dock : b.spec->goal;
    b.goal_ctl->reset();
  }

  bool sees(int from, int to, const LeaderSensorSpec& ls) const {
    const Vec2d d = world->robot_pose(to).position() - world->robot_pose(from).position();
    return d.norm() <= ls.max_range && (!ls.line_of_sight || line_of_sight(*world, from, to));
  }

  /// Robot j as follower i at `pose` knows it for the chain rule (see the top): with oracle
  /// labels the true position and line of sight; otherwise what its leader sensor measures of
  /// j (range and bearing with their noise, occlusion, range limit), from its own stream.
  vpf::ChainCandidate<double> chain_candidate(Bot& b, int i, int j, const Pose2d& pose) {
    vpf::ChainCandidate<double> c;
    c.id = j;
    if (b.spec->sensor.labels == SensorSpec::Labels::kOracle) {
      c.position = world->robot_pose(j).position();
      c.visible = sees(i, j, b.spec->leader_sensor);
      return c;
    }
    LeaderSensorSpec measured = b.spec->leader_sensor;
    if (measured.estimator == LeaderSensorSpec::Estimator::kOracle) {
      measured.estimator = LeaderSensorSpec::Estimator::kRangeBearing;
    }
    const vpf::LeaderObservation<double> z =
        observe_leader(*world, i, j, measured, &b.chain_rng, 0.0, 0.0);
    c.visible = z.visible;
    c.position = pose.position() + z.range * vpf::unit(pose.theta + z.bearing);
    return c;
  }

  /// Where a follower that never saw its leader takes it to be: with oracle labels the truth;
  /// otherwise the leader's radio broadcasts (neighbour table), else its start in the scenario
  /// (the group's layout, known before the run).
  Vec2d unseen_leader_at(const Bot& b) const {
    if (b.spec->sensor.labels == SensorSpec::Labels::kOracle) {
      return world->robot_pose(b.leader).position();
    }
    Pose2d heard;
    const std::size_t self = static_cast<std::size_t>(&b - bots.data());
    if (radio && radio->table(self).predicted(b.leader, t, heard)) {
      return heard.position();
    }
    return scenario.robots[static_cast<std::size_t>(b.leader)].start.position();
  }

  /// Robot j follows robot i, directly or down the formation's tree (the scenario's layout,
  /// known before the run). A follower never chains onto one behind it: two followers that
  /// had each lost their own leader took each other for the robot in front and circled each
  /// other for good (rooms_formation seed 1004), each with its own stale leader estimate.
  bool behind(int j, int i) const {
    int k = j;
    for (std::size_t hop = 0; hop <= n && k >= 0; ++hop) {
      k = bots[static_cast<std::size_t>(k)].leader;
      if (k == i) {
        return true;
      }
    }
    return false;
  }

  /// Formation manager for follower i: its own leader, or the chain target (see the top).
  void choose_target(Bot& b, int i, const Pose2d& pose, bool leader_seen) {
    int target = b.target;
    if (b.block_hold_ticks > 0) {
      --b.block_hold_ticks;
    }
    const bool blocked = b.blocked_ticks >= kBlockTicks;
    if (b.target == b.leader && (b.occluded_ticks >= kRetargetTicks || blocked)) {
      std::vector<vpf::ChainCandidate<double>> cands;
      for (std::size_t j = 0; j < n; ++j) {
        const int jj = static_cast<int>(j);
        if (jj == i || bots[j].root != b.root || jj == b.leader || behind(jj, i)) {
          continue;
        }
        cands.push_back(chain_candidate(b, i, jj, pose));
      }
      const auto& est = b.follow_ctl->leader_estimate();
      const Vec2d leader_at = est.valid ? Vec2d(est.position) : unseen_leader_at(b);
      const int pick = vpf::chain_target(pose.position(), leader_at, cands.data(),
                                         static_cast<int>(cands.size()));
      if (pick >= 0) {
        target = cands[static_cast<std::size_t>(pick)].id;
        if (blocked) {
          b.block_hold_ticks = kBlockHoldTicks;
        }
      }
      b.blocked_ticks = 0;
    } else if (b.target != b.leader && leader_seen && b.visible_ticks >= kRetargetTicks &&
               b.block_hold_ticks == 0) {
      target = b.leader;
    }
    // no reset on a change of target: the follower keeps one estimate per robot it tracks,
    // so what it knew of its own leader survives following the robot in front
    b.target = target;
  }

  /// What follower i measures of the robot it follows this tick (its own leader or the chain
  /// target, chosen here), into o.leader and o.target.
  void sense_follower(Bot& b, int i, Observation& o) {
    const auto& ls = b.spec->leader_sensor;
    const bool leader_seen =
        ls.estimator == LeaderSensorSpec::Estimator::kOracle || sees(i, b.leader, ls);
    if (leader_seen) {
      b.occluded_ticks = 0;
      ++b.visible_ticks;
    } else {
      b.visible_ticks = 0;
      ++b.occluded_ticks;
    }
    choose_target(b, i, o.pose, leader_seen);
    const Bot& tb = bots[static_cast<std::size_t>(b.target)];
    vpf::LeaderObservation<double> z =
        observe_leader(*world, i, b.target, ls, &b.leader_rng, tb.prev_cmd.v, tb.prev_cmd.omega);
    // while waiting to re-target, the own leader is reported occluded
    if (b.target == b.leader && !leader_seen) {
      z.visible = false;
    }
    z.robot_id = b.target;
    o.leader = z;
    o.target = b.target;
  }

  void control_follower(Bot& b, const Observation& o, Work& ws) {
    const vpf::FormationSlot<double> slot =
        b.target == b.leader ? own_slot(b) : vpf::column_slot<double>();
    b.status = b.follow_ctl->step(o.pose, o.leader, slot, o.scan, neighbours_of(o), tc, b.cmd, ws);
    b.mode = b.follow_ctl->info().mode;
    // held still (safety layer, a jam at a passage) while away from its slot
    const bool still_away = std::abs(b.cmd.v) < kBlockSpeed &&
                            std::abs(b.follow_ctl->info().formation_error_l) > kBlockError;
    b.blocked_ticks = still_away ? b.blocked_ticks + 1 : 0;
  }

  /// Sensing of robot i (not done) this tick: its localised pose, its labelled scan and, for a
  /// follower, the leader measurement. Only robot i's own state and streams change, and the
  /// world does not, so robots can be sensed one by one between controls (run_seed) or all
  /// before any control (observe()) with the same numbers.
  void sense_robot(std::size_t i, Observation& o, int worker) {
    Bot& b = bots[i];
    const int ii = static_cast<int>(i);
    // the controller knows its pose from localisation; the laser is cast from the true one
    const Pose2d map_pose = b.loc.update(world->robot_pose(ii));
    b.believed = map_pose;
    b.believed_time = t;
    scan_robot(*world, ii, b.spec->sensor, &b.laser_rng, o.scan, worker);
    // the rays' unit vectors from the worker's scratch: the controller's step asks for the
    // same ones next, so they cost a comparison a ray (RayDirections)
    const Vec2d* directions =
        radio ? work[static_cast<std::size_t>(worker)]->directions.of(o.scan) : nullptr;
    label_scan(b.spec->sensor, radio ? &radio->table(i) : nullptr, map_pose, t, o.scan, directions);
    // a follower's task is relative to its leader: it runs in the odometry frame, which does
    // not jump at a fix (Localiser); a goal is a place on the map
    o.pose = b.follow_ctl ? b.loc.odometry() : map_pose;
    if (b.follow_ctl) {
      sense_follower(b, ii, o);
    }
    sense_neighbours(i, map_pose, o);
  }

  /// An ORCA robot's neighbours: what its table predicts for now, moved from the map frame
  /// (the radio sends localised poses) into the frame of o.pose (a follower's odometry frame).
  void sense_neighbours(std::size_t i, const Pose2d& map_pose, Observation& o) {
    o.neighbours.clear();
    if (!radio || bots[i].params.method != vpf::Method::kOrca) {
      return;
    }
    o.neighbours.resize(kNeighbourCapacity);
    const int count = radio->table(i).states(t, o.neighbours.data(), kNeighbourCapacity);
    o.neighbours.resize(static_cast<std::size_t>(count));
    const double turn = vpf::wrap(o.pose.theta - map_pose.theta);
    for (vpf::NeighbourState<double>& s : o.neighbours) {
      s.position = o.pose.position() + vpf::rotate(Vec2d(s.position - map_pose.position()), turn);
      s.velocity = vpf::rotate(s.velocity, turn);
    }
  }

  static vpf::Neighbours<double> neighbours_of(const Observation& o) {
    return {o.neighbours.data(), static_cast<int>(o.neighbours.size())};
  }

  /// Control of robot i (not done) from what it sensed: its own controller, or `external` (a
  /// command from outside, e.g. Python; see control_external).
  void control_robot(std::size_t i, const Observation& o, const vpf::Command<double>* external,
                     Work& ws) {
    Bot& b = bots[i];
    if (external != nullptr) {
      control_external(b, o, *external);
    } else if (options.controller_tap != nullptr &&
               static_cast<std::size_t>(options.controller_tap_robot) == i) {
      control_tapped(b, o, ws);
    } else if (b.follow_ctl) {
      control_follower(b, o, ws);
    } else {
      control_goal_seeker(b, o.pose, o.scan, neighbours_of(o), ws);
    }
    if (!vpf::is_usable(b.status) || !std::isfinite(b.cmd.v) || !std::isfinite(b.cmd.omega)) {
      b.cmd = {};
    }
    count_wait(b);
  }

  /// The tapped robot (RunOptions::controller_tap, issue #24): its controller's inputs and
  /// outputs go to the tap, which may supply the command instead (a goal seeker only).
  void control_tapped(Bot& b, const Observation& o, Work& ws) {
    ControllerTap& tap = *options.controller_tap;
    ControllerInput in;
    in.tick = tick;
    in.time_s = t;
    in.dt_s = tc;
    in.follower = b.follow_ctl != nullptr;
    in.params = &b.params;
    in.pose = o.pose;
    in.scan = &o.scan;
    if (in.follower) {
      in.leader = o.leader;
      in.slot = b.target == b.leader ? own_slot(b) : vpf::column_slot<double>();
    } else {
      in.goal = b.goal;
    }
    ControllerOutput out;
    if (tap.replaces()) {
      tap.replace(in, out);
      b.cmd = out.cmd;
      if (out.mode == vpf::Mode::kCirculate && b.mode != vpf::Mode::kCirculate) {
        ++b.circ_episodes;
      }
      b.circ_episodes = std::max(b.circ_episodes, out.circulation_episodes);
      b.mode = out.mode;
      settle_goal_seeker(b, out.status, out.circulation_failed);
    } else {
      if (in.follower) {
        control_follower(b, o, ws);
      } else {
        control_goal_seeker(b, o.pose, o.scan, neighbours_of(o), ws);
      }
      const vpf::StepInfo<double>& info = in.follower ? b.follow_ctl->info() : b.goal_ctl->info();
      out.cmd = b.cmd;
      out.status = b.status;
      out.mode = b.mode;
      out.circulation_failed = info.circulation_failed;
      out.circulation_episodes = info.circulation_episodes;
    }
    tap.record(in, out);
  }

  /// An external command: clamped to the robot's limits (the sub-steps are chosen for them);
  /// a goal seeker (or AGV) is delivered by its controller's own rule, |goal - pose| < eps_goal
  /// with its localised pose (an AGV's goal is the end of its route). Its mode is `free`.
  void control_external(Bot& b, const Observation& o, const vpf::Command<double>& c) {
    if (b.goal_ctl || b.agv_ctl) {
      const Vec2d goal = b.agv_ctl ? b.route_end : b.goal;
      if ((goal - o.pose.position()).norm() < b.params.eps_goal) {
        b.mode = vpf::Mode::kDelivered;
        b.cmd = {};
        settle_goal_seeker(b, vpf::Status::kDelivered, false);
        return;
      }
    }
    b.status = vpf::Status::kOk;
    b.mode = vpf::Mode::kFree;
    b.cmd.v = std::clamp(c.v, b.params.v_min, b.params.v_max);
    b.cmd.omega = std::clamp(c.omega, -b.params.omega_max, b.params.omega_max);
  }

  /// Events and radio of the tick that starts now; false (and finished) at t_max.
  bool start_tick() {
    if (finished) {
      return false;
    }
    if (tick >= max_ticks) {
      t = static_cast<double>(max_ticks) * tc;
      finished = true;
      return false;
    }
    t = static_cast<double>(tick) * tc;
    apply_events();
    people->walk(*world, t, tc);
    goal_delivered_now = false;
    tick_radio();
    for (auto& b : bots) {
      b.cmd = {};
    }
    return true;
  }

  /// Waiting time and the longest stop of a robot that is not done after its control step.
  void count_wait(Bot& b) const {
    if (b.done || std::abs(b.cmd.v) >= kWaitSpeed) {
      b.stop_ticks = 0;
      return;
    }
    ++b.wait_ticks;
    ++b.stop_ticks;
    b.longest_stop = std::max(b.longest_stop, b.stop_ticks);
  }

  /// Follower termination (§4.5) and formation metrics, from the true geometry.
  void follower_bookkeeping() {
    const Termination& term = scenario.termination;
    for (std::size_t i = 0; i < n; ++i) {
      Bot& b = bots[i];
      if (b.leader < 0) {
        continue;
      }
      const Pose2d pf = world->robot_pose(static_cast<int>(i));
      const Pose2d pl = world->robot_pose(b.leader);
      double slot_dist = 0;
      const vpf::FormationSlot<double> os = own_slot(b);
      formation_error(pf, pl, b.params.offset_d, os.range, os.bearing, b.err_l, b.err_psi,
                      slot_dist);
      if (b.done) {
        continue;
      }
      b.sum_l2 += b.err_l * b.err_l;
      b.sum_psi2 += b.err_psi * b.err_psi;
      b.max_l = std::max(b.max_l, std::abs(b.err_l));
      b.max_psi = std::max(b.max_psi, std::abs(b.err_psi));
      ++b.form_samples;
      const Bot& lb = bots[static_cast<std::size_t>(b.leader)];
      const bool leader_ok = lb.done && lb.outcome == "success";
      const double parked = b.park_anchor.still_for(pf.position(), t, kParkDistance);
      const bool in_formation = std::abs(b.err_l) < kFormL && std::abs(b.err_psi) < kFormPsi &&
                                std::abs(b.cmd.v) < kFormV;
      if (leader_ok && (in_formation || (parked >= term.park_time && slot_dist < kSlotTolerance))) {
        finish_robot(b, "success", t);
        b.mode = vpf::Mode::kDelivered;
      }
    }
  }

  /// Trajectory: the state at the start of the tick with the command computed from it; only
  /// every record_every_ticks-th tick and the `last` one (the final state; tick 0 is a multiple).
  void record(bool last) {
    if (!options.record_trajectory && !options.on_sample) {
      return;
    }
    if (!last && tick % std::max(1LL, options.record_every_ticks) != 0) {
      return;
    }
    for (std::size_t i = 0; i < n; ++i) {
      const Bot& b = bots[i];
      const Pose2d p = world->robot_pose(static_cast<int>(i));
      TrajectorySample s;
      s.time_s = t;
      s.robot = static_cast<int>(i);
      s.x_m = p.x;
      s.y_m = p.y;
      s.theta_rad = p.theta;
      s.v_mps = b.cmd.v;
      s.omega_radps = b.cmd.omega;
      s.mode = b.done && b.outcome != "success" ? std::string("done") : vpf::to_string(b.mode);
      s.status = vpf::to_string(b.status);
      s.clearance_m = b.last_clearance;
      s.formation_error_m = b.leader >= 0 ? b.err_l : 0.0;
      s.formation_error_rad = b.leader >= 0 ? b.err_psi : 0.0;
      s.target = b.leader >= 0 ? b.target : -1;
      s.seed = seed;
      s.name = b.spec->name;
      s.tick = tick;
      if (options.on_sample) {
        options.on_sample(s);
      } else {
        trajectory.push_back(std::move(s));
      }
    }
  }

  /// Integrates all robots for T_c in sub-steps, clearance after every sub-step.
  void integrate() {
    for (auto& b : bots) {
      b.applied = b.done ? vpf::Command<double>{} : b.drive.step(b.cmd);
    }
    for (int s = 0; s < substeps; ++s) {
      for (std::size_t i = 0; i < n; ++i) {
        Bot& b = bots[i];
        if (b.done) {
          continue;
        }
        const int ii = static_cast<int>(i);
        const Pose2d p0 = world->robot_pose(ii);
        const Pose2d p1 = vpf::integrate_unicycle(p0, b.applied, h);
        if (world->set_robot_pose(ii, p1)) {
          b.path += (p1.position() - p0.position()).norm();
        }
      }
      check_clearance(t + static_cast<double>(s + 1) * h);
    }
    for (auto& b : bots) {
      b.prev_cmd = b.applied;  // what its odometry measured: the velocity others are told
    }
  }

  /// Stuck: still, not done, not circulating, for stuck_time.
  void check_stuck() {
    const Termination& term = scenario.termination;
    const double t_end = t + tc;
    for (std::size_t i = 0; i < n; ++i) {
      Bot& b = bots[i];
      if (b.done) {
        continue;
      }
      const Vec2d p = world->robot_pose(static_cast<int>(i)).position();
      b.longest_still =
          std::max(b.longest_still, b.still_anchor.still_for(p, t_end, term.stuck_distance));
      if (b.mode == vpf::Mode::kCirculate || (b.agv_ctl && b.mode == vpf::Mode::kWaiting)) {
        b.stuck_anchor.reset(p, t_end);
        continue;
      }
      if (b.stuck_anchor.still_for(p, t_end, term.stuck_distance) >= term.stuck_time) {
        finish_robot(b, "stuck", t_end);
        lose(b);
      }
    }
  }

  /// fn(worker, i) for every robot i: in turn, or on the seed's workers. Sensing and control of
  /// robot i read the world (which does not change until integrate()) and the others' state
  /// of the last tick, and write only robot i's own state and streams, so the order does not
  /// matter. The exceptions are shared flags (goal_delivered_now, atomic) and lose(), which
  /// only followers reach and only outside this phase (a goal seeker has no group).
  void for_each_robot(const std::function<void(int, std::size_t)>& fn) {
    if (workers) {
      world->prepare_scans();  // the workers' scanners see this tick's robots
    }
    for_each_index(workers.get(), n, fn);
  }

  /// One tick of run_seed(): each robot senses and is controlled in turn over one scan.
  bool step() {
    if (!start_tick()) {
      return false;
    }
    for_each_robot([&](int w, std::size_t i) {
      if (!bots[i].done) {
        Observation& o = current[static_cast<std::size_t>(w)];
        sense_robot(i, o, w);
        control_robot(i, o, nullptr, *work[static_cast<std::size_t>(w)]);
      }
    });
    return end_tick();
  }

  /// Senses every robot for this tick, once (Simulation::observe()); false once finished.
  bool observe() {
    if (observed) {
      return true;
    }
    if (!start_tick()) {
      return false;
    }
    observations.resize(n);
    for_each_robot([&](int w, std::size_t i) {
      Observation& o = observations[i];
      o.robot = static_cast<int>(i);
      o.done = bots[i].done;
      o.target = bots[i].target;
      o.leader = {};
      if (!o.done) {
        sense_robot(i, o, w);
      }
    });
    observed = true;
    return true;
  }

  /// The tick observe() sensed, with external commands where given (Simulation::step).
  bool step_with(const std::vector<std::optional<vpf::Command<double>>>& external) {
    if (external.size() != n) {
      throw std::invalid_argument("Simulation::step: " + std::to_string(external.size()) +
                                  " commands for " + std::to_string(n) + " robots");
    }
    if (!observe()) {
      return false;
    }
    observed = false;
    for_each_robot([&](int w, std::size_t i) {
      if (!bots[i].done) {
        control_robot(i, observations[i], external[i] ? &*external[i] : nullptr,
                      *work[static_cast<std::size_t>(w)]);
      }
    });
    return end_tick();
  }

  /// Bookkeeping, recording, integration and the stuck rule after every robot's control.
  bool end_tick() {
    follower_bookkeeping();
    // whether this tick is the run's last is known before it is recorded: the paper's stop,
    // every robot done, or t_max reached at the next start_tick()
    const bool paper_end =
        scenario.termination.mode == Termination::Mode::kPaper && goal_delivered_now;
    const bool all_done = std::all_of(bots.begin(), bots.end(), [](const Bot& b) {
      return b.done;
    });
    record(paper_end || all_done || tick + 1 >= max_ticks);
    // paper termination: stop everything when the first goal-seeking robot is delivered
    if (paper_end) {
      paper_stop = true;
      finished = true;
      return false;
    }
    if (all_done) {
      finished = true;
      return false;
    }
    integrate();
    check_stuck();
    ++tick;
    return true;
  }

  RobotResult robot_result(std::size_t i) const {
    const Bot& b = bots[i];
    RobotResult r;
    r.robot = static_cast<int>(i);
    r.name = b.spec->name;
    r.role = to_string(b.spec->role);
    r.outcome = b.outcome;
    r.time_s = b.done_time;
    const bool continuous = scenario.termination.mode == Termination::Mode::kContinuous;
    if (!b.done) {
      r.time_s = t;
      // a loop's robot still working at the end succeeded if it delivered at all
      r.outcome = continuous && b.deliveries > 0 ? "success" : "timeout";
      if (paper_stop && b.leader >= 0) {
        // paper mode: a follower within 0.5 m of its slot when the run stops succeeded
        double el = 0, ep = 0, sd = 0;
        const vpf::FormationSlot<double> os = own_slot(b);
        formation_error(world->robot_pose(static_cast<int>(i)), world->robot_pose(b.leader),
                        b.params.offset_d, os.range, os.bearing, el, ep, sd);
        if (sd < kSlotTolerance) {
          r.outcome = "success";
        }
      }
    }
    r.path_length_m = b.path;
    r.min_clearance_static_m = b.min_cs;
    r.min_clearance_robot_m = b.min_cr;
    r.collisions = b.collisions;
    if (b.form_samples > 0) {
      const double k = static_cast<double>(b.form_samples);
      r.formation_rms_l_m = std::sqrt(b.sum_l2 / k);
      r.formation_rms_psi_rad = std::sqrt(b.sum_psi2 / k);
      r.formation_max_l_m = b.max_l;
      r.formation_max_psi_rad = b.max_psi;
    }
    r.circulation_episodes = b.circ_episodes;
    r.longest_still_s = b.longest_still;
    r.waiting_time_s = static_cast<double>(b.wait_ticks) * tc;
    // a stop as long as the stuck rule's, or still stopped when the run ended without it
    r.blocked =
        static_cast<double>(b.longest_stop) * tc >= scenario.termination.stuck_time - 1e-9 ||
        (!b.done && b.stop_ticks > 0);
    const bool has_task = b.spec->has_goal || b.leader >= 0 || b.agv_ctl != nullptr;
    r.pallets_delivered = !b.spec->carries_pallet              ? 0
                          : continuous                         ? b.deliveries
                          : r.outcome == "success" && has_task ? 1
                                                               : 0;
    return r;
  }

  SeedResult result(bool take_trajectory) {
    SeedResult out;
    out.seed = seed;
    out.time_s = t;
    out.min_clearance_m = kInf;
    bool all_success = true;  // vacuously true without robots
    for (std::size_t i = 0; i < n; ++i) {
      RobotResult r = robot_result(i);
      all_success = all_success && r.outcome == "success";
      out.collisions += r.collisions;
      out.min_clearance_m =
          std::min({out.min_clearance_m, r.min_clearance_static_m, r.min_clearance_robot_m});
      out.path_length_m += r.path_length_m;
      out.pallets_delivered += r.pallets_delivered;
      out.waiting_time_s += r.waiting_time_s;
      out.robots_blocked += r.blocked ? 1 : 0;
      out.robots.push_back(std::move(r));
    }
    out.outcome = "success";
    if (!all_success) {
      // the run's outcome names the worst failure class among the robots
      out.outcome = "failure";
      for (const char* o : {"timeout", "stuck", "circulation_failed", "collision"}) {
        for (const auto& r : out.robots) {
          if (r.outcome == o) {
            out.outcome = o;
          }
        }
      }
    }
    if (take_trajectory) {
      out.trajectory = std::move(trajectory);
      trajectory.clear();
    } else {
      out.trajectory = trajectory;
    }
    return out;
  }
};

Simulation::Simulation(const Scenario& scenario, std::uint64_t seed, const RunOptions& options)
    : impl_(std::make_unique<Impl>(scenario, seed, options)) {}

Simulation::~Simulation() = default;

bool Simulation::step() {
  return impl_->step();
}

const std::vector<Observation>& Simulation::observe() {
  if (!impl_->observe()) {
    impl_->observations.clear();
  }
  return impl_->observations;
}

bool Simulation::step(const std::vector<std::optional<vpf::Command<double>>>& commands) {
  return impl_->step_with(commands);
}

std::vector<std::string> Simulation::outcomes() const {
  std::vector<std::string> out;
  out.reserve(impl_->n);
  for (std::size_t i = 0; i < impl_->n; ++i) {
    const Bot& b = impl_->bots[i];
    out.push_back(impl_->finished ? impl_->robot_result(i).outcome
                  : b.done        ? b.outcome
                                  : std::string("running"));
  }
  return out;
}

std::size_t Simulation::robot_count() const {
  return impl_->n;
}

vpf::Params<double> Simulation::params(std::size_t robot) const {
  return impl_->bots.at(robot).params;
}

bool Simulation::finished() const {
  return impl_->finished;
}

double Simulation::time() const {
  return impl_->t;
}

const World& Simulation::world() const {
  return *impl_->world;
}

SeedResult Simulation::result() const {
  return impl_->result(false);
}

SeedResult Simulation::take_result() {
  return impl_->result(true);
}

std::uint64_t estimate_seed_memory_bytes(const Scenario& scenario) {
  // Measured (issues #16, #21; 1,000 to 4,000 robots on a sparse floor, BM_SeedMemory): peak
  // RSS grows by 31 kB per robot (235 kB while every controller kept its step's scratch), and
  // the address space a worker needs (ulimit -v) is 20-30 MB more. The controllers' state is
  // most of the per-robot figure; the rest (Box2D body and fixture, FCL object, indices, the
  // robot's metrics) is kPerRobotRest. The estimate follows the controllers' sizes.
  constexpr std::uint64_t kBase = 48ULL << 20;         // process, libraries, empty world
  constexpr std::uint64_t kPerRobotRest = 4ULL << 10;  // Box2D, FCL, scans, metrics
  constexpr std::uint64_t kPerShape = 2ULL << 10;      // an obstacle or station in both engines
  constexpr std::uint64_t kPerBroadcast = 128;         // a radio message on the air (issue #19)
  std::uint64_t bytes = kBase + sizeof(Work);          // a worker's scratch (one per --threads)
  // with a listener, the radio: a table per robot and every robot's broadcasts on the air
  // (one per tick each, for the latency)
  const bool radio = std::any_of(scenario.robots.begin(), scenario.robots.end(), [](const auto& r) {
    return r.sensor.labels == SensorSpec::Labels::kNeighbours;
  });
  const double on_air = std::ceil(scenario.comms.latency_s / scenario.control_period) + 1;
  // a family that copies its template robot holds up to robots[1] of it, and a hall a station
  // for every 6.4 of them (layout.cpp)
  const LayoutSpec::Family family = scenario.layout.family;
  const bool copies =
      family == LayoutSpec::Family::kCorridorTraffic || family == LayoutSpec::Family::kHall;
  const std::uint64_t copies_of_each =
      copies ? static_cast<std::uint64_t>(std::max(1, scenario.layout.robots[1])) : 1;
  if (family == LayoutSpec::Family::kHall) {
    bytes += kPerShape * (copies_of_each / 6 + 2);
  }
  for (const RobotSpec& r : scenario.robots) {
    const std::uint64_t before = bytes;
    bytes += sizeof(Bot) + kPerRobotRest;
    if (radio && on_air < 1e7) {
      bytes += sizeof(NeighbourTableD) + sizeof(RadioState) +
               static_cast<std::uint64_t>(on_air) * kPerBroadcast;
    }
    bytes += r.controller == "agv"                  ? sizeof(AgvCtl)
             : r.role == RobotSpec::Role::kFollower ? sizeof(FollowCtl)
                                                    : sizeof(GoalCtl);
    if (r.controller == "vpf-memory" && r.role != RobotSpec::Role::kFollower) {
      bytes += sizeof(GoalCtl::Map) + sizeof(GoalCtl::MapWork);
    }
    bytes += (bytes - before) * (copies_of_each - 1);
  }
  bytes += kPerShape * (scenario.obstacles.size() + scenario.stations.size());
  // controller "amr": up to three maps of a byte per cell, and a copy while it replans
  if (std::any_of(scenario.robots.begin(), scenario.robots.end(), [](const auto& r) {
        return r.controller == "amr";
      })) {
    bytes += static_cast<std::uint64_t>(
        4 * route_grid_cells(scenario.world_min, scenario.world_max, kAmrCell));
  }
  return bytes;
}

SeedResult run_seed(const Scenario& scenario, std::uint64_t seed, const RunOptions& options) {
  Simulation sim(scenario, seed, options);
  while (sim.step()) {
  }
  return sim.take_result();
}

}  // namespace vpf::sim
