// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// Range sensors (laser, sonar ring) and the leader measurement of followers.

#include <vector>

#include <vpf/controller.hpp>
#include <vpf/sim/scenario.hpp>

#include "common/rng.hpp"
#include "world/world.hpp"

namespace vpf::sim {

/// Beam directions of the Pioneer front sonar ring (method.md §1): ±10°, ±30°, ±50°, ±90°,
/// sorted increasing [rad].
std::vector<double> pioneer_sonar_angles();

/// Laser rays of `spec` in the robot frame before sorting: -fov/2 + (k + 1/2) fov/N about the
/// mount heading (for 360° the first ray is at -pi + pi/N) [rad].
double laser_ray_angle(const SensorSpec& spec, int k) noexcept;

/// Range scan of robot `robot` (see scan_robot in world.hpp; same function).
void scan_laser(const World& world, int robot, const SensorSpec& spec, Rng* noise, Scan& out,
                int thread = 0);

/// Sonar scan: each beam the minimum of `sub_rays` rays spread over its cone (edges included).
void scan_sonar(const World& world, int robot, const SensorSpec& spec, Rng* noise, Scan& out);

/// True when the segment from robot `from`'s centre to robot `to`'s centre is not blocked by
/// static geometry or a third robot (closest hit is `to` itself, or nothing).
bool line_of_sight(const World& world, int from, int to);

/// What follower `follower` measures of robot `leader` (method.md §4.3): range and bearing
/// (and the relative heading for the relhead estimator) with Gaussian noise from `noise`,
/// invisible beyond spec.max_range or without line of sight. The noise is drawn on every call
/// (visible or not) so that the stream does not depend on visibility. leader_v/omega are the
/// leader's last command (used only by the oracle estimator).
vpf::LeaderObservation<double> observe_leader(const World& world, int follower, int leader,
                                              const LeaderSensorSpec& spec, Rng* noise,
                                              double leader_v, double leader_omega);

}  // namespace vpf::sim
