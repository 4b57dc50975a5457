// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// Internal: optimal reciprocal collision avoidance (van den Berg, Guy, Lin & Manocha 2011), the
/// baseline that GoalController runs for Params::method = kOrca (issue #23). Not API: may change
/// without notice.
///
/// Every tick the robot picks the holonomic velocity nearest its preferred one (toward the goal
/// at v_max, slowed near it by the VP attraction's 1 - exp(-rho_G / rho_GR)) that lies in every
/// ORCA half-plane and within that speed:
/// - one per neighbour the robot was told of (Neighbours: its radio's table), from the velocity
///   obstacle truncated at orca_horizon; each robot takes half of the change (reciprocity), all
///   of it against a neighbour that stands (slower than est_v_threshold: a parked or waiting
///   robot does not take its half);
/// - one per 10-degree sector of the scan, from its nearest return within reach that is not a
///   return of a listed neighbour, as a point obstacle that does not move, truncated at
///   orca_horizon_static (the robot takes all of the change). A scan without labels gives every
///   return as a point obstacle: the robot then also avoids its neighbours alone.
/// The linear program is the paper's (incremental, §5.2): when no velocity satisfies every
/// half-plane, the one that violates the robots' half-planes least is taken while the static
/// ones are kept. Standing still satisfies every static half-plane (a return already within
/// the margin gives the half-plane of not coming closer), so they can always be kept.
/// The differential drive tracks the holonomic velocity (the second of the two options,
/// not Alonso-Mora et al.'s 2010 constrained set): v is its projection on the heading and omega
/// turns the robot toward it with the VP heading law (map_resultant). The tracking error is
/// covered by orca_margin added to every radius, as Alonso-Mora et al. enlarge the radius by the
/// tracking error.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>

#include <vpf/config.hpp>
#include <vpf/detail/heading.hpp>
#include <vpf/detail/rays.hpp>
#include <vpf/neighbour_state.hpp>
#include <vpf/params.hpp>
#include <vpf/scan.hpp>
#include <vpf/step_info.hpp>
#include <vpf/types.hpp>

