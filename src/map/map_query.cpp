// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
/// @file
/// The queries of map_query.hpp.
#include "map/map_query.hpp"

#include <limits>
#include <vector>

namespace vpf::sim::map {

namespace {

StaticGeom segment(const Vec2d& a, const Vec2d& b) {
  Shape s;
  s.kind = Shape::Kind::kSegment;
  s.points = {a, b};
  return make_geom(s);
}

}  // namespace

std::vector<StaticGeom> map_segments(const MapData& m) {
  std::vector<StaticGeom> out;
  out.reserve(m.segment_count());
  // grid contours have the occupied side on their left (trace.hpp); SVG shapes any sense
  const bool oriented = m.width > 0;
  for (const auto& l : m.loops) {
    for (std::size_t k = 0; k < l.size(); ++k) {
      out.push_back(segment(l[k], l[(k + 1) % l.size()]));
      out.back().one_sided = oriented;
    }
  }
  for (const auto& l : m.polylines) {
    for (std::size_t k = 0; k + 1 < l.size(); ++k) {
      out.push_back(segment(l[k], l[k + 1]));
    }
  }
  return out;
}

MapQuery::MapQuery(const MapData& m) : m_(&m), geoms_(map_segments(m)) {
  index_.build(geoms_);
}

double MapQuery::distance(const Vec2d& p) const {
  if (geoms_.empty()) {
    return std::numeric_limits<double>::infinity();
  }
  return index_.nearest(geoms_, p, 0.0).clearance;
}

bool MapQuery::inside(const Vec2d& p) const {
  if (m_->width > 0) {
    return m_->occupied_at(p);
  }
  // even-odd rule over the closed shapes
  bool in = false;
  for (const auto& l : m_->loops) {
    for (std::size_t k = 0, j = l.size() - 1; k < l.size(); j = k++) {
      const Vec2d& a = l[k];
      const Vec2d& b = l[j];
      if ((a.y() > p.y()) != (b.y() > p.y()) &&
          p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x()) {
        in = !in;
      }
    }
  }
  return in;
}

}  // namespace vpf::sim::map
