// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// LocalMap: the memory mode's bounded map (method.md §2.9, issue #20). A robot-centred grid of
/// Cells x Cells cells, scrolled with the robot, filled from its own scans, and a wavefront on
/// it from the goal that says which way round what the robot has seen leads to the goal. The
/// wavefront has no local minima: a robot that descends it never re-enters a pocket it has
/// seen the bottom of while the pocket is on the map. Fixed size, no heap, no exceptions.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>

#include <vpf/config.hpp>
#include <vpf/detail/rays.hpp>
#include <vpf/scan.hpp>
#include <vpf/types.hpp>

namespace vpf {

/// What the wavefront says at the robot (LocalMap::guide).
template <class T>
struct MapGuide {
  bool valid = false;   ///< the map joins the robot's cell to the goal (or to the map's edge)
  bool detour = false;  ///< the straight line to the goal crosses a blocked cell of the map
  Vec2<T> direction = Vec2<T>::Zero();  ///< unit, world frame: toward the way's look-ahead point
  T cost = T(0);  ///< length of the way to the goal from the robot [m] (4-connected cells)
  T cost_from_previous = T(0);  ///< ... from the position handed as `previous` [m]
};

/// The scratch of one LocalMap::guide() call, Cells^2 entries of each: the cost to the goal,
/// the wavefront's queue and the inflated obstacles. Meaningless between calls.
template <int Cells>
struct MapScratch {
  static constexpr std::size_t kSize = static_cast<std::size_t>(Cells) * Cells;
  std::array<std::uint16_t, kSize> cost{};
  std::array<std::uint16_t, kSize> queue{};
  std::array<std::uint8_t, kSize> blocked{};
};

/// A robot's memory of what its scans showed: Cells x Cells cells of `cell` metres, aligned
/// with the world axes and scrolled (a ring in each axis) to keep the robot near its centre.
/// A cell holds log-odds of being occupied: a static return adds kHit, a ray passing through
/// takes kFree off, so a robot that was written where it stood fades once the laser sees
/// through. Unknown cells count as free (the wavefront is optimistic and explores).
/// @tparam Cells cells per side, 16..256 (the memory is Cells^2 bytes).
template <class T, int Cells = 128>
class LocalMap {
  static_assert(std::is_floating_point_v<T>, "T must be a floating-point type");
  static_assert(Cells >= 16 && Cells <= 256 && Cells % 8 == 0, "Cells must be 16..256, x8");

 public:
  static constexpr int kCells = Cells;
  using Scratch = MapScratch<Cells>;
  static constexpr std::int8_t kHit = 3;       ///< log-odds added by a return
  static constexpr std::int8_t kFree = 1;      ///< ... taken off by a ray through the cell
  static constexpr std::int8_t kOccupied = 2;  ///< occupied from this on
  static constexpr std::int8_t kMax = 9;
  static constexpr std::int8_t kMin = -6;

  /// Sets the cell size [m] (> 0, finite) and forgets the map.
  void set_cell_size(T cell) noexcept {
    cell_ = std::isfinite(cell) && cell > T(0) ? cell : T(0.1);
    reset();
  }

  /// Forgets everything seen.
  void reset() noexcept {
    cells_.fill(0);
    placed_ = false;
  }

  T cell_size() const noexcept { return cell_; }

  /// Writes one scan taken at `pose` (world): free along every ray, occupied at its static
  /// returns (robot returns are left out: they move). The map first scrolls to keep the robot
  /// within Cells/8 cells of its centre; cells scrolled in are unknown.
  template <int N>
  void integrate(const Pose2<T>& pose, const RayScan<T, N>& scan) noexcept {
    int ix = 0;
    int iy = 0;
    if (!to_cell(pose.position(), ix, iy)) {
      return;
    }
    scroll_to(ix, iy);
    const T x0 = pose.x / cell_;
    const T y0 = pose.y / cell_;
    const T reach = std::isfinite(scan.range_max) && scan.range_max > T(0)
                        ? std::min(scan.range_max, T(Cells) * cell_)
                        : T(0);
    for (int k = 0; k < scan.count; ++k) {
      T r;
      bool has_return;
      if (!detail::ray_range(scan, k, r, has_return)) {
        continue;
      }
      const bool wall = has_return && scan.hit[static_cast<std::size_t>(k)] == HitClass::kStatic;
      const T len = has_return ? std::min(r, reach) : reach;
      const T a = pose.theta + scan.angle[static_cast<std::size_t>(k)];
      const T dx = std::cos(a);
      const T dy = std::sin(a);
      // free up to a cell before the return: the return's own cell, and one a grazing ray
      // crosses on its way in, stay as they were
      trace_free(x0, y0, dx, dy, has_return ? len / cell_ - T(1) : len / cell_);
      if (wall && r <= reach) {
        int hx = 0;
        int hy = 0;
        if (to_cell(Vec2<T>(pose.x + r * dx, pose.y + r * dy), hx, hy) && inside(hx, hy)) {
          std::int8_t& c = at(hx, hy);
          c = static_cast<std::int8_t>(std::min<int>(kMax, c + kHit));
        }
      }
    }
  }

