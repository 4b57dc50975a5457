// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// Occupancy grids into static geometry (issue #22; private to src/): map_server's pixel
/// classification, contour tracing of the occupied cells and Douglas-Peucker simplification.

#include <cstdint>
#include <memory>
#include <vector>

#include <vpf/sim/scenario.hpp>

#include "map/map_files.hpp"

namespace vpf::sim::map {

/// A closed contour on the cell lattice: corner points in cell units (cell (i, j) spans
/// [i, i + 1] x [j, j + 1], j up).
using LatticeLoop = std::vector<Vec2d>;

/// Classifies the pixels as map_server documents (ROS map_server, "Value Interpretation"):
/// average colour c (0..255; with negate, 255 - c), occupancy p = (255 - c) / 255; p >
/// occupied_thresh is occupied, p < free_thresh free, else unknown (trinary; scale: occupied
/// with probability, counted as occupied; a fully transparent pixel is unknown). raw: the value
/// c itself is the occupancy in percent (c > 100 unknown). Unknown counts as occupied when
/// spec.unknown_occupied. Returns width * height bytes, bottom row first, 1 = occupied.
std::vector<std::uint8_t> classify(const GrayImage& img, const MapSpec& spec);

/// The boundaries of the occupied cells of `occ` (w x h, bottom row first), exactly (before
/// simplification): closed loops with the occupied cells on the left, diagonal contacts kept
/// apart (4-connected). Each loop is then simplified by Douglas-Peucker within `tol_cells`
/// (0: only the corners are kept).
std::vector<LatticeLoop> trace_cells(const std::vector<std::uint8_t>& occ, int w, int h,
                                     double tol_cells);

/// The traced map of a grid image: classify, ignore cells whose centre lies outside
/// [world_min, world_max], trace, simplify within spec.tolerance, transform by spec.origin.
std::shared_ptr<MapData> build_grid_map(const GrayImage& img, const MapSpec& spec,
                                        const Vec2d& world_min, const Vec2d& world_max);

}  // namespace vpf::sim::map
