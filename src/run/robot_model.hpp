// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// What stands between the simulator's ground truth and a controller on a real robot (issue
/// #19): the pose its localisation reports (Localiser) and the drive that carries out its
/// commands late and with limited acceleration (Drive). Both are deterministic per (seed,
/// robot): their noise comes from the robot's own random stream.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>

#include <vpf/kinematics.hpp>
#include <vpf/sim/scenario.hpp>
#include <vpf/types.hpp>

#include "common/rng.hpp"

namespace vpf::sim {

/// The pose a robot's localisation gives its controller. A fix every 1 / rate_hz seconds is
/// the true pose plus an error that follows a first-order Gauss-Markov process (standard
/// deviation sigma, correlation time tau): the error of a map-based or beacon localisation
/// wanders, it does not jump between independent draws. Between fixes the estimate is dead
/// reckoned from the wheel odometry: the true motion of the tick in the robot frame, with a
/// Gaussian error of odometry_sigma per metre driven and per radian turned.
///
/// Beside that map-frame estimate it keeps the odometry frame of REP-105: the same noisy
/// increments from the first fix on, never corrected, so it drifts slowly but never jumps.
/// What a robot tracks relative to itself (a follower its leader, from range and bearing) is
/// kept there: a fix's jump of a few centimetres would otherwise read as the leader moving.
class Localiser {
 public:
  Localiser() = default;

  Localiser(const LocalisationSpec& spec, double control_period, Rng rng) noexcept
      : spec_(spec), rng_(rng) {
    fix_every_ = std::max(1L, std::lround(1.0 / (spec.rate_hz * control_period)));
    const double dt_fix = static_cast<double>(fix_every_) * control_period;
    decay_ = spec.correlation_time > 0 ? std::exp(-dt_fix / spec.correlation_time) : 0.0;
  }

  /// The estimate for this tick, given the true pose now. Call once per tick, in tick order.
  Pose2d update(const Pose2d& truth) noexcept {
    if (spec_.mode == LocalisationSpec::Mode::kOracle) {
      odometry_ = truth;
      return truth;
    }
    if (ticks_ > 0) {
      dead_reckon(truth);
    }
    if (ticks_ % fix_every_ == 0) {
      fix(truth);
    }
    if (ticks_ == 0) {
      odometry_ = estimate_;
    }
    ++ticks_;
    last_truth_ = truth;
    return estimate_;
  }

  /// The odometry-frame pose of the last update(): continuous, drifting (see the class).
  [[nodiscard]] const Pose2d& odometry() const noexcept { return odometry_; }

 private:
  void fix(const Pose2d& truth) noexcept {
    // first fix: the stationary distribution; then the AR(1) step of the Gauss-Markov error
    const double keep = ticks_ == 0 ? 0.0 : decay_;
    const double fresh = std::sqrt(1.0 - keep * keep);
    const std::array<double, 3> sigma = {spec_.sigma_xy, spec_.sigma_xy, spec_.sigma_theta};
    for (std::size_t k = 0; k < 3; ++k) {
      error_[k] = keep * error_[k] + fresh * sigma[k] * rng_.normal();
    }
    estimate_ = {truth.x + error_[0], truth.y + error_[1], vpf::wrap(truth.theta + error_[2])};
  }

  void dead_reckon(const Pose2d& truth) noexcept {
    const double c = std::cos(last_truth_.theta), s = std::sin(last_truth_.theta);
    const double dx = truth.x - last_truth_.x, dy = truth.y - last_truth_.y;
    const double fwd = c * dx + s * dy, side = -s * dx + c * dy;  // robot frame
    const double turn = vpf::wrap(truth.theta - last_truth_.theta);
    const double dist = std::hypot(fwd, side);
    const double e_dist = spec_.odometry_sigma * dist * rng_.normal();
    const double e_turn = spec_.odometry_sigma * (std::abs(turn) + 0.1 * dist) * rng_.normal();
    const double f = dist > 0 ? (dist + e_dist) / dist : 1.0;
    for (Pose2d* q : {&estimate_, &odometry_}) {
      const double ce = std::cos(q->theta), se = std::sin(q->theta);
      q->x += f * (ce * fwd - se * side);
      q->y += f * (se * fwd + ce * side);
      q->theta = vpf::wrap(q->theta + turn + e_turn);
    }
  }

  LocalisationSpec spec_{};
  Rng rng_{0, 0, Purpose::kLocalisation};
  long fix_every_ = 1;
  double decay_ = 0;
  long ticks_ = 0;
  std::array<double, 3> error_{};
  Pose2d estimate_{0, 0, 0};
  Pose2d odometry_{0, 0, 0};
  Pose2d last_truth_{0, 0, 0};
};

/// The drive: the command of tick k reaches the wheels at tick k + latency / T_c, and the
/// wheel velocity follows it within a_max and alpha_max (vpf::limit_acceleration).
class Drive {
 public:
  static constexpr int kMaxLatencyTicks = 10;  // the loader's limit

  Drive() = default;

  Drive(const ActuatorSpec& spec, double control_period) noexcept
      : spec_(spec), period_(control_period) {
    delay_ = static_cast<int>(std::lround(spec.latency / control_period));
    delay_ = std::clamp(delay_, 0, kMaxLatencyTicks);
  }

  /// Takes this tick's command and returns the velocity the robot drives with during it.
  vpf::Command<double> step(const vpf::Command<double>& commanded) noexcept {
    vpf::Command<double> due = commanded;
    if (delay_ > 0) {
      const auto k = static_cast<std::size_t>(head_);
      due = queue_[k];
      queue_[k] = commanded;
      head_ = (head_ + 1) % delay_;
    }
    actual_ = vpf::limit_acceleration(actual_, due, spec_.a_max, spec_.alpha_max, period_);
    return actual_;
  }

  /// The velocity the wheels had during the last tick (what odometry reports).
  [[nodiscard]] const vpf::Command<double>& actual() const noexcept { return actual_; }

 private:
  ActuatorSpec spec_{};
  double period_ = 0.1;
  int delay_ = 0;
  int head_ = 0;
  std::array<vpf::Command<double>, kMaxLatencyTicks> queue_{};
  vpf::Command<double> actual_{};
};

}  // namespace vpf::sim
