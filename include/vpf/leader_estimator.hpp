// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// What a follower knows of its leader (method.md §4.3): the LeaderObservation it measures
/// (range, bearing, optionally the relative heading), the LeaderEstimate it keeps, and the
/// LeaderEstimator that turns the one into the other (least-squares fit, dead reckoning).

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include <vpf/config.hpp>
#include <vpf/params.hpp>
#include <vpf/types.hpp>

namespace vpf {

/// A follower's measurement of its leader (method.md §4.3), in the follower's robot frame.
template <class T>
struct LeaderObservation {
  bool visible = false;        ///< false: occluded or out of range (dead reckoning)
  T range = T(0);              ///< distance from follower centre to leader centre [m]
  T bearing = T(0);            ///< direction of the leader in the follower frame [rad]
  bool has_heading = false;    ///< relative heading measured ('relhead')
  T relative_heading = T(0);   ///< theta_L - theta_F [rad]
  std::int32_t robot_id = -1;  ///< which robot was observed (one estimate per robot)
  bool oracle = false;         ///< debugging only: the true leader state below is used
  Pose2<T> oracle_pose{};      ///< true leader pose (oracle only)
  T oracle_v = T(0);           ///< true leader speed [m/s] (oracle only)
  T oracle_omega = T(0);       ///< true leader turn rate [rad/s] (oracle only)
};

/// The follower's estimate of its leader (§4.3).
template <class T>
struct LeaderEstimate {
  bool valid = false;                  ///< at least one observation so far
  Vec2<T> position = Vec2<T>::Zero();  ///< p_L in the world [m]
  T heading = T(0);                    ///< theta_L [rad]
  T speed = T(0);                      ///< v_L [m/s]
  T turn_rate = T(0);                  ///< omega_L [rad/s]
  T occluded_time = T(0);              ///< time since the last observation [s]
};

/// Estimates a leader's position, heading, speed and turn rate from what a follower measures
/// (method.md §4.3): a least-squares line through the measured positions of the last
/// Params::est_window seconds gives position and velocity; the heading is measured ('relhead')
/// or the direction of that velocity above est_v_threshold, else held ('rb'); the turn rate
/// is filtered with est_alpha. While the leader is not visible it is dead-reckoned for
/// dead_reckon_time, then held. Bounded memory, no heap.
template <class T>
class LeaderEstimator {
 public:
  /// Measurements kept for the fit (a window of est_window/dt samples, at most this many).
  static constexpr int kSamples = 32;

  /// Forgets everything.
  void reset() noexcept { *this = LeaderEstimator{}; }

  /// The current estimate (valid once the leader was observed).
  const LeaderEstimate<T>& estimate() const noexcept { return estimate_; }

  /// True when the last update had a usable observation.
  bool visible() const noexcept { return visible_; }

  /// Advances the estimate by dt [s] with observation `z` taken from `pose_F`.
  void update(const Pose2<T>& pose_F, const LeaderObservation<T>& z, T dt,
              const Params<T>& p) noexcept {
    LeaderEstimate<T>& e = estimate_;
    clock_ += dt;
    if (z.oracle) {
      visible_ = false;
      if (z.oracle_pose.finite() && all_finite(z.oracle_v, z.oracle_omega)) {
        e.valid = true;
        e.position = z.oracle_pose.position();
        e.heading = z.oracle_pose.theta;
        e.speed = z.oracle_v;
        e.turn_rate = z.oracle_omega;
        e.occluded_time = T(0);
        visible_ = true;
      }
      return;
    }
    const bool usable = z.visible && pose_F.finite() && all_finite(z.range, z.bearing) &&
                        z.range >= T(0) && (!z.has_heading || std::isfinite(z.relative_heading));
    if (!usable) {
      visible_ = false;
      coast(dt, p);
      return;
    }
    const Vec2<T> m = pose_F.position() + z.range * unit(pose_F.theta + z.bearing);
    const bool first = !e.valid;
    push_sample(m);
    // finite differences of noisy positions (sigma 2 cm at 10 Hz) would give +-0.2 m/s of
    // velocity noise, enough to spin the heading estimate of a leader that has stopped
    Vec2<T> fitted = m;
    Vec2<T> velocity = Vec2<T>::Zero();
    T speed_sigma = T(0);
    fit(p, fitted, velocity, speed_sigma);
    e.valid = true;
    T heading = e.heading;
    if (z.has_heading) {
      heading = wrap(pose_F.theta + z.relative_heading);
    } else if (first) {
      heading = pose_F.theta;  // nothing better yet: formations start aligned
    } else if (velocity.norm() > std::max(p.est_v_threshold, T(4) * speed_sigma)) {
      // only a velocity well above its own noise, three ticks running, says where the
      // leader is heading, and the more so the faster it is; a stopped leader keeps the
      // heading it had, and no estimate turns faster than omega_max
      if (++moving_ticks_ >= 3) {
        const T speed = velocity.norm();
        const T floor = std::max(p.est_v_threshold, T(4) * speed_sigma);
        const T weight = clamp((speed - floor) / speed, T(0), T(1));
        const T turn = wrap(std::atan2(velocity.y(), velocity.x()) - e.heading) * weight;
        heading = wrap(e.heading + clamp(turn, -p.omega_max * dt, p.omega_max * dt));
      }
    }
    if (!(velocity.norm() > std::max(p.est_v_threshold, T(4) * speed_sigma))) {
      moving_ticks_ = 0;
    }
    if (first) {
      e.turn_rate = T(0);
    } else {
      const T a = p.est_alpha;
      e.turn_rate = (T(1) - a) * e.turn_rate + a * wrap(heading - e.heading) / dt;
    }
    e.heading = heading;
    e.position = fitted;
    e.speed = velocity.norm();
    e.occluded_time = T(0);
    visible_ = true;
  }

