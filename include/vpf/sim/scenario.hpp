// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// A validated scenario: everything needed to build a world and run seeds. Produced only by
/// load_scenario() (src/scenario/), which guarantees every invariant stated here; the
/// runner may rely on them without re-checking. Units: SI and radians, world frame.

#include <array>
#include <cmath>
#include <cstdint>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include <vpf/params.hpp>
#include <vpf/sim/run.hpp>
#include <vpf/types.hpp>

namespace vpf::sim {

using Vec2d = vpf::Vec2<double>;
using Pose2d = vpf::Pose2<double>;

/// Most rays a laser of a scenario may have (the loader rejects more).
inline constexpr int kMaxRays = 1024;

/// Longest trap-detection history of a scenario's robots, in control periods: trap_window /
/// control_period may not exceed it (the loader rejects more). 25.6 s at T_c = 0.1 s, 12.8 s
/// at 0.05 s; the controllers keep a ring of this many ticks (2 kB each, issue #21).
inline constexpr int kMaxTrapHistory = 256;

/// Most control ticks one seed may take, ticks_per_seed(t_max, control_period) (the loader
/// rejects more): 10^7 ticks are 11.6 simulated days at T_c = 0.1 s, and keep every tick
/// counter, and t = tick * T_c, exact.
inline constexpr std::int64_t kMaxTicksPerSeed = 10'000'000;

/// Most seeds a scenario's default range `seeds` may hold (the loader rejects more); the same
/// limit as vpfsim's --seeds (apps/vpfsim/seeds.hpp kMaxSeeds).
inline constexpr std::uint64_t kMaxSeedsPerRun = 10'000'000;

/// Control ticks of one seed: ceil(t_max / control_period), less 1e-9 so that 10 s at 0.1 s is
/// 100 ticks, not 101. A double, because for a hostile period it may not fit any integer.
inline double ticks_per_seed(double t_max, double control_period) {
  return std::ceil(t_max / control_period - 1e-9);
}

/// A static or scripted shape. Invariants: those of src/world/shape_rules.hpp, which the world
/// builder checks too: finite numbers; box half sizes, circle radius and segment length > 1 mm;
/// polygon convex, counter-clockwise, 3..8 vertices, no repeated or collinear vertex, and one
/// Box2D builds as given (no weld, no dropped vertex, area above b2_epsilon).
struct Shape {
  enum class Kind : std::uint8_t { kBox, kCircle, kPolygon, kSegment };
  Kind kind = Kind::kBox;
  Vec2d center{0, 0};         ///< box / circle centre [m]
  Vec2d half_extents{0, 0};   ///< box half sizes [m]
  double angle = 0;           ///< box rotation [rad]
  double radius = 0;          ///< circle radius [m]
  std::vector<Vec2d> points;  ///< polygon vertices (CCW) or the two segment end points [m]
};

/// A named static obstacle (a station, a pillar, a wall piece).
struct Obstacle {
  std::string name;
  Shape shape;
};

/// A pedestrian of the `people` family (issue #20): a disc walking at a constant speed with
/// random turns (LayoutSpec::turn_time, turn_deg). The world holds it as the circle obstacle
/// `name`, moved every control tick, so a robot senses it with its laser like anything else
/// and a contact is a collision. It never steps within 0.1 m of a robot, another pedestrian or
/// a wall: blocked, it stands and turns to a new random heading.
struct Pedestrian {
  std::string name;      ///< its obstacle's name (layout_person_N)
  Vec2d start{0, 0};     ///< [m]
  double heading = 0;    ///< at the start [rad]
  double speed = 1.0;    ///< [m/s]
  double radius = 0.25;  ///< [m]
};

/// An assembly station: an obstacle with delivery points next to it.
struct Station {
  std::string name;
  Shape shape;
  std::vector<Vec2d> delivery_points;  ///< goals of the robots delivering here [m]
};

/// Range sensor of a robot (method.md §1). Laser: `rays` rays evenly over `fov` centred on
/// the mount heading (for a 360-degree fov the first ray is at -pi + pi/rays). Sonar: the
/// Pioneer front ring, each beam the minimum of `sub_rays` rays inside its cone.
struct SensorSpec {
  enum class Kind : std::uint8_t { kLaser, kSonar };
  Kind kind = Kind::kLaser;
  int rays = 360;                      ///< laser rays, 1..kMaxRays
  double fov = 2 * 3.141592653589793;  ///< laser field of view [rad], (0, 2pi]
  double range_min = 0.0;              ///< [m], >= 0, < range_max
  double range_max = 5.0;              ///< [m], > 0
  Pose2d mount{0, 0, 0};             ///< sensor pose in the robot frame (must lie inside the body)
  std::vector<double> sonar_angles;  ///< sonar beam directions [rad] (robot frame)
  double sonar_cone = 0.2617993877991494;  ///< full beam width [rad]
  int sub_rays = 5;                        ///< sub-rays per sonar beam
  // noise (per robot and source: its own random stream)
  double noise_sigma = 0;   ///< Gaussian range noise [m], >= 0 (never on a no-return ray)
  double noise_bias = 0;    ///< constant range bias [m]
  double dropout = 0;       ///< probability a ray returns NaN (invalid), [0, 1)
  double angle_jitter = 0;  ///< Gaussian ray-angle noise [rad], >= 0
  /// What the controller is told a return hit (issue #19): kOracle, the world's truth (static,
  /// or robot with its id: an ablation); kNone, nothing (every return static, id -1: a plain
  /// laser); kNeighbours, what the robot's own core infers from its radio neighbour table
  /// (vpf::NeighbourTable::classify, method.md §3).
  enum class Labels : std::uint8_t { kOracle, kNone, kNeighbours };
  Labels labels = Labels::kNeighbours;
  double label_margin = 0.1;  ///< kNeighbours: a hit within r_j + this of neighbour j is j's [m]
  /// kNeighbours: a hit more than this beyond the foot of j's centre on its ray is not j's [m];
  /// 1 (the largest) never acts on a robot whose radius + label_margin is under 1 m
  double label_depth = 1.0;
};

/// The robot-to-robot radio (issue #19): every robot broadcasts its pose and velocity; robots
/// whose labels are kNeighbours keep what they hear in a vpf::NeighbourTable.
struct CommsSpec {
  double rate_hz = 10;           ///< broadcasts per second, > 0 (at most one per control period)
  double latency_s = 0.1;        ///< send to receive [s], [0, 10]
  double loss = 0.05;            ///< probability one receiver misses one message, [0, 1]
  double position_sigma = 0.05;  ///< Gaussian noise of the sent x and y [m], >= 0
  double heading_sigma = 0.017453292519943295;  ///< Gaussian noise of the sent heading [rad]
  double range = 10;                            ///< only receivers this close hear it [m], > 0
  double stale_s = 1.0;  ///< a neighbour not heard from for this long is dropped [s], > 0
};

/// How a follower measures its leader (method.md §4.3).
struct LeaderSensorSpec {
  enum class Estimator : std::uint8_t { kRangeBearing, kRelativeHeading, kOracle };
  Estimator estimator = Estimator::kRangeBearing;
  double range_sigma = 0.02;                    ///< [m]
  double bearing_sigma = 0.008726646259971648;  ///< [rad] (0.5 degree)
  double heading_sigma = 0.0;                   ///< relative-heading noise [rad]
  double max_range = 5.0;                       ///< beyond this the leader is not seen [m]
  bool line_of_sight = true;                    ///< occlusion by static geometry and other robots
  double dropout = 0.02;  ///< probability that a tick's measurement is missed, [0, 1)
};

/// Where a robot's controller gets its pose from (issue #19): a localisation system that
/// fixes the pose `rate_hz` times a second with a slowly varying error (first-order
/// Gauss-Markov: AMCL on a map, fiducials or UWB anchors wander rather than jump), and
/// wheel odometry between fixes, with an error that grows with the distance driven and the
/// angle turned. The model is the default; `kOracle`, the true pose, is an ablation.
struct LocalisationSpec {
  enum class Mode : std::uint8_t { kModel, kOracle };
  Mode mode = Mode::kModel;
  double rate_hz = 5.0;                       ///< fixes per second, > 0
  double sigma_xy = 0.03;                     ///< fix error per axis [m], >= 0
  double sigma_theta = 0.017453292519943295;  ///< fix heading error [rad] (1 degree)
  double correlation_time = 2.0;              ///< of the fix error [s], >= 0 (0: white)
  double odometry_sigma = 0.02;               ///< odometry error per metre / radian, >= 0
};

/// The drive between a command and the wheels (issue #19): a command takes effect `latency`
/// after the controller computed it, and the velocity changes at most by a_max / alpha_max.
/// Zero disables a limit (an ideal drive: a_max = alpha_max = latency = 0). The defaults are
/// a real drive (issue #19); the loader sets the latency's default to one control period.
struct ActuatorSpec {
  double a_max = 1;      ///< [m/s^2], >= 0
  double alpha_max = 3;  ///< [rad/s^2], >= 0
  double latency = 0.1;  ///< [s], >= 0, a whole number of control periods, at most 10
};

/// How controller "amr" plans and replans (src/run/amr.hpp; issue #23). The map itself is the
/// static geometry at the start in 5 cm cells (kAmrCell).
struct AmrSpec {
  double margin = 0.10;      ///< map inflation beyond radius + c_stop [m], >= 0
  double lookahead = 0.6;    ///< the DWA drives to the point this far along the path [m], > 0
  double replan_time = 5.0;  ///< no progress along the path this long: replan [s], > 0
  double progress = 0.2;     ///< the progress that counts [m], > 0
};

/// One robot. Invariants: unique name; start pose finite and not overlapping any static shape
/// or other robot; radius > 0; v_max * control_period < 2 m; goal (if any) not inside an
/// obstacle; a follower's leader exists and the leader graph has no cycle.
struct RobotSpec {
  enum class Role : std::uint8_t { kSingle, kLeader, kFollower };
  std::string name;
  Role role = Role::kSingle;
  Pose2d start;                    ///< [m, m, rad]
  vpf::Params<double> params;      ///< controller parameters (radius, limits, gains)
  std::string controller = "vpf";  ///< one of controller_names()
  /// the parameter keys the scenario (file or --set) gave this robot: the defaults a
  /// controller name stands for (vpf-reactive's stationary_time = 0, ...) leave them as given
  std::set<std::string> params_given;
  SensorSpec sensor;
  // goal-seeking robots (single, leader)
  bool has_goal = false;
  Vec2d goal{0, 0};            ///< [m]
  std::string station;         ///< station it delivers to ("" when the goal is a bare point)
  bool carries_pallet = true;  ///< it starts loaded at the dock
  // followers
  std::string leader;                       ///< name of the robot it follows
  double slot_range = 1.0;                  ///< l_d [m]
  double slot_bearing = 3.141592653589793;  ///< psi_d [rad]
  LeaderSensorSpec leader_sensor;
  LocalisationSpec localisation;
  ActuatorSpec actuators;
  AmrSpec amr;               ///< controller "amr" only
  std::vector<Vec2d> route;  ///< AGV floor trace (controller "agv"), >= 2 points
};

/// "single", "leader" or "follower" (CSV, pictures, canonical text).
inline const char* to_string(RobotSpec::Role role) noexcept {
  switch (role) {
    case RobotSpec::Role::kLeader:
      return "leader";
    case RobotSpec::Role::kFollower:
      return "follower";
    case RobotSpec::Role::kSingle:
      return "single";
  }
  return "single";
}

/// A scripted change of the world that robots learn of only through their sensors.
struct WorldEvent {
  enum class Kind : std::uint8_t { kAppear, kMove, kDisappear };
  double time_s = 0;  ///< >= 0
  Kind kind = Kind::kAppear;
  std::string obstacle;  ///< name of the obstacle (appear: a new name)
  Shape shape;           ///< appear: the shape
  Vec2d to{0, 0};        ///< move: new centre [m]
};

/// Procedural clutter drawn per seed (method.md §8b), inside `area`.
struct ClutterSpec {
  bool enabled = false;
  Vec2d area_min{0, 0}, area_max{0, 0};           ///< region that receives obstacles [m]
  double density = 0.12;                          ///< fraction of the area covered, [0, 0.5]
  double box_half_min = 0.2, box_half_max = 0.5;  ///< [m]
  double pillar_radius_min = 0.15, pillar_radius_max = 0.4;  ///< [m]
  double keep_clear = 0.6;       ///< no obstacle within this of a start or a goal [m]
  double route_inflation = 0.3;  ///< route check: robot radius + margin [m]
  int max_attempts = 200;        ///< resample this often until a route exists, 1..1000
};

/// A procedural layout family (issue #20, data/scenarios/README.md): every seed draws its own
/// walls, starts and goals inside the world; the scenario's robots are templates. A scenario
/// of a family is named after it (`vpfsim --scenario rooms --seeds 1000:1100`).
struct LayoutSpec {
  enum class Family : std::uint8_t {
    kNone,
    kRooms,
    kMaze,
    kCorridorTraffic,
    kDeadEnds,
    kHall,
    kPeople
  };