  /// True where the map holds an occupied cell at `p` (world) [for tests and pictures].
  bool occupied(const Vec2<T>& p) const noexcept {
    int ix = 0;
    int iy = 0;
    return to_cell(p, ix, iy) && inside(ix, iy) && at(ix, iy) >= kOccupied;
  }

  /// The wavefront from `goal` (world) over the map's cells farther than `inflation` [m] from
  /// every occupied cell (a goal outside the map: from the map's edge, each edge cell starting
  /// at its straight distance to the goal), read at `position`: the way's direction toward the
  /// farthest point along it within `lookahead` [m] the robot sees straight, and its length.
  /// A robot or goal within inflation of a wall (the robot may stand closer to one than its
  /// inflation, a goal may lie by one) has the cells around it count unless occupied.
  /// `previous`: the robot's position at the last tick, for MapGuide::cost_from_previous.
  MapGuide<T> guide(const Vec2<T>& position, const Vec2<T>& previous, const Vec2<T>& goal,
                    T inflation, T lookahead, Scratch& s) const noexcept {
    MapGuide<T> out;
    int rx = 0;
    int ry = 0;
    int gx = 0;
    int gy = 0;
    if (!placed_ || !to_cell(position, rx, ry) || !inside(rx, ry) || !to_cell(goal, gx, gy)) {
      return out;
    }
    const int lrx = rx - ox_;
    const int lry = ry - oy_;
    const bool goal_inside = inside(gx, gy);
    const int lgx = gx - ox_;
    const int lgy = gy - oy_;
    inflate(inflation, lrx, lry, goal_inside, lgx, lgy, s);
    int px = 0;
    int py = 0;
    const bool previous_inside = to_cell(previous, px, py) && inside(px, py);
    const std::size_t r_index = index(lrx, lry);
    wavefront(goal, goal_inside, lgx, lgy, r_index,
              previous_inside ? index(px - ox_, py - oy_) : r_index, s);
    const std::uint16_t here = s.cost[index(lrx, lry)];
    if (here == kUnreached) {
      return out;
    }
    out.valid = true;
    out.cost = T(here) * cell_;
    out.cost_from_previous = out.cost;
    if (previous_inside) {
      const std::uint16_t c = s.cost[index(px - ox_, py - oy_)];
      if (c != kUnreached) {
        out.cost_from_previous = T(c) * cell_;
      }
    }
    out.detour = !line_free(position, goal, s);  // (stops at the map's edge)
    out.direction = way_direction(position, lrx, lry, lookahead, s);
    return out;
  }

 private:
  static constexpr std::uint16_t kUnreached = std::numeric_limits<std::uint16_t>::max();
  static constexpr std::uint8_t kWall = 2;      // occupied
  static constexpr std::uint8_t kInflated = 1;  // within the inflation of an occupied cell

  static std::size_t index(int lx, int ly) noexcept {
    return static_cast<std::size_t>(ly) * Cells + static_cast<std::size_t>(lx);
  }

  static int ring(int i) noexcept { return ((i % Cells) + Cells) % Cells; }

  bool to_cell(const Vec2<T>& p, int& ix, int& iy) const noexcept {
    // far beyond any map: a pose this large is an error, and the cell index would overflow
    constexpr T kLimit = T(1e8);
    const T fx = std::floor(p.x() / cell_);
    const T fy = std::floor(p.y() / cell_);
    if (!(std::abs(fx) < kLimit && std::abs(fy) < kLimit)) {
      return false;
    }
    ix = static_cast<int>(fx);
    iy = static_cast<int>(fy);
    return true;
  }

