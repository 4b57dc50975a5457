// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// A grid map of the static geometry with the robot's size inflated into the obstacles, and
/// shortest paths on it: the clutter generator's route check and the map of the simulator's
/// AMR (controller "amr", issue #23) use the same grid.

#include <cstddef>
#include <cstdint>
#include <vector>

#include <vpf/sim/scenario.hpp>

#include "world/clearance.hpp"

namespace vpf::sim {

/// Cells over [lo, hi] of side `cell` [m] (doubled until there are at most 4e6), each blocked
/// when its centre is closer than `inflation` to an active shape.
class OccupancyGrid {
 public:
  OccupancyGrid(const std::vector<StaticGeom>& geoms, const Vec2d& lo, const Vec2d& hi,
                double inflation, double cell);

  int nx() const noexcept { return nx_; }

  int ny() const noexcept { return ny_; }

  double cell() const noexcept { return h_; }

  std::size_t index(int x, int y) const noexcept {
    return static_cast<std::size_t>(y) * static_cast<std::size_t>(nx_) +
           static_cast<std::size_t>(x);
  }

  Vec2d centre(int x, int y) const noexcept {
    return Vec2d(lo_.x() + (x + 0.5) * h_, lo_.y() + (y + 0.5) * h_);
  }

  bool blocked(std::size_t k) const noexcept { return blocked_[k] != 0; }

  /// Blocks every cell whose centre is within r of c (an obstacle seen, inflated).
  void block_disc(const Vec2d& c, double r);

  /// The free cells within `snap` of p, nearest first (index ties: the lower index first).
  std::vector<std::size_t> free_cells_near(const Vec2d& p, double snap) const;

 private:
  // the index box of the cells a disc (c, r) can reach, clipped to the grid (c finite)
  void cells_within(const Vec2d& c, double r, int& x0, int& x1, int& y0, int& y1) const noexcept;

  Vec2d lo_{0, 0};
  double h_ = 0.05;
  int nx_ = 1, ny_ = 1;
  std::vector<std::uint8_t> blocked_;
};

/// The grid's side for a span and a wished-for `cell` (see OccupancyGrid) [m].
double grid_cell(const Vec2d& span, double cell);

/// The shortest 8-neighbour path (no corner cutting past a blocked cell) from the free cell
/// nearest `from` to the free cell nearest `to`, both within `snap` (A*, octile distance): the
/// world points from -> cell centres -> to, with the cells that a straight line between their
/// neighbours clears dropped. Empty when there is none.
std::vector<Vec2d> shortest_path(const OccupancyGrid& grid, const Vec2d& from, const Vec2d& to,
                                 double snap);

}  // namespace vpf::sim