  /// Dead-reckons over dt [s] without an observation (a gap in tracking).
  void coast(T dt, const Params<T>& p) noexcept {
    LeaderEstimate<T>& e = estimate_;
    if (!e.valid || !(dt > T(0))) {
      return;
    }
    const T before = e.occluded_time;
    e.occluded_time += dt;
    const T moving = std::max(T(0), std::min(e.occluded_time, p.dead_reckon_time) - before);
    if (moving > T(0)) {
      e.position += e.speed * moving * unit(e.heading);
      e.heading = wrap(e.heading + e.turn_rate * moving);
    }
  }

 private:
  void push_sample(const Vec2<T>& m) noexcept {
    const auto head = static_cast<std::size_t>(head_);
    sample_pos_[head] = m;
    sample_time_[head] = clock_;
    head_ = (head_ + 1) % kSamples;
    count_ = std::min(count_ + 1, kSamples);
  }

  // position at the newest sample and velocity of the least-squares line over the window,
  // with the standard error of each velocity component from the fit's residuals
  void fit(const Params<T>& p, Vec2<T>& position, Vec2<T>& velocity,
           T& velocity_sigma) const noexcept {
    T st = T(0);
    T n = T(0);
    Vec2<T> sp = Vec2<T>::Zero();
    for (int i = 0; i < count_; ++i) {
      const auto iu = static_cast<std::size_t>(i);
      if (clock_ - sample_time_[iu] <= p.est_window + T(1e-6)) {
        st += sample_time_[iu] - clock_;
        sp += sample_pos_[iu];
        n += T(1);
      }
    }
    if (n < T(3)) {
      return;  // too few: raw position, no velocity
    }
    const T mt = st / n;
    const Vec2<T> mp = sp / n;
    T stt = T(0);
    Vec2<T> stp = Vec2<T>::Zero();
    for (int i = 0; i < count_; ++i) {
      const auto iu = static_cast<std::size_t>(i);
      if (clock_ - sample_time_[iu] <= p.est_window + T(1e-6)) {
        const T d = sample_time_[iu] - clock_ - mt;
        stt += d * d;
        stp += d * (sample_pos_[iu] - mp);
      }
    }
    if (!(stt > T(0))) {
      return;
    }
    velocity = stp / stt;
    position = mp - velocity * mt;
    T residual = T(0);
    for (int i = 0; i < count_; ++i) {
      const auto iu = static_cast<std::size_t>(i);
      if (clock_ - sample_time_[iu] <= p.est_window + T(1e-6)) {
        const T d = sample_time_[iu] - clock_ - mt;
        residual += (sample_pos_[iu] - (mp + d * velocity)).squaredNorm();
      }
    }
    velocity_sigma = std::sqrt(residual / (T(2) * (n - T(2))) / stt);
  }

  LeaderEstimate<T> estimate_{};
  bool visible_ = false;
  int moving_ticks_ = 0;
  T clock_ = T(0);
  int head_ = 0;
  int count_ = 0;
  std::array<Vec2<T>, kSamples> sample_pos_{};
  std::array<T, kSamples> sample_time_{};
};

}  // namespace vpf
