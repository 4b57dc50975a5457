// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
/// @file
/// OccupancyGrid and shortest_path (see occupancy.hpp).
#include "world/occupancy.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <utility>

namespace vpf::sim {

double grid_cell(const Vec2d& span, double cell) {
  double h = cell > 0 ? cell : 0.05;
  while ((span.x() / h + 1) * (span.y() / h + 1) > 4e6) {
    h *= 2;
  }
  return h;
}

OccupancyGrid::OccupancyGrid(const std::vector<StaticGeom>& geoms, const Vec2d& lo, const Vec2d& hi,
                             double inflation, double cell)
    : lo_(lo), h_(grid_cell(hi - lo, cell)) {
  const Vec2d span = hi - lo;
  nx_ = std::max(1, static_cast<int>(std::ceil(span.x() / h_)));
  ny_ = std::max(1, static_cast<int>(std::ceil(span.y() / h_)));
  StaticIndex shapes;
  shapes.build(geoms, 1.0);
  blocked_.assign(static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_), 0);
  for (int y = 0; y < ny_; ++y) {
    for (int x = 0; x < nx_; ++x) {
      if (shapes.nearest(geoms, centre(x, y), 0.0).clearance < inflation) {
        blocked_[index(x, y)] = 1;
      }
    }
  }
}

void OccupancyGrid::cells_within(const Vec2d& c, double r, int& x0, int& x1, int& y0,
                                 int& y1) const noexcept {
  // clamped before the cast: a far point must not overflow int
  auto cell = [&](double v, double lo, int n) {
    return static_cast<int>(std::clamp(std::floor((v - lo) / h_), -1.0, static_cast<double>(n)));
  };
  x0 = std::max(0, cell(c.x() - r, lo_.x(), nx_));
  x1 = std::min(nx_ - 1, cell(c.x() + r, lo_.x(), nx_));
  y0 = std::max(0, cell(c.y() - r, lo_.y(), ny_));
  y1 = std::min(ny_ - 1, cell(c.y() + r, lo_.y(), ny_));
}

void OccupancyGrid::block_disc(const Vec2d& c, double r) {
  if (!(std::isfinite(c.x()) && std::isfinite(c.y()) && r >= 0)) {
    return;
  }
  int x0, x1, y0, y1;
  cells_within(c, r, x0, x1, y0, y1);
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      if ((centre(x, y) - c).norm() <= r) {
        blocked_[index(x, y)] = 1;
      }
    }
  }
}

std::vector<std::size_t> OccupancyGrid::free_cells_near(const Vec2d& p, double snap) const {
  std::vector<std::pair<double, std::size_t>> found;
  if (std::isfinite(p.x()) && std::isfinite(p.y()) && snap >= 0) {
    int x0, x1, y0, y1;
    cells_within(p, snap, x0, x1, y0, y1);
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) {
        const double d = (centre(x, y) - p).norm();
        if (d <= snap && !blocked(index(x, y))) {
          found.emplace_back(d, index(x, y));
        }
      }
    }
  }
  std::sort(found.begin(), found.end());
  std::vector<std::size_t> out;
  out.reserve(found.size());
  for (const auto& f : found) {
    out.push_back(f.second);
  }
  return out;
}

namespace {

// true when the straight line a -> b crosses only free cells (sampled at a quarter cell)
bool line_is_free(const OccupancyGrid& g, const Vec2d& a, const Vec2d& b, const Vec2d& lo) {
  const double len = (b - a).norm();
  const int steps = std::max(1, static_cast<int>(std::ceil(len / (0.25 * g.cell()))));
  for (int i = 0; i <= steps; ++i) {
    const Vec2d p = a + (b - a) * (static_cast<double>(i) / steps);
    const int x = static_cast<int>(std::floor((p.x() - lo.x()) / g.cell()));
    const int y = static_cast<int>(std::floor((p.y() - lo.y()) / g.cell()));
    if (x < 0 || y < 0 || x >= g.nx() || y >= g.ny() || g.blocked(g.index(x, y))) {
      return false;
    }
  }
  return true;
}

}  // namespace

