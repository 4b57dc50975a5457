// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// Controller "amr" (issue #23): what a mapped mobile robot does. Before the run it plans a
/// path on the plant's map (the static geometry present at the start, the robot's size
/// inflated into it: OccupancyGrid) from its start to its goal; each tick the core's DWA
/// (Method::kDwa) drives it to the point AmrSpec::lookahead further along that path. When it has
/// not come AmrSpec::progress closer along the path for AmrSpec::replan_time it replans from its
/// believed pose on the map plus what its laser returns now (every return, inflated): a world
/// event's new obstacle is not in the map until it is seen. Its followers have no map: they drive
/// to their slot point with the DWA (FollowerController).

#include <cstddef>
#include <memory>
#include <vector>

#include <vpf/sim/scenario.hpp>

#include "world/occupancy.hpp"
#include "world/world.hpp"

namespace vpf::sim {

inline constexpr double kAmrCell = 0.05;  ///< map resolution [m]
inline constexpr double kAmrSnap = 0.5;   ///< start or goal this close to a free cell [m]

/// The maps of one seed, one per inflation (robots of one size share one), built on demand.
class AmrMaps {
 public:
  AmrMaps(const std::vector<StaticGeom>& geoms, const Vec2d& lo, const Vec2d& hi)
      : geoms_(geoms), lo_(lo), hi_(hi) {}

  /// The map with `inflation` [m]; built the first time (not thread-safe: build before the run).
  std::shared_ptr<const OccupancyGrid> map(double inflation);

 private:
  std::vector<StaticGeom> geoms_;
  Vec2d lo_, hi_;
  std::vector<std::pair<double, std::shared_ptr<const OccupancyGrid>>> maps_;
};

/// One AMR's path and its progress along it.
class AmrNavigator {
 public:
  /// Plans from `start` to `goal` on the first map of `inflations` [m] (the widest first) that
  /// has a path, and keeps that map for replanning; without any the path is the straight
  /// line and never replanned (the DWA alone). `spec`: look-ahead and replanning. Builds maps:
  /// call before the run's threads.
  AmrNavigator(AmrMaps& maps, const std::vector<double>& inflations, const Vec2d& start,
               const Vec2d& goal, const AmrSpec& spec = {});

  /// The point the local planner drives to at time t [s] from the believed pose, replanning
  /// first when the robot has not progressed (with `scan`, taken at `pose`). Thread-safe
  /// across navigators.
  Vec2d waypoint(const Pose2d& pose, double t, const Scan& scan);

  const std::vector<Vec2d>& path() const noexcept { return path_; }

  int replans() const noexcept { return replans_; }

 private:
  void replan(const Pose2d& pose, const Scan& scan);
  double remaining(const Vec2d& pos) const;

  AmrSpec spec_;
  std::shared_ptr<const OccupancyGrid> map_;  ///< nullptr: no path on any map
  double inflation_ = 0;                      ///< of map_ [m]
  Vec2d goal_;
  std::vector<Vec2d> path_;
  int segment_ = 0;
  double best_remaining_ = 0;  ///< the least path length left so far [m]
  double best_time_ = 0;       ///< when it was reached [s]
  int replans_ = 0;
};

}  // namespace vpf::sim
