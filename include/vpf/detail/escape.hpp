// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// Internal: the trap-escape ("circulation") mode of the goal controller (method.md §2.7):
/// trap detection from missing progress over T_p, boundary following with one hand per
/// episode, leaving when the goal is closer than the hit point and the way is free, and the
/// episode's own failure checks (Bug2's loop check, the no-progress stall, T_circ). Not API:
/// may change without notice.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>

#include <vpf/config.hpp>
#include <vpf/detail/obstacles.hpp>
#include <vpf/detail/rays.hpp>
#include <vpf/params.hpp>
#include <vpf/scan.hpp>
#include <vpf/step_info.hpp>
#include <vpf/types.hpp>

namespace vpf::detail {

/// The ray nearest the goal bearing has no return, or more clearance than the goal needs
/// (the free-way condition for leaving circulation, §2.7). `g`: unit goal direction (world).
template <class T, int N>
bool goal_ray_free(const Pose2<T>& pose, const Vec2<T>& g, T rho_g, const RayScan<T, N>& scan,
                   const Params<T>& p) noexcept {
  const T bearing = wrap(std::atan2(g.y(), g.x()) - pose.theta);
  int best = -1;
  T best_d = std::numeric_limits<T>::infinity();
  for (int k = 0; k < scan.count; ++k) {
    const T dd = std::abs(wrap(scan.angle[static_cast<std::size_t>(k)] - bearing));
    if (dd < best_d) {
      best_d = dd;
      best = k;
    }
  }
  if (best < 0) {
    return true;
  }
  T r;
  bool has_return;
  if (!ray_range(scan, best, r, has_return)) {
    return false;
  }
  return !has_return || (r - p.radius) > std::min(rho_g, p.rho_or);
}

/// How far the robot can drive straight toward the goal before a disc of radius + c_ref meets
/// a return of this scan [m] (range_max - radius when nothing is in the way; 0 when a ray is
/// invalid). The visibility half of the leave rule: from the wall the robot sees the way to
/// the goal free and drives there (docs/method-extensions.md). `dir`: the rays' directions in
/// the robot frame (RayDirections::of(scan)).
template <class T, int N>
T goal_corridor_reach(const Pose2<T>& pose, const Vec2<T>& g, const RayScan<T, N>& scan,
                      const Vec2<T>* dir, const Params<T>& p) noexcept {
  const Vec2<T> d = unit(wrap(std::atan2(g.y(), g.x()) - pose.theta));
  const T half = p.radius + p.c_ref;
  T reach = scan.range_max - p.radius;
  for (int k = 0; k < scan.count; ++k) {
    T r;
    bool has_return;
    if (!ray_range(scan, k, r, has_return)) {
      return T(0);
    }
    if (!has_return) {
      continue;
    }
    const Vec2<T> q = r * dir[k];
    const T along = q.dot(d);
    const T lateral = std::abs(d.x() * q.y() - d.y() * q.x());
    // sqrt(half^2 - lateral^2) <= half (sqrt(fl(half^2)) is half): where along - half is no
    // nearer than the reach so far, the exact term is not either, and needs no root
    if (along > T(0) && lateral < half && along - half < reach) {
      reach = std::min(reach, along - std::sqrt(half * half - lateral * lateral));
    }
  }
  return std::max(T(0), reach);
}

/// Trap detection and circulation state of one goal controller (§2.7). The progress history
/// is a ring of the last T_p/T_c ticks, at most MaxHistory; breadcrumbs of the episode's path
/// are kept at a spacing that doubles when full (bounded memory, any path length).
template <class T, int MaxRays, int MaxClusters, int MaxHistory>
class TrapEscape {
  using Field = ClusterSet<T>;

 public:
  /// Sets the progress window in ticks, 1..MaxHistory (T_p / T_c); takes effect with reset().
  void set_history_len(int len) noexcept { history_len_ = len; }

  /// Forgets the trap history and the circulation state (episodes, hand, hit point).
  void reset() noexcept {
    history_count_ = 0;
    history_head_ = 0;
    circulating_ = false;
    circulation_time_ = T(0);
    held_ = T(0);
    d_hit_ = T(0);
    last_tangent_ = Vec2<T>::Zero();
    hand_ = 1;
    episodes_ = 0;
    hit_point_ = Vec2<T>::Zero();
    end_point_ = Vec2<T>::Zero();
    hand_failed_ = false;
    margin_ = T(0);
    stall_point_ = Vec2<T>::Zero();
    stall_time_ = T(0);
    stalls_ = 0;
    last_position_ = Vec2<T>::Zero();
    path_ = T(0);
    crumbs_ = 0;
    crumb_spacing_ = T(0);
  }

