// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
/// @file
/// AmrMaps and AmrNavigator (see amr.hpp).
#include "run/amr.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include <vpf/detail/route.hpp>

namespace vpf::sim {

std::shared_ptr<const OccupancyGrid> AmrMaps::map(double inflation) {
  for (const auto& [infl, m] : maps_) {
    if (infl == inflation) {
      return m;
    }
  }
  auto m = std::make_shared<const OccupancyGrid>(geoms_, lo_, hi_, inflation, kAmrCell);
  maps_.emplace_back(inflation, m);
  return m;
}

AmrNavigator::AmrNavigator(AmrMaps& maps, const std::vector<double>& inflations, const Vec2d& start,
                           const Vec2d& goal, const AmrSpec& spec)
    : spec_(spec), goal_(goal) {
  for (const double infl : inflations) {
    auto m = maps.map(infl);
    std::vector<Vec2d> p = shortest_path(*m, start, goal, kAmrSnap);
    if (!p.empty()) {
      map_ = std::move(m);
      inflation_ = infl;
      path_ = std::move(p);
      break;
    }
  }
  if (path_.size() < 2) {
    path_ = {start, goal};
  }
  best_remaining_ = remaining(start);
}

double AmrNavigator::remaining(const Vec2d& pos) const {
  const Vec2d& a = path_[static_cast<std::size_t>(segment_)];
  const Vec2d& b = path_[static_cast<std::size_t>(segment_ + 1)];
  const Vec2d ab = b - a;
  const double l2 = ab.squaredNorm();
  const double u = l2 > 0 ? std::clamp((pos - a).dot(ab) / l2, 0.0, 1.0) : 1.0;
  double left = (b - (a + u * ab)).norm();
  for (std::size_t s = static_cast<std::size_t>(segment_) + 1; s + 1 < path_.size(); ++s) {
    left += (path_[s + 1] - path_[s]).norm();
  }
  return left;
}

void AmrNavigator::replan(const Pose2d& pose, const Scan& scan) {
  OccupancyGrid seen = *map_;
  for (int k = 0; k < scan.count; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    const double r = scan.range[ku];
    if (scan.hit[ku] != vpf::HitClass::kNone && std::isfinite(r) && std::isfinite(scan.angle[ku])) {
      seen.block_disc(pose.position() + std::max(r, 0.0) * vpf::unit(pose.theta + scan.angle[ku]),
                      inflation_);
    }
  }
  std::vector<Vec2d> p = shortest_path(seen, pose.position(), goal_, kAmrSnap);
  ++replans_;
  if (p.size() >= 2) {
    path_ = std::move(p);
    segment_ = 0;
  }
}

Vec2d AmrNavigator::waypoint(const Pose2d& pose, double t, const Scan& scan) {
  const Vec2d pos = pose.position();
  const int count = static_cast<int>(path_.size());
  segment_ = vpf::detail::advance_segment(path_.data(), count, segment_, pos);
  const double left = remaining(pos);
  if (left < best_remaining_ - spec_.progress) {
    best_remaining_ = left;
    best_time_ = t;
  } else if (map_ && t - best_time_ >= spec_.replan_time) {
    replan(pose, scan);
    best_remaining_ = remaining(pos);
    best_time_ = t;
  }
  return vpf::detail::route_lookahead(path_.data(), static_cast<int>(path_.size()), segment_, pos,
                                      spec_.lookahead);
}

}  // namespace vpf::sim