namespace vpf::detail {

inline constexpr int kOrcaSectors = 36;        ///< static point obstacles: one per 10 degrees
inline constexpr int kOrcaMaxNeighbours = 32;  ///< neighbours taken (the nearest)
inline constexpr int kOrcaMaxLines = kOrcaSectors + kOrcaMaxNeighbours;

/// The half-plane of velocities left of `direction` (unit) through `point` [m/s].
template <class T>
struct OrcaLine {
  Vec2<T> point{};
  Vec2<T> direction{};
};

/// Half-planes, the static ones first (the infeasible case keeps those).
template <class T>
struct OrcaLines {
  std::array<OrcaLine<T>, kOrcaMaxLines> line{};
  int count = 0;
  int static_count = 0;
};

template <class T>
T cross(const Vec2<T>& a, const Vec2<T>& b) noexcept {
  return a.x() * b.y() - a.y() * b.x();
}

/// The ORCA half-plane of a robot with velocity `v_self` against an object at `rel_pos` (its
/// centre minus the robot's) [m] with velocity `v_self - rel_vel`, their radii summing to
/// `r_sum` [m]: `share` (1/2 reciprocal, 1 alone) of the smallest change u of the relative
/// velocity that leaves the velocity obstacle truncated at `tau` [s]. Already overlapping, the
/// change that separates them within `dt` [s].
template <class T>
OrcaLine<T> orca_line(const Vec2<T>& rel_pos, const Vec2<T>& rel_vel, const Vec2<T>& v_self,
                      T r_sum, T tau, T dt, T share) noexcept {
  const T dist2 = rel_pos.squaredNorm();
  const T r2 = r_sum * r_sum;
  OrcaLine<T> line;
  Vec2<T> u;
  if (dist2 > r2) {
    const Vec2<T> w = rel_vel - rel_pos / tau;  // from the cut-off circle's centre
    const T w2 = w.squaredNorm();
    const T dot = w.dot(rel_pos);
    if (dot < T(0) && dot * dot > r2 * w2) {
      // nearest the cut-off circle (radius r_sum / tau)
      const T w_len = std::sqrt(w2);
      const Vec2<T> w_unit = w / w_len;
      line.direction = Vec2<T>(w_unit.y(), -w_unit.x());
      u = (r_sum / tau - w_len) * w_unit;
    } else {
      // nearest a leg of the cone
      const T leg = std::sqrt(dist2 - r2);
      const T px = rel_pos.x(), py = rel_pos.y();
      if (cross(rel_pos, w) > T(0)) {
        line.direction = Vec2<T>(px * leg - py * r_sum, px * r_sum + py * leg) / dist2;
      } else {
        line.direction = -Vec2<T>(px * leg + py * r_sum, -px * r_sum + py * leg) / dist2;
      }
      u = rel_vel.dot(line.direction) * line.direction - rel_vel;
    }
  } else {
    // overlapping: the cut-off circle of the time step
    const Vec2<T> w = rel_vel - rel_pos / dt;
    const T w_len = w.norm();
    const T pos_len = std::sqrt(dist2);
    const Vec2<T> w_unit = w_len > T(1e-9)     ? Vec2<T>(w / w_len)
                           : pos_len > T(1e-9) ? Vec2<T>(-rel_pos / pos_len)
                                               : Vec2<T>(T(-1), T(0));
    line.direction = Vec2<T>(w_unit.y(), -w_unit.x());
    u = (r_sum / dt - w_len) * w_unit;
  }
  line.point = v_self + share * u;
  return line;
}

/// How far `x` lies on the wrong side of `line` (> 0: outside the half-plane).
template <class T>
T orca_violation(const OrcaLine<T>& line, const Vec2<T>& x) noexcept {
  return cross(line.direction, Vec2<T>(line.point - x));
}

/// The paper's one-dimensional program on line `k` within the speed circle `radius` and the
/// half-planes before it: the point nearest `target` (or farthest along `target`, a unit
/// vector, with `along`). False when none exists (`result` untouched).
template <class T, std::size_t N>
bool orca_lp1(const std::array<OrcaLine<T>, N>& lines, int k, T radius, const Vec2<T>& target,
              bool along, Vec2<T>& result) noexcept {
  const OrcaLine<T>& l = lines[static_cast<std::size_t>(k)];
  const T dot = l.point.dot(l.direction);
  const T disc = dot * dot + radius * radius - l.point.squaredNorm();
  if (disc < T(0)) {
    return false;  // the line misses the speed circle
  }
  const T root = std::sqrt(disc);
  T t_left = -dot - root, t_right = -dot + root;
  for (int i = 0; i < k; ++i) {
    const OrcaLine<T>& o = lines[static_cast<std::size_t>(i)];
    const T den = cross(l.direction, o.direction);
    const T num = cross(o.direction, Vec2<T>(l.point - o.point));
    if (std::abs(den) <= T(1e-9)) {
      if (num < T(0)) {
        return false;  // parallel, and line k lies outside half-plane i
      }
      continue;
    }
    const T t = num / den;
    if (den >= T(0)) {
      t_right = std::min(t_right, t);
    } else {
      t_left = std::max(t_left, t);
    }
    if (t_left > t_right) {
      return false;
    }
  }
  T t;
  if (along) {
    t = target.dot(l.direction) > T(0) ? t_right : t_left;
  } else {
    t = clamp(l.direction.dot(Vec2<T>(target - l.point)), t_left, t_right);
  }
  result = l.point + t * l.direction;
  return true;
}

/// The paper's two-dimensional program over the first `count` lines: `result` is the velocity
/// within `radius` nearest `target` (or farthest along the unit `target`, with `along`) that
/// satisfies them. Returns `count`, or the index of the first line it could not satisfy
/// (`result` is then the best for the lines before it).
template <class T, std::size_t N>
int orca_lp2(const std::array<OrcaLine<T>, N>& lines, int count, T radius, const Vec2<T>& target,
             bool along, Vec2<T>& result) noexcept {
  if (along) {
    result = radius * target;
  } else if (target.squaredNorm() > radius * radius) {
    result = radius * target.normalized();
  } else {
    result = target;
  }
  for (int i = 0; i < count; ++i) {
    if (orca_violation(lines[static_cast<std::size_t>(i)], result) > T(0)) {
      const Vec2<T> kept = result;
      if (!orca_lp1(lines, i, radius, target, along, result)) {
        result = kept;
        return i;
      }
    }
  }
  return count;
}

/// The paper's three-dimensional program for the infeasible case: from line `first` on, the
/// velocity that minimises the largest violation of the robots' half-planes while it satisfies
/// the static ones (the first `static_count`).
template <class T>
void orca_lp3(const OrcaLines<T>& in, int first, T radius, Vec2<T>& result) noexcept {
  T distance = T(0);
  std::array<OrcaLine<T>, kOrcaMaxLines> projected{};
  for (int i = first; i < in.count; ++i) {
    const OrcaLine<T>& li = in.line[static_cast<std::size_t>(i)];
    if (!(orca_violation(li, result) > distance)) {
      continue;
    }
    int n = 0;
    for (int j = 0; j < in.static_count; ++j) {
      projected[static_cast<std::size_t>(n++)] = in.line[static_cast<std::size_t>(j)];
    }
    for (int j = in.static_count; j < i; ++j) {
      const OrcaLine<T>& lj = in.line[static_cast<std::size_t>(j)];
      OrcaLine<T> l;
      const T det = cross(li.direction, lj.direction);
      if (std::abs(det) <= T(1e-9)) {
        if (li.direction.dot(lj.direction) > T(0)) {
          continue;  // the same direction: line j adds nothing
        }
        l.point = T(0.5) * (li.point + lj.point);
      } else {
        l.point =
            li.point + (cross(lj.direction, Vec2<T>(li.point - lj.point)) / det) * li.direction;
      }
      const Vec2<T> dir = lj.direction - li.direction;
      const T len = dir.norm();
      if (!(len > T(1e-12))) {
        continue;
      }
      l.direction = dir / len;
      projected[static_cast<std::size_t>(n++)] = l;
    }
    const Vec2<T> kept = result;
    if (orca_lp2(projected, n, radius, Vec2<T>(-li.direction.y(), li.direction.x()), true, result) <
        n) {
      result = kept;  // rounding only: the program has a solution in principle
    }
    distance = orca_violation(li, result);
  }
}

/// The velocity within `radius` nearest `preferred` that satisfies the half-planes, or the
/// least bad one (orca_lp3).
template <class T>
Vec2<T> orca_velocity(const OrcaLines<T>& lines, T radius, const Vec2<T>& preferred) noexcept {
  Vec2<T> result = Vec2<T>::Zero();
  const int failed = orca_lp2(lines.line, lines.count, radius, preferred, false, result);
  if (failed < lines.count) {
    orca_lp3(lines, failed, radius, result);
  }
  return result;
}

/// The neighbours ORCA takes: those whose velocity obstacle can matter within orca_horizon,
/// the nearest kOrcaMaxNeighbours of them.
template <class T>
struct OrcaNeighbours {
  std::array<NeighbourState<T>, kOrcaMaxNeighbours> item{};
  std::array<T, kOrcaMaxNeighbours> dist2{};
  int count = 0;