  bool inside(int ix, int iy) const noexcept {
    return placed_ && ix >= ox_ && ix < ox_ + Cells && iy >= oy_ && iy < oy_ + Cells;
  }

  std::int8_t& at(int ix, int iy) noexcept { return cells_[index(ring(ix), ring(iy))]; }

  std::int8_t at(int ix, int iy) const noexcept { return cells_[index(ring(ix), ring(iy))]; }

  void scroll_to(int ix, int iy) noexcept {
    const int nx = ix - Cells / 2;
    const int ny = iy - Cells / 2;
    if (!placed_) {
      cells_.fill(0);
      ox_ = nx;
      oy_ = ny;
      placed_ = true;
      return;
    }
    scroll_axis(nx, ox_, true);
    scroll_axis(ny, oy_, false);
  }

  // Moves the map's first column (`columns`) or row to `to` once it is more than Cells/8 off:
  // the lines that enter share their ring slots with the ones that leave, and are cleared.
  void scroll_axis(int to, int& origin, bool columns) noexcept {
    if (std::abs(to - origin) <= Cells / 8) {
      return;
    }
    const int lo = to > origin ? std::max(origin + Cells, to) : to;
    const int hi = to > origin ? to + Cells : std::min(to + Cells, origin);
    for (int line = lo; line < hi && line < lo + Cells; ++line) {
      const int c = ring(line);
      for (int k = 0; k < Cells; ++k) {
        cells_[columns ? index(c, k) : index(k, c)] = 0;
      }
    }
    origin = to;
  }

  // Amanatides-Woo traversal of the map's cells from (x0, y0) along the unit (dx, dy) for
  // `len` (cell units), calling visit(ix, iy) on each; stops at the map's edge or where visit
  // returns false (then returns false).
  template <class Visit>
  bool walk(T x0, T y0, T dx, T dy, T len, Visit&& visit) const noexcept {
    int i = static_cast<int>(std::floor(x0));
    int j = static_cast<int>(std::floor(y0));
    const int sx = dx > T(0) ? 1 : -1;
    const int sy = dy > T(0) ? 1 : -1;
    constexpr T kInf = std::numeric_limits<T>::infinity();
    const T adx = std::abs(dx);
    const T ady = std::abs(dy);
    T tx = adx > T(0) ? (dx > T(0) ? T(i + 1) - x0 : x0 - T(i)) / adx : kInf;
    T ty = ady > T(0) ? (dy > T(0) ? T(j + 1) - y0 : y0 - T(j)) / ady : kInf;
    const T step_x = adx > T(0) ? T(1) / adx : kInf;
    const T step_y = ady > T(0) ? T(1) / ady : kInf;
    T t = T(0);
    while (t < len && inside(i, j)) {
      if (!visit(i, j)) {
        return false;
      }
      if (tx < ty) {
        t = tx;
        tx += step_x;
        i += sx;
      } else {
        t = ty;
        ty += step_y;
        j += sy;
      }
    }
    return true;
  }

  void trace_free(T x0, T y0, T dx, T dy, T len) noexcept {
    if (!(len > T(0))) {
      return;
    }
    (void)walk(x0, y0, dx, dy, len, [this](int i, int j) {
      std::int8_t& c = at(i, j);
      c = static_cast<std::int8_t>(std::max<int>(kMin, c - kFree));
      return true;
    });
  }