  /// One tick (§2.7): detects a trap from missing progress, then follows the boundary until
  /// the goal is closer than where the trap was hit and the way to it is free. Returns true
  /// while circulating, with the attraction `a` and obstacle term `o` replaced. `g`, `rho_g`,
  /// `f_g`: goal direction, distance and slow-down of this tick; `field`, `obs`: the obstacle
  /// clusters and term of this tick; `traffic`: a robot ahead holds this one back; `info`: the
  /// episode count, the failure flag and the static clearance of the step. `to_go`: the
  /// distance whose shrinking is progress (rho_g, or the memory mode's way along its map);
  /// `way`: the memory mode's direction round what it has seen (zero: none), which picks a
  /// new episode's hand; `dir`: unit(scan.angle[k]) (RayDirections::of).
  bool update(const Pose2<T>& pose, const Vec2<T>& g, T rho_g, T to_go, const Vec2<T>& way, T f_g,
              const RayScan<T, MaxRays>& scan, const Field& field, const ObstacleTerm<T>& obs,
              bool traffic, T dt, const Params<T>& p, StepInfo<T>& info, Vec2<T>& a, Vec2<T>& o,
              const Vec2<T>* dir) noexcept {
    // ticks spent behind another robot are left out of the progress window: in a crowd the
    // missing progress is a queue, and boundary following around a station lined with
    // parked robots only blocks the queue further (the robot term is what resolves it)
    if (!traffic) {
      push_history(to_go, p.v_max * (T(1) - f_g) * dt);
    }
    if (!circulating_ && !traffic && field.engaged() && rho_g > p.rho_gr &&
        history_count_ == history_len_) {
      const T progress = oldest_rho() - to_go;
      if (progress < p.trap_progress * expected_sum()) {
        start_episode(pose, rho_g, way, field, obs, p, info);
      }
    }
    if (!circulating_) {
      return false;
    }
    circulation_time_ += dt;
    // held by traffic (§3.3) without a break for traffic_exit_time: a crowd holds the robot,
    // not a trap. Boundary following round robots that stand a moment and move on found no
    // boundary to leave: in warehouse_1000's jams such episodes turned on the spot until
    // T_circ, and the robots ended where they stood, as obstacles. The episode ends, not
    // failed (the hand is not to blame), and trap detection starts afresh, paused in traffic.
    held_ = traffic ? held_ + dt : T(0);
    if (p.traffic_exit_time > T(0) && held_ >= p.traffic_exit_time) {
      end_episode(pose, false);
      return false;
    }
    // leave where the goal is nearer than the hit point, or where the scan shows the whole
    // straight run to the goal free (Bug2's rule alone follows the walls of a room round for
    // good when its goal stands in the open middle, farther from every wall than the hit
    // point; a run that ends at a wall nearer the goal leads back into a U's bottom)
    // (cheapest test first: both scans of the rays run only where they can decide, and a goal
    // beyond the sensor's range is never in view)
    if (((rho_g < d_hit_ - margin_ || (rho_g <= scan.range_max - p.radius &&
                                       goal_corridor_reach(pose, g, scan, dir, p) >= rho_g)) &&
         goal_ray_free(pose, g, rho_g, scan, p)) ||
        circulation_time_ > p.circulation_timeout) {
      const bool timeout = circulation_time_ > p.circulation_timeout;
      if (timeout) {
        info.circulation_failed = true;
      }
      end_episode(pose, timeout);
      return false;
    }
    if (stalled(pose, dt, p)) {
      if (stalls_ == 1) {
        // standing at a gap it cannot pass: go back along the boundary with the other hand
        hand_ = static_cast<std::int8_t>(-hand_);
        last_tangent_ = -last_tangent_;
        crumbs_ = 0;
        crumb_spacing_ = p.loop_radius;
      } else {
        // stalled both ways: hand back to the reactive law
        end_episode(pose, true);
        return false;
      }
    }
    a = Vec2<T>::Zero();
    const int f = followed_cluster(field, obs);
    if (f >= 0) {
      // follow cluster f at clearance c_ref with the episode's hand; closer clusters on the
      // other side only push (a corridor narrower than 2 c_ref: both walls balance)
      const Cluster<T>& cl = field.cluster(f);
      const Vec2<T> t = hand_tangent(cl);
      Vec2<T> u = t + clamp(p.k_c * (p.c_ref - cl.clearance) / p.c_ref, T(-1), T(1)) * cl.normal;
      for (int c = 0; c < field.count(); ++c) {
        const Cluster<T>& other = field.cluster(c);
        if (c != f && other.clearance < p.c_ref) {
          u += std::min(T(1), p.k_c * (p.c_ref - other.clearance) / p.c_ref) * other.normal;
        }
      }
      o = p.v_max * u / std::max(T(1), u.norm());
      last_tangent_ = t;
      track_loop(pose, p);
    } else {
      // lost the wall: turn back toward the side it was on
      const Vec2<T> t = last_tangent_.norm() > T(0) ? last_tangent_ : g;
      o = T(0.5) * p.v_max * rotate(t, -T(hand_) * kPi<T> / T(4));
      track_loop(pose, p);
    }
    // turned back at a stall and still closer than c_stop to anything (not only ahead): creep,
    // as the safety layer does ahead. Its sector misses obstacles beside the robot, and the
    // turn at the tight spot swings the robot's side into them.
    if (stalls_ > 0 && info.clearance_static < p.c_stop) {
      o *= std::min(T(1), T(0.1) * p.v_max / std::max(o.norm(), std::numeric_limits<T>::min()));
    }
    return true;
  }