  void collect(const Vec2<T>& self, T self_radius, T reach_speed, const Neighbours<T>& in,
               const Params<T>& p) noexcept {
    count = 0;
    const int n = in.items == nullptr || in.count < 0 ? 0 : in.count;
    for (int i = 0; i < n; ++i) {
      NeighbourState<T> s = in.items[i];
      if (!s.position.allFinite() || !s.velocity.allFinite() || !std::isfinite(s.radius)) {
        continue;
      }
      if (!(s.radius > T(0))) {
        s.radius = p.radius;
      }
      const T reach = (reach_speed + s.velocity.norm()) * p.orca_horizon + self_radius + s.radius +
                      T(2) * p.orca_margin;
      const T d2 = (s.position - self).squaredNorm();
      if (!(d2 < reach * reach)) {
        continue;
      }
      int at = count;
      if (count == kOrcaMaxNeighbours) {
        at = static_cast<int>(std::max_element(dist2.begin(), dist2.end()) - dist2.begin());
        if (!(d2 < dist2[static_cast<std::size_t>(at)])) {
          continue;
        }
      } else {
        ++count;
      }
      item[static_cast<std::size_t>(at)] = s;
      dist2[static_cast<std::size_t>(at)] = d2;
    }
  }

  bool has(std::int32_t id) const noexcept {
    for (int i = 0; i < count; ++i) {
      if (item[static_cast<std::size_t>(i)].id == id) {
        return true;
      }
    }
    return false;
  }
};

/// One ORCA command toward `goal` (world frame) from `last` (the command given last: the
/// velocity the robot has, as its neighbours are told of it). `neighbours` are in the frame of
/// `pose`. Sets `mode` to kAvoid while a half-plane moves the velocity off the preferred one.
/// `chosen`, when given, receives the holonomic velocity picked [m/s].
template <class T, int N>
Command<T> orca_command(const Pose2<T>& pose, const Vec2<T>& goal, const RayScan<T, N>& scan,
                        const Neighbours<T>& neighbours, const Command<T>& last, const Params<T>& p,
                        Mode& mode, Vec2<T>* chosen = nullptr) noexcept {
  const Vec2<T> self = pose.position();
  const Vec2<T> d = goal - self;
  const T rho_g = d.norm();
  const T v_cap = goal_speed(p, rho_g);
  const Vec2<T> preferred = rho_g > T(0) ? Vec2<T>(v_cap / rho_g * d) : Vec2<T>::Zero();
  const Vec2<T> v_self = last.v * unit(pose.theta);
  const T dt = p.control_period;
  OrcaNeighbours<T> near;
  near.collect(self, p.radius, p.v_max, neighbours, p);
  OrcaLines<T> lines;
  // static: the nearest return of each sector that is no listed neighbour's
  const T r_static = p.radius + p.c_stop + p.orca_margin;
  const T reach = p.v_max * p.orca_horizon_static + r_static;
  std::array<T, kOrcaSectors> nearest{};
  nearest.fill(std::numeric_limits<T>::infinity());
  std::array<T, kOrcaSectors> bearing{};
  const T sector = T(2) * kPi<T> / T(kOrcaSectors);
  for (int k = 0; k < scan.count; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    T r;
    bool has_return;
    if (!ray_range(scan, k, r, has_return) || !has_return || !(r < reach) ||
        (scan.hit[ku] == HitClass::kRobot && near.has(scan.robot_id[ku]))) {
      continue;
    }
    const T a = wrap(scan.angle[ku]);
    const auto s = static_cast<std::size_t>(
        std::min(kOrcaSectors - 1, std::max(0, static_cast<int>((a + kPi<T>) / sector))));
    if (r < nearest[s]) {
      nearest[s] = r;
      bearing[s] = a;
    }
  }
  for (int s = 0; s < kOrcaSectors; ++s) {
    const auto su = static_cast<std::size_t>(s);
    if (nearest[su] < reach) {
      const Vec2<T> e = unit(pose.theta + bearing[su]);
      const Vec2<T> rel = nearest[su] * e;
      // already within the margin: come no closer (the half-plane through 0 that faces away
      // from it). The overlap rule of orca_line would ask for an escape of (r - d) / dt, more
      // than the robot's speed, and that infeasible static line made the program drop every
      // half-plane after it, the neighbours' too. This way 0 satisfies every static line.
      lines.line[static_cast<std::size_t>(lines.count++)] =
          nearest[su] <= r_static
              ? OrcaLine<T>{Vec2<T>::Zero(), perp(e)}
              : orca_line(rel, v_self, v_self, r_static, p.orca_horizon_static, dt, T(1));
    }
  }
  lines.static_count = lines.count;
  for (int i = 0; i < near.count; ++i) {
    const NeighbourState<T>& s = near.item[static_cast<std::size_t>(i)];
    const T share = s.velocity.norm() < p.est_v_threshold ? T(1) : T(0.5);
    lines.line[static_cast<std::size_t>(lines.count++)] =
        orca_line(Vec2<T>(s.position - self), Vec2<T>(v_self - s.velocity), v_self,
                  p.radius + s.radius + T(2) * p.orca_margin, p.orca_horizon, dt, share);
  }
  const Vec2<T> u = orca_velocity(lines, v_cap, preferred);
  if (chosen != nullptr) {
    *chosen = u;
  }
  if ((u - preferred).norm() > T(1e-3) * p.v_max) {
    mode = Mode::kAvoid;
  }
  // the heading the command will meet, as the VP law takes it (the turn in flight)
  const T theta = wrap(pose.theta + last.omega * p.command_latency);
  return map_resultant(u, theta, p);
}

}  // namespace vpf::detail