  // s.blocked: kWall on occupied cells, kInflated within `inflation` of one, except within
  // it of the robot and of the goal (there only walls block)
  void inflate(T inflation, int lrx, int lry, bool goal_inside, int lgx, int lgy,
               Scratch& s) const noexcept {
    s.blocked.fill(0);
    const T rc = std::max(T(0), inflation / cell_);
    const int reach = static_cast<int>(std::ceil(rc));
    const T r2 = rc * rc;
    const int col0 = ring(ox_);
    for (int ly = 0; ly < Cells; ++ly) {
      const std::int8_t* row = &cells_[index(0, ring(oy_ + ly))];
      for (int lx = 0, col = col0; lx < Cells; ++lx, col = col + 1 == Cells ? 0 : col + 1) {
        if (row[col] < kOccupied) {
          continue;
        }
        s.blocked[index(lx, ly)] = kWall;
        for (int dy = -reach; dy <= reach; ++dy) {
          for (int dx = -reach; dx <= reach; ++dx) {
            const int x = lx + dx;
            const int y = ly + dy;
            if (x < 0 || y < 0 || x >= Cells || y >= Cells || T(dx * dx + dy * dy) >= r2) {
              continue;
            }
            std::uint8_t& b = s.blocked[index(x, y)];
            b = std::max(b, kInflated);
          }
        }
      }
    }
    // the neighbourhood of a robot or goal within inflation of a wall: only walls block there
    auto open = [&](int cx, int cy) {
      for (int y = std::max(0, cy - reach); y <= std::min(Cells - 1, cy + reach); ++y) {
        for (int x = std::max(0, cx - reach); x <= std::min(Cells - 1, cx + reach); ++x) {
          std::uint8_t& b = s.blocked[index(x, y)];
          if (b == kInflated) {
            b = 0;
          }
        }
      }
    };
    if (s.blocked[index(lrx, lry)] == kInflated) {
      open(lrx, lry);
    }
    if (goal_inside && s.blocked[index(lgx, lgy)] == kInflated) {
      open(lgx, lgy);
    }
  }

  // Unit-cost 4-connected wavefront from the goal cell, or from every open edge cell seeded
  // with its straight distance to the goal in cells (sorted, each entering the queue when the
  // front reaches its cost, so every cell is queued once and the costs are exact).
  // (the cells the guide reads: the robot's, the previous position's, and those around the way
  // down from the robot, all within 2 of the larger of the first two: once those are settled
  // the rest of the map is not needed)
  void wavefront(const Vec2<T>& goal, bool goal_inside, int lgx, int lgy, std::size_t robot,
                 std::size_t previous, Scratch& s) const noexcept {
    s.cost.fill(kUnreached);
    int head = 0;
    int tail = 0;
    if (goal_inside) {
      if (s.blocked[index(lgx, lgy)] != kWall) {
        s.cost[index(lgx, lgy)] = 0;
        s.queue[static_cast<std::size_t>(tail++)] = static_cast<std::uint16_t>(index(lgx, lgy));
      }
      expand(s, head, tail, nullptr, 0, robot, previous);
      return;
    }
    // edge seeds, (cost << 16) | cell, sorted by cost: on the stack (4 (Cells - 1) words)
    constexpr int kEdge = 4 * (Cells - 1);
    std::array<std::uint32_t, kEdge> seeds{};
    int n = 0;
    for (int k = 0; k < kEdge; ++k) {
      int lx = 0;
      int ly = 0;
      edge_cell(k, lx, ly);
      if (s.blocked[index(lx, ly)] != 0) {
        continue;
      }
      const Vec2<T> c((T(ox_ + lx) + T(0.5)) * cell_, (T(oy_ + ly) + T(0.5)) * cell_);
      const T d = std::min(T(30000), (goal - c).norm() / cell_);
      seeds[static_cast<std::size_t>(n++)] = (static_cast<std::uint32_t>(std::lround(d)) << 16) |
                                             static_cast<std::uint32_t>(index(lx, ly));
    }
    std::sort(seeds.begin(), seeds.begin() + n);
    expand(s, head, tail, seeds.data(), n, robot, previous);
  }

  static void edge_cell(int k, int& lx, int& ly) noexcept {
    constexpr int kSide = Cells - 1;
    if (k < kSide) {
      lx = k;
      ly = 0;
    } else if (k < 2 * kSide) {
      lx = kSide;
      ly = k - kSide;
    } else if (k < 3 * kSide) {
      lx = kSide - (k - 2 * kSide);
      ly = kSide;
    } else {
      lx = 0;
      ly = kSide - (k - 3 * kSide);
    }
  }