 private:
  void start_episode(const Pose2<T>& pose, T rho_g, const Vec2<T>& way, const Field& field,
                     const ObstacleTerm<T>& obs, const Params<T>& p, StepInfo<T>& info) noexcept {
    circulating_ = true;
    d_hit_ = rho_g;
    circulation_time_ = T(0);
    held_ = T(0);
    ++info.circulation_episodes;
    // one hand for the whole episode, the closest cluster's latched (goal-side) one: following
    // the closest cluster with its own sign hops between clusters of a pocket whose signs
    // differ and loops in the free space between them (method.md §7). Trapped again where
    // the last episode began: that hand did not get out, take the other (Bug2's switch).
    // Trapped again where the last one left (it ended next to an obstacle whose own latched
    // sign sends the robot back): the same boundary goes on, keep the hand and the hit point,
    // else the episodes alternate between mirrored corners.
    const Vec2<T> x = pose.position();
    const bool again = episodes_ > 0 && (x - hit_point_).norm() < p.rho_or;
    const bool goes_on = episodes_ > 0 && !hand_failed_ && (x - end_point_).norm() < p.loop_radius;
    if (again) {
      hand_ = static_cast<std::int8_t>(-hand_);
    } else if (!goes_on) {
      hand_ = obs.closest >= 0 ? field.cluster(obs.closest).sign : std::int8_t{1};
      // the memory's way round what the robot has seen decides the side, where it has one
      if (obs.closest >= 0 && way.squaredNorm() > T(0)) {
        hand_ = perp(field.cluster(obs.closest).normal).dot(way) >= T(0) ? std::int8_t{1}
                                                                         : std::int8_t{-1};
      }
    }
    ++episodes_;
    if (!goes_on || again) {
      hit_point_ = x;
    }
    // ... and go on further before leaving again: there the reactive law turned back
    margin_ = goes_on && !again ? T(2) * std::max(margin_, p.leave_margin) : p.leave_margin;
    stall_point_ = x;
    stall_time_ = T(0);
    stalls_ = 0;
    last_tangent_ = unit(pose.theta);
    last_position_ = x;
    path_ = T(0);
    crumbs_ = 0;
    crumb_spacing_ = p.loop_radius;
  }

  // Ends the episode; `failed`: its hand did not get out (loop, stall, timeout).
  void end_episode(const Pose2<T>& pose, bool failed) noexcept {
    circulating_ = false;
    history_count_ = 0;
    history_head_ = 0;
    end_point_ = pose.position();
    hand_failed_ = failed;
  }

  // No-progress check: the loop check only sees the robot come back onto its path, and trap
  // detection is paused, so a robot the boundary follower holds still (a gap narrower than
  // it can pass, both walls pushing) would wait until T_circ. True once per stall_time spent
  // within c_ref of one point; counts the stalls of this episode.
  bool stalled(const Pose2<T>& pose, T dt, const Params<T>& p) noexcept {
    if (!(p.stall_time > T(0))) {
      return false;
    }
    const Vec2<T> x = pose.position();
    if ((x - stall_point_).norm() > p.c_ref) {
      stall_point_ = x;
      stall_time_ = T(0);
      return false;
    }
    stall_time_ += dt;
    if (stall_time_ <= p.stall_time) {
      return false;
    }
    stall_time_ = T(0);
    ++stalls_;
    return true;
  }

  Vec2<T> hand_tangent(const Cluster<T>& cl) const noexcept {
    return hand_ > 0 ? perp(cl.normal) : Vec2<T>(-perp(cl.normal));
  }