  /// hall: how robots' stations are chosen (a bit each in `flows`)
  enum Flow : std::uint8_t {
    kCrossing = 1,  ///< four docks, each delivering to the far half of the field
    kOneWay = 2,    ///< one dock on the west wall, delivering to the east half
    kMixed = 4,     ///< four docks, a station anywhere
  };

  Family family = Family::kNone;
  double wall_thickness = 0.15;        ///< every drawn wall [m]
  double route_inflation = 0.3;        ///< a disc this size joins every start to its goal [m]
  int max_attempts = 100;              ///< draws until one passes the route check, 1..1000
  std::array<int, 2> followers{0, 0};  ///< rooms, maze: the template's first k followers kept
  // rooms
  std::array<int, 2> rooms_x{2, 4}, rooms_y{1, 3};  ///< rooms along x and y
  std::array<double, 2> door_width{0.9, 1.6};       ///< [m]
  double extra_door = 0.25;  ///< chance of a door between neighbours off the spanning tree
  // maze and corridor_traffic
  std::array<double, 2> corridor_width{1.2, 2.5};  ///< [m]
  double dead_end_goal = 0.5;  ///< maze: share of seeds with the goal in a dead-end branch
  double loops = 0.1;          ///< maze: share of inner walls removed after the perfect maze
  // corridor_traffic
  std::array<int, 2> robots{2, 12};  ///< copies of the template robot, half from each end
  std::array<int, 2> bends{0, 2};    ///< right-angle bend pairs of the corridor
  double bay_depth = 3.0;            ///< open bay at each end, where robots start and park [m]
  // dead_ends
  std::array<int, 2> pockets{1, 3};             ///< traps between start and goal
  std::array<double, 2> pocket_size{1.5, 3.5};  ///< width and depth of a trap [m]
  // hall (robots: copies of the template, [100, 1000] unless the file says)
  std::uint8_t flows = kCrossing | kOneWay | kMixed;  ///< the flows a seed draws from
  std::array<double, 2> station_size{2.0, 4.0};       ///< a station's long side (short: half) [m]
  std::array<double, 2> aisle_width{2.5, 4.0};        ///< between neighbouring stations [m]
  double station_gaps = 0.15;                         ///< chance a station's place stays empty
  // people (robots: copies of the template, [1, 6] unless the file says)
  std::array<int, 2> pedestrians{4, 12};       ///< people walking in the hall
  std::array<double, 2> walk_speed{0.8, 1.4};  ///< a pedestrian's constant speed [m/s]
  double turn_time = 2.0;                      ///< mean time between turns (exponential) [s]
  double turn_deg = 45;                        ///< standard deviation of a turn [deg]
};

/// "rooms", "maze", "corridor_traffic", "dead_ends", "hall", "people" ("" for none).
inline const char* to_string(LayoutSpec::Family f) noexcept {
  switch (f) {
    case LayoutSpec::Family::kRooms:
      return "rooms";
    case LayoutSpec::Family::kMaze:
      return "maze";
    case LayoutSpec::Family::kCorridorTraffic:
      return "corridor_traffic";
    case LayoutSpec::Family::kDeadEnds:
      return "dead_ends";
    case LayoutSpec::Family::kHall:
      return "hall";
    case LayoutSpec::Family::kPeople:
      return "people";
    case LayoutSpec::Family::kNone:
      return "";
  }
  return "";
}

/// The names of the hall flows in `flows` (LayoutSpec::Flow bits), in the loader's order.
inline std::vector<const char*> hall_flow_names(std::uint8_t flows) {
  std::vector<const char*> out;
  if ((flows & LayoutSpec::kCrossing) != 0) {
    out.push_back("crossing");
  }
  if ((flows & LayoutSpec::kOneWay) != 0) {
    out.push_back("one_way");
  }
  if ((flows & LayoutSpec::kMixed) != 0) {
    out.push_back("mixed");
  }
  return out;
}

/// Per-seed randomization (method.md §5, issue #5).
struct Randomization {
  double start_xy = 0.1;                    ///< uniform +/- jitter of start positions [m]
  double start_theta = 0.0872664625997165;  ///< uniform +/- jitter of start headings [rad]
  bool start_y_range = false;  ///< traps: start y uniform in [y_lo, y_hi] instead of jitter
  double y_lo = 0, y_hi = 0.1;
};

/// How a run ends (method.md §5.3).
/// kContinuous (issue #20): the run lasts t_max; each goal-seeking robot loops dock -> station
/// -> dock, its dock being where it started: every arrival at its goal is one pallet delivered,
/// every arrival back at its dock takes the next pallet to the same goal.
struct Termination {
  enum class Mode : std::uint8_t { kAll, kPaper, kContinuous };
  Mode mode = Mode::kAll;
  double t_max = 200;            ///< [s], > 0
  double stuck_time = 20;        ///< still (< stuck_distance) this long and not done = stuck [s]
  double stuck_distance = 0.05;  ///< [m]
  double park_time = 10;         ///< follower parked after this long still [s] (§4.5)
};

/// A floor plan traced into static geometry (issue #22): the closed contours of the occupied
/// cells of an occupancy grid (or the shapes of an SVG plan), in the world frame, plus the
/// grid itself for free-space queries. Immutable once loaded, shared between copies.
struct MapData {
  /// Closed contours [m], each >= 3 vertices, consecutive vertices >= 6 mm apart; occupied on
  /// the left (grid maps: counter-clockwise around an occupied region, clockwise around a hole).
  std::vector<std::vector<Vec2d>> loops;
  /// Open polylines [m] (SVG lines and polylines), each >= 2 vertices.
  std::vector<std::vector<Vec2d>> polylines;
  // the classified grid (empty for an SVG plan): cell (i, j), j = 0 the bottom row, at
  // origin + R(yaw) * resolution * (i, j); occupied[j * width + i] is 1 when it is an obstacle
  int width = 0, height = 0;
  double resolution = 0;   ///< [m] per cell
  Pose2d origin{0, 0, 0};  ///< lower-left corner of cell (0, 0) and the grid's rotation
  std::vector<std::uint8_t> occupied;
  std::vector<std::uint8_t> gray;  ///< the image, bottom row first (0 black .. 255 white)

