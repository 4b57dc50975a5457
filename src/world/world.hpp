// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// The simulated world: static geometry and robot discs in a Box2D 2.4 world (for ray casts)
/// plus the exact geometry of our own (for clearance). Robots are kinematic disc bodies so
/// that other robots' rays hit them (hit class robot(id)); Box2D never moves anything itself
/// (kinematic bodies do not collide with static ones, dependencies.md §2.2), the runner does.
///
/// Every value handed to Box2D is checked finite first: a non-finite robot pose is refused
/// (the body keeps its last pose), a non-finite or zero-length ray returns "invalid".

#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <vpf/scan.hpp>
#include <vpf/sim/scenario.hpp>

#include "world/clearance.hpp"
#include "world/fast_scan.hpp"

class b2World;
class b2Body;

namespace vpf::sim {

/// The scan type every robot fills (capacity kMaxRays).
using Scan = vpf::RayScan<double, kMaxRays>;

/// The closest hit of one ray.
struct RayHit {
  bool valid = true;  ///< false: the ray could not be cast (non-finite or zero length)
  double range = std::numeric_limits<double>::infinity();  ///< from the ray origin [m]; +inf none
  vpf::HitClass hit = vpf::HitClass::kNone;
  int robot = -1;     ///< robot hit (kRobot), else -1
  Vec2d point{0, 0};  ///< hit point (world) when hit != kNone
};

/// Static geometry and robot bodies of one run. Not copyable; single-threaded, except for the
/// queries a seed's workers make concurrently between two moves (scan_fast with their own
/// scanner, cast, robot_pose, nearest_static).
class World {
 public:
  /// Builds the walls, obstacles, stations and `extra` obstacles (e.g. procedural clutter),
  /// and one kinematic disc per robot at its spec start pose (move them with
  /// set_robot_pose). Throws std::invalid_argument for geometry Box2D cannot hold.
  explicit World(const Scenario& scenario, const std::vector<Obstacle>& extra = {});
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  /// Number of robots.
  int robot_count() const noexcept { return static_cast<int>(poses_.size()); }

  /// Moves robot i; refuses (returns false, keeps the old pose) a non-finite pose.
  bool set_robot_pose(int i, const Pose2d& pose);

  /// Current pose and radius of robot i.
  const Pose2d& robot_pose(int i) const { return poses_.at(static_cast<std::size_t>(i)); }

  double robot_radius(int i) const { return radii_.at(static_cast<std::size_t>(i)); }

  /// Flushes Box2D's broad-phase move buffer (call once after moving robots, before casting).
  void sync();

  /// Closest hit of the ray from `origin` along unit `dir` up to `max_range` [m], ignoring the
  /// fixture of robot `ignore_robot` (-1: none). Rays starting inside a shape do not hit it.
  RayHit cast(const Vec2d& origin, const Vec2d& dir, double max_range, int ignore_robot = -1) const;

  /// The closest hits of n rays from `origin` at world angles heading + angle_R[k], in
  /// double precision (FastScanner: one broad-phase query per scan), with the semantics of
  /// cast(): rays starting inside a shape do not hit it, robot `ignore_robot` is not seen.
  /// `thread` picks the scanner (its scratch buffers): 0 in a single-threaded run; worker w of
  /// a seed's Workers uses w, after set_scan_threads and with prepare_scans() called since the
  /// robots last moved.
  void scan_fast(const Vec2d& origin, double heading, const double* angle_R, int n,
                 double max_range, int ignore_robot, const FastScanOut& out, int thread = 0) const;

  /// One scanner per thread from now on (issue #21): scan_fast(..., w) for w < threads may run
  /// concurrently. cast() (Box2D's read-only query) may always run concurrently.
  void set_scan_threads(int threads);

  /// Hands the robots' current poses to every scanner; call before concurrent scan_fast.
  void prepare_scans() const;

  /// The grid cell of the fast scanner's broad phase [m] (2 m; a traced map's segments are
  /// grouped into chains of a few edges, so its cells hold as many shapes as a warehouse's).
  double scan_cell() const noexcept { return scan_cell_; }

  /// Static shapes (walls as segments, obstacles, stations, extras), stable indices.
  const std::vector<StaticGeom>& geoms() const noexcept { return geoms_; }

  /// The nearest active static shape to the disc (c, r): exact clearance [m].
  Nearest nearest_static(const Vec2d& c, double r) const { return index_.nearest(geoms_, c, r); }

  /// Adds a named static obstacle (world event "appear"); false if the name exists.
  bool add_obstacle(const std::string& name, const Shape& shape);

  /// Moves a named obstacle so that its centre (box/circle centre, vertex mean of a polygon
  /// or segment) is at `to`; false if unknown.
  bool move_obstacle(const std::string& name, const Vec2d& to);

  /// Moves several named obstacles at once (one index rebuild): the pedestrians of a tick.
  /// Unknown names are skipped.
  void move_obstacles(const std::vector<std::pair<std::string, Vec2d>>& moves);

  /// Removes a named obstacle; false if unknown.
  bool remove_obstacle(const std::string& name);

  /// The current shape of a named obstacle, nullptr if unknown or removed.
  const Shape* obstacle_shape(const std::string& name) const;

  /// True when no robot disc overlaps `shape` grown by `margin` [m].
  bool footprint_free(const Shape& shape, double margin = 0.0) const;

  /// The shape translated so that its centre is at `to` (see move_obstacle).
  static Shape moved(const Shape& shape, const Vec2d& to);

 private:
  struct Named {
    std::string name;
    int geom = -1;
    b2Body* body = nullptr;
    Shape shape;
  };

  b2Body* create_static(const Shape& shape);
  void update_scanners(int geom);
  int find(const std::string& name) const;

  std::unique_ptr<b2World> world_;
  std::vector<b2Body*> robot_bodies_;
  std::vector<Pose2d> poses_;
  std::vector<double> radii_;
  std::vector<StaticGeom> geoms_;
  StaticIndex index_;
  std::vector<Named> named_;
  // the scanner caches ray directions and the robot grid: state, not part of the world
  mutable FastScanner fast_;
  mutable std::vector<FastScanner> fast_more_;  ///< workers 1.. (set_scan_threads)
  bool fast_ready_ = false;  ///< set_static done (the constructor adds shapes before)
  double scan_cell_ = 2.0;
  mutable bool robots_dirty_ = true;
  mutable std::vector<Vec2d> centres_;
};

/// Fills `out` with the range scan of robot `robot` at its current world pose: the laser or
/// sonar of `spec`, noise drawn from `noise` (nullptr: noise-free). REP-117: +inf no return,
/// -inf closer than range_min, NaN dropout. This is the swappable scanner: benchmarks call it
/// on a World they build from a Scenario (a faster scanner can replace its body).
class Rng;
/// `thread`: the World's scanner to use (World::scan_fast); 0 unless called by a seed's workers.
void scan_robot(const World& world, int robot, const SensorSpec& spec, Rng* noise, Scan& out,
                int thread = 0);

}  // namespace vpf::sim