  // The closest cluster whose hand tangent does not send the robot back the way it came
  // (more than 120 degrees from the last tangent): with a fixed hand, the wall on the other
  // side of a corridor would reverse the robot every time it got closer than the followed
  // one. An inner corner (tangent turned 90 degrees) is taken. None such: the closest.
  int followed_cluster(const Field& field, const ObstacleTerm<T>& obs) const noexcept {
    int best = -1;
    T best_c = std::numeric_limits<T>::infinity();
    for (int c = 0; c < field.count(); ++c) {
      const Cluster<T>& cl = field.cluster(c);
      if (hand_tangent(cl).dot(last_tangent_) > T(-0.5) && cl.clearance < best_c) {
        best_c = cl.clearance;
        best = c;
      }
    }
    return best >= 0 ? best : obs.closest;
  }

  // Bug2's loop check: back on the episode's own path, going the same way, the boundary this
  // hand follows closes on itself without a way out: the episode ends, and the next one (the
  // reactive law brings the robot back to the trap) takes the other hand.
  void track_loop(const Pose2<T>& pose, const Params<T>& p) noexcept {
    const Vec2<T> x = pose.position();
    const T step = (x - last_position_).norm();
    last_position_ = x;
    path_ += step;
    if (!(p.loop_radius > T(0))) {
      return;
    }
    for (int i = 0; i < crumbs_; ++i) {
      const auto iu = static_cast<std::size_t>(i);
      if (path_ - crumb_path_[iu] > T(8) * p.loop_radius &&
          (x - crumb_pos_[iu]).norm() < p.loop_radius &&
          crumb_dir_[iu].dot(last_tangent_) > T(0.5)) {
        end_episode(pose, true);
        return;
      }
    }
    if (crumbs_ == 0 ||
        path_ - crumb_path_[static_cast<std::size_t>(crumbs_ - 1)] >= crumb_spacing_) {
      if (crumbs_ == kCrumbs) {
        // full: keep every other one at twice the spacing (bounded memory, any path length)
        for (int i = 0; i < kCrumbs / 2; ++i) {
          const auto d = static_cast<std::size_t>(i);
          const auto src = static_cast<std::size_t>(2 * i);
          crumb_pos_[d] = crumb_pos_[src];
          crumb_dir_[d] = crumb_dir_[src];
          crumb_path_[d] = crumb_path_[src];
        }
        crumbs_ = kCrumbs / 2;
        crumb_spacing_ *= T(2);
      }
      const auto c = static_cast<std::size_t>(crumbs_);
      crumb_pos_[c] = x;
      crumb_dir_[c] = last_tangent_;
      crumb_path_[c] = path_;
      ++crumbs_;
    }
  }

  void push_history(T rho, T expected) noexcept {
    const auto head = static_cast<std::size_t>(history_head_);
    history_rho_[head] = rho;
    history_expected_[head] = expected;
    history_head_ = (history_head_ + 1) % history_len_;
    history_count_ = std::min(history_count_ + 1, history_len_);
  }

  T oldest_rho() const noexcept {
    // the ring is full when asked: the oldest entry is the one about to be overwritten
    return history_rho_[static_cast<std::size_t>(history_head_)];
  }

  T expected_sum() const noexcept {
    T s = T(0);
    for (int i = 0; i < history_count_; ++i) {
      s += history_expected_[static_cast<std::size_t>(i)];
    }
    return s;
  }

  // trap detection history (ring of the last T_p/T_c ticks)
  int history_len_ = 1;
  int history_count_ = 0;
  int history_head_ = 0;
  std::array<T, MaxHistory> history_rho_{};
  std::array<T, MaxHistory> history_expected_{};
  // circulation state
  bool circulating_ = false;
  T circulation_time_ = T(0);
  T held_ = T(0);  // how long traffic has held this episode without a break [s]
  T d_hit_ = T(0);
  Vec2<T> last_tangent_ = Vec2<T>::Zero();
  std::int8_t hand_ = 1;  // +1: tangent R(+pi/2) N, for the whole episode
  int episodes_ = 0;
  Vec2<T> hit_point_ = Vec2<T>::Zero();  // where the last episode began
  Vec2<T> end_point_ = Vec2<T>::Zero();  // where the last episode ended
  bool hand_failed_ = false;             // ... by the loop check, a stall or T_circ
  T margin_ = T(0);                      // this episode's leave margin
  // no-progress check
  Vec2<T> stall_point_ = Vec2<T>::Zero();
  T stall_time_ = T(0);
  int stalls_ = 0;
  Vec2<T> last_position_ = Vec2<T>::Zero();
  T path_ = T(0);  // path length of this episode [m]
  // breadcrumbs of this episode's path for the loop check
  static constexpr int kCrumbs = 64;
  int crumbs_ = 0;
  T crumb_spacing_ = T(0);
  std::array<Vec2<T>, kCrumbs> crumb_pos_{};
  std::array<Vec2<T>, kCrumbs> crumb_dir_{};
  std::array<T, kCrumbs> crumb_path_{};
};

}  // namespace vpf::detail
