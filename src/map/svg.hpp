// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// SVG floor plans (issue #22; private to src/), read with libxml2: line, polyline, polygon,
/// rect, circle, ellipse and path (M L H V Z, absolute and relative; C S Q T flattened within
/// spec.flatten) elements, with translate/scale/rotate/matrix transforms, become closed loops
/// (polygon, rect, circle, ellipse, closed subpaths) and open polylines. The SVG's y axis points
/// down; the world's up: user point (x, y) goes to offset + scale * (x - vx, vy + vh - y), where
/// (vx, vy, vw, vh) is the viewBox (or 0 0 width height), so the lower-left corner of the
/// drawing is at spec.svg_offset.

#include <memory>
#include <string>

#include <vpf/sim/scenario.hpp>

namespace vpf::sim::map {

/// The plan in `bytes` (the file `file`, for messages) traced with spec.scale, spec.svg_offset
/// and spec.flatten; throws MapError naming the file, the element and what is wrong.
std::shared_ptr<MapData> load_svg(const std::string& bytes, const std::string& file,
                                  const MapSpec& spec);

}  // namespace vpf::sim::map