  std::size_t segment_count() const noexcept {
    std::size_t n = 0;
    for (const auto& l : loops) {
      n += l.size();
    }
    for (const auto& l : polylines) {
      n += l.size() - 1;
    }
    return n;
  }

  /// True when p lies in an occupied cell (false outside the grid or without one).
  bool occupied_at(const Vec2d& p) const noexcept {
    if (width == 0) {
      return false;
    }
    const double c = std::cos(origin.theta), s = std::sin(origin.theta);
    const double dx = p.x() - origin.x, dy = p.y() - origin.y;
    const double u = (c * dx + s * dy) / resolution, v = (-s * dx + c * dy) / resolution;
    if (!(u >= 0 && v >= 0 && u < width && v < height)) {
      return false;
    }
    const auto i = static_cast<std::size_t>(u), j = static_cast<std::size_t>(v);
    return occupied[j * static_cast<std::size_t>(width) + i] != 0;
  }
};

/// The `[map]` table of a scenario (issue #22; data/scenarios/README.md): where the plan came
/// from (paths as written, relative to the scenario file; SHA-256 of the bytes read) and how it
/// was read. kind kNone: no map.
struct MapSpec {
  enum class Kind : std::uint8_t { kNone, kYaml, kImage, kSvg };
  Kind kind = Kind::kNone;
  std::string path;          ///< the yaml / image / svg key as written
  std::string sha256;        ///< of that file's bytes (hex)
  std::string image;         ///< yaml: its `image` as written (relative to the yaml)
  std::string image_sha256;  ///< yaml: of the image's bytes (hex)
  double resolution = 0;     ///< [m] per cell, > 0 (grid maps)
  Pose2d origin{0, 0, 0};    ///< [m, m, rad] (grid maps)
  bool negate = false;
  double occupied_thresh = 0.65;
  double free_thresh = 0.196;
  enum class Mode : std::uint8_t { kTrinary, kScale, kRaw };
  Mode mode = Mode::kTrinary;
  bool unknown_occupied = true;         ///< cells neither free nor occupied count as occupied
  double tolerance = 0;                 ///< contour simplification [m], <= resolution
  double scale = 1;                     ///< svg: metres per user unit, > 0
  Vec2d svg_offset{0, 0};               ///< svg: world position of user point (0, 0) [m]
  double flatten = 0.01;                ///< svg: curve flattening tolerance [m], > 0
  bool draw_image = true;               ///< pictures show the image under the traced geometry
  std::shared_ptr<const MapData> data;  ///< the traced geometry (non-null when kind != kNone)
};

/// A complete, validated scenario.
struct Scenario {
  std::string name;                                 ///< --scenario key (file stem)
  std::string description;                          ///< one line
  std::string source_path;                          ///< file it came from
  std::uint64_t seeds_first = 0, seeds_last = 100;  ///< default seeds [first, last)
  double control_period = 0.1;                      ///< T_c [s]
  int substeps = 5;  ///< integration sub-steps per control period (>= 1, and
                     ///< v_max*T_c/substeps <= radius/4 for every robot)
  Vec2d world_min{0, 0}, world_max{10, 10};  ///< bounding walls (a closed chain) [m]
  bool boundary_walls = true;
  MapSpec map;  ///< a floor plan (issue #22), traced into static geometry
  std::vector<Obstacle> obstacles;
  std::vector<Station> stations;
  /// walking obstacles (the `people` family): each is also the obstacle of its name
  std::vector<Pedestrian> pedestrians;
  std::vector<RobotSpec> robots;   ///< leaders before their followers
  std::vector<WorldEvent> events;  ///< sorted by time
  ClutterSpec clutter;
  LayoutSpec layout;  ///< a procedural family (issue #20); kNone for a fixed layout
  Randomization randomization;
  Termination termination;
  CommsSpec comms;
  std::string canonical;  ///< canonical TOML of the resolved scenario (see canonical_text)
};

/// The scenario of one seed: for a procedural family (Scenario::layout), a copy with this
/// seed's walls (obstacles named "layout_N"), robots, starts and goals; else the scenario
/// itself. Deterministic in (scenario, seed). Throws std::runtime_error when no draw passes the
/// route check within layout.max_attempts.
Scenario scenario_for_seed(const Scenario& scenario, std::uint64_t seed);

}  // namespace vpf::sim