  static void expand(Scratch& s, int head, int tail, const std::uint32_t* seeds, int n,
                     std::size_t robot, std::size_t previous) noexcept {
    int next = 0;
    std::uint16_t limit = kUnreached;
    auto seed_cost = [&](int k) {
      return static_cast<std::uint16_t>(seeds[k] >> 16);
    };
    auto push_seed = [&](int k) {
      const auto i = static_cast<std::size_t>(seeds[k] & 0xffffu);
      if (s.cost[i] > seed_cost(k)) {
        s.cost[i] = seed_cost(k);
        s.queue[static_cast<std::size_t>(tail++)] = static_cast<std::uint16_t>(i);
      }
    };
    for (;;) {
      if (head == tail) {
        if (next >= n) {
          return;
        }
        const std::uint16_t c = seed_cost(next);
        while (next < n && seed_cost(next) <= c) {
          push_seed(next++);
        }
        continue;
      }
      const std::size_t u = s.queue[static_cast<std::size_t>(head)];
      const std::uint16_t cu = s.cost[u];
      if (cu >= kUnreached - 1) {
        return;  // (a way longer than a uint16 counts: never on a map below 256 cells a side)
      }
      if (limit == kUnreached && s.cost[robot] != kUnreached && s.cost[previous] != kUnreached) {
        limit = static_cast<std::uint16_t>(
            std::min<int>(kUnreached - 1, std::max(s.cost[robot], s.cost[previous]) + 2));
      }
      if (cu > limit) {
        return;
      }
      while (next < n && seed_cost(next) <= cu + 1) {
        push_seed(next++);
      }
      ++head;
      const int ux = static_cast<int>(u % Cells);
      const int uy = static_cast<int>(u / Cells);
      const auto cv = static_cast<std::uint16_t>(cu + 1);
      auto visit = [&](int x, int y) {
        if (x < 0 || y < 0 || x >= Cells || y >= Cells) {
          return;
        }
        const std::size_t v = index(x, y);
        if (s.blocked[v] == 0 && s.cost[v] > cv) {
          s.cost[v] = cv;
          s.queue[static_cast<std::size_t>(tail++)] = static_cast<std::uint16_t>(v);
        }
      };
      visit(ux + 1, uy);
      visit(ux - 1, uy);
      visit(ux, uy + 1);
      visit(ux, uy - 1);
    }
  }

  // No blocked cell on the straight segment (world) between two points on the map.
  bool line_free(const Vec2<T>& a, const Vec2<T>& b, const Scratch& s) const noexcept {
    const Vec2<T> d = b - a;
    const T n = d.norm();
    if (!(n > T(0))) {
      return true;
    }
    return walk(a.x() / cell_, a.y() / cell_, d.x() / n, d.y() / n, n / cell_, [&](int i, int j) {
      return s.blocked[index(i - ox_, j - oy_)] == 0;
    });
  }

  // Descends the wavefront from the robot's cell (8 neighbours; a diagonal only between two
  // open ones) for `lookahead`, and points at the farthest cell of that way in straight view.
  Vec2<T> way_direction(const Vec2<T>& position, int lx, int ly, T lookahead,
                        const Scratch& s) const noexcept {
    const int steps = std::max(1, static_cast<int>(lookahead / cell_));
    Vec2<T> best = position;
    Vec2<T> first = position;
    bool have = false;
    int x = lx;
    int y = ly;
    for (int k = 0; k < steps; ++k) {
      std::uint16_t c = s.cost[index(x, y)];
      if (c == 0) {
        break;
      }
      int bx = -1;
      int by = -1;
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const int nx = x + dx;
          const int ny = y + dy;
          if ((dx == 0 && dy == 0) || nx < 0 || ny < 0 || nx >= Cells || ny >= Cells) {
            continue;
          }
          if (dx != 0 && dy != 0 &&
              (s.cost[index(x + dx, y)] == kUnreached || s.cost[index(x, y + dy)] == kUnreached)) {
            continue;
          }
          const std::uint16_t cn = s.cost[index(nx, ny)];
          if (cn < c) {
            c = cn;
            bx = nx;
            by = ny;
          }
        }
      }
      if (bx < 0) {
        break;
      }
      x = bx;
      y = by;
      const Vec2<T> centre((T(ox_ + x) + T(0.5)) * cell_, (T(oy_ + y) + T(0.5)) * cell_);
      if (k == 0) {
        first = centre;
      }
      if (!line_free(position, centre, s)) {
        break;
      }
      best = centre;
      have = true;
    }
    if (!have) {
      // not even the way's first cell in straight view (a wall's corner cell between): it
      // still says where to go
      best = first;
      have = first != position;
    }
    const Vec2<T> d = best - position;
    return have && d.norm() > T(0) ? Vec2<T>(d / d.norm()) : Vec2<T>::Zero();
  }

  T cell_ = T(0.1);
  bool placed_ = false;
  int ox_ = 0;  // world cell index of the map's first column
  int oy_ = 0;  // ... and first row
  std::array<std::int8_t, static_cast<std::size_t>(Cells) * Cells> cells_{};
};

}  // namespace vpf