std::vector<Vec2d> shortest_path(const OccupancyGrid& grid, const Vec2d& from, const Vec2d& to,
                                 double snap) {
  const std::vector<std::size_t> starts = grid.free_cells_near(from, snap);
  const std::vector<std::size_t> goals = grid.free_cells_near(to, snap);
  if (starts.empty() || goals.empty()) {
    return {};
  }
  const int nx = grid.nx(), ny = grid.ny();
  const std::size_t n = static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny);
  const std::size_t goal = goals.front();
  const int gx = static_cast<int>(goal % static_cast<std::size_t>(nx));
  const int gy = static_cast<int>(goal / static_cast<std::size_t>(nx));
  const double h = grid.cell();
  auto octile = [&](int x, int y) {
    const double dx = std::abs(x - gx), dy = std::abs(y - gy);
    return h * (std::max(dx, dy) + (std::sqrt(2.0) - 1) * std::min(dx, dy));
  };
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<double> cost(n, kInf);
  std::vector<std::size_t> parent(n, n);
  // (estimate, index): the smaller index first among equal estimates, for determinism
  using Item = std::pair<double, std::size_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  const std::size_t start = starts.front();
  cost[start] = 0;
  open.emplace(octile(static_cast<int>(start % static_cast<std::size_t>(nx)),
                      static_cast<int>(start / static_cast<std::size_t>(nx))),
               start);
  while (!open.empty()) {
    const auto [f, k] = open.top();
    open.pop();
    if (k == goal) {
      break;
    }
    const int x = static_cast<int>(k % static_cast<std::size_t>(nx));
    const int y = static_cast<int>(k / static_cast<std::size_t>(nx));
    if (f > cost[k] + octile(x, y) + 1e-9) {
      continue;  // a stale entry
    }
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const int qx = x + dx, qy = y + dy;
        if ((dx == 0 && dy == 0) || qx < 0 || qy < 0 || qx >= nx || qy >= ny) {
          continue;
        }
        const std::size_t q = grid.index(qx, qy);
        // a diagonal step needs both cells beside it free (no cutting a blocked corner)
        if (grid.blocked(q) ||
            (dx != 0 && dy != 0 &&
             (grid.blocked(grid.index(x + dx, y)) || grid.blocked(grid.index(x, y + dy))))) {
          continue;
        }
        const double c = cost[k] + h * (dx != 0 && dy != 0 ? std::sqrt(2.0) : 1.0);
        if (c < cost[q]) {
          cost[q] = c;
          parent[q] = k;
          open.emplace(c + octile(qx, qy), q);
        }
      }
    }
  }
  if (!(cost[goal] < kInf)) {
    return {};
  }
  std::vector<Vec2d> cells;
  for (std::size_t k = goal; k != n; k = parent[k]) {
    cells.push_back(grid.centre(static_cast<int>(k % static_cast<std::size_t>(nx)),
                                static_cast<int>(k / static_cast<std::size_t>(nx))));
  }
  std::reverse(cells.begin(), cells.end());
  std::vector<Vec2d> raw;
  raw.reserve(cells.size() + 2);
  raw.push_back(from);
  raw.insert(raw.end(), cells.begin(), cells.end());
  raw.push_back(to);
  // string pulling: from each kept point, the farthest point still in straight sight
  const Vec2d lo = grid.centre(0, 0) - Vec2d(0.5 * h, 0.5 * h);
  std::vector<Vec2d> path{raw.front()};
  std::size_t i = 0;
  while (i + 1 < raw.size()) {
    std::size_t j = i + 1;
    while (j + 1 < raw.size() && line_is_free(grid, raw[i], raw[j + 1], lo)) {
      ++j;
    }
    path.push_back(raw[j]);
    i = j;
  }
  return path;
}

}  // namespace vpf::sim
