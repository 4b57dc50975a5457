// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// The world as the pictures draw it (private to src/render/): frame, axes, scale bar, stations
/// with delivery points, obstacles, clutter and world events as dashed outlines.
#include <cstdint>
#include <string>
#include <vector>

#include <vpf/sim/scenario.hpp>

#include "render/canvas.hpp"

namespace vpf::sim::draw {

// ---- the world ----------------------------------------------------------------------------

inline constexpr Style kObstacleStyle{"#bdbdbd", "#4d4d4d", 1.2, "none", 1};
inline constexpr Style kStationStyle{"#f3e1b6", "#8c6d1f", 1.6, "none", 1};
inline constexpr Style kClutterStyle{"#cfcfcf", "#6e6e6e", 1.0, "none", 1};
inline constexpr Style kEventStyle{"#bdbdbd", "#4d4d4d", 1.4, "6 4", 0.35};
inline constexpr const char* kStationText = "#5a4510";

/// The white world box with its boundary walls, and the floor plan on it (draw_map).
void draw_frame(Writer& w, const View& v, const Scenario& sc);

/// The floor plan of sc.map (issue #22): its image (grid maps, draw_image) under the traced
/// geometry, loops filled even-odd like obstacles, open polylines as walls.
void draw_map(Writer& w, const View& v, const Scenario& sc);

/// Metre grid, tick labels and axis names around the map.
void draw_axes(Writer& w, const View& v);

/// A scale bar of a round length below the map, left-aligned.
void draw_scale_bar(Writer& w, const View& v, double y_px);

void draw_delivery_points(Writer& w, const View& v, const Station& st);

/// A named shape of the world as it is drawn.
struct Drawn {
  std::string name;
  Shape shape;
  enum class Kind : std::uint8_t { kObstacle, kStation, kClutter, kEvent } kind = Kind::kObstacle;
  std::string label;  ///< text inside (default: name)
  const Station* station = nullptr;
};

void draw_world(Writer& w, const View& v, const std::vector<Drawn>& items);

std::string seconds(double t);

/// The initial world of a seed plus world events as dashed outlines with their times.
std::vector<Drawn> initial_world(const Scenario& sc, const std::vector<Obstacle>& clutter);

/// Procedural clutter of this seed exactly as run_seed draws it (empty when disabled).
std::vector<Obstacle> seed_clutter(const Scenario& sc, std::uint64_t seed);

}  // namespace vpf::sim::draw
