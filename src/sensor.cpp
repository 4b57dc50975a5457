// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#include "sensor.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>

namespace vpf::sim {

namespace {

constexpr double kPiD = 3.141592653589793;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// One raw reading before sorting: angle in the robot frame, range from the robot centre.
struct Reading {
  double angle = 0;
  double range = kInf;
  vpf::HitClass hit = vpf::HitClass::kNone;
  int robot = -1;
};

/// Casts one ray of robot `robot` in robot-frame direction `alpha_R` from the sensor mount,
/// with noise; returns the reading in the robot-centre polar frame (REP-117).
Reading read_ray(const World& world, int robot, const SensorSpec& spec, double alpha_R, Rng* noise,
                 bool apply_range_noise) {
  const Pose2d& pose = world.robot_pose(robot);
  const double jitter =
      (noise != nullptr && spec.angle_jitter > 0) ? noise->normal(0.0, spec.angle_jitter) : 0.0;
  const double eps = (noise != nullptr && spec.noise_sigma > 0 && apply_range_noise)
                         ? noise->normal(0.0, spec.noise_sigma)
                         : 0.0;
  const bool drop =
      noise != nullptr && spec.dropout > 0 && apply_range_noise && noise->u01() < spec.dropout;
  const Vec2d mount_W =
      pose.position() + vpf::rotate(Vec2d(spec.mount.x, spec.mount.y), pose.theta);
  const double dir_angle = pose.theta + alpha_R + jitter;
  const RayHit h = world.cast(mount_W, vpf::unit(dir_angle), spec.range_max, robot);
  Reading r;
  // the controller believes the ray went along its nominal angle
  r.angle = vpf::wrap(alpha_R);
  if (!h.valid) {
    r.range = kNaN;
    return r;
  }
  if (h.hit == vpf::HitClass::kNone) {
    return r;  // +inf: no return; noise is never applied to it
  }
  r.hit = h.hit;
  r.robot = h.robot;
  const bool centred = spec.mount.x == 0.0 && spec.mount.y == 0.0;
  double range = h.range;
  if (!centred) {
    // report the hit in the robot-centre polar frame the controllers use
    const Vec2d d = h.point - pose.position();
    range = d.norm();
    r.angle = vpf::wrap(std::atan2(d.y(), d.x()) - pose.theta - jitter);
  }
  if (h.range < spec.range_min) {
    r.range = -kInf;
    return r;
  }
  if (drop) {
    r.range = kNaN;
    return r;
  }
  r.range = std::clamp(range + spec.noise_bias + eps, 0.0, spec.range_max);
  return r;
}

void emit(std::vector<Reading>& rs, const SensorSpec& spec, bool full_circle, Scan& out) {
  out.clear();
  out.full_circle = full_circle;
  out.range_max = spec.range_max;
  const bool sorted = std::is_sorted(rs.begin(), rs.end(), [](const Reading& a, const Reading& b) {
    return a.angle < b.angle;
  });
  if (!sorted) {
    std::stable_sort(rs.begin(), rs.end(), [](const Reading& a, const Reading& b) {
      return a.angle < b.angle;
    });
  }
  for (const auto& r : rs) {
    if (!out.push_back(r.angle, r.range, r.hit, r.robot)) {
      break;
    }
  }
}

}  // namespace

std::vector<double> pioneer_sonar_angles() {
  const double d = kPiD / 180.0;
  return {-90 * d, -50 * d, -30 * d, -10 * d, 10 * d, 30 * d, 50 * d, 90 * d};
}

double laser_ray_angle(const SensorSpec& spec, int k) noexcept {
  const int n = std::max(spec.rays, 1);
  return spec.mount.theta - 0.5 * spec.fov +
         (static_cast<double>(k) + 0.5) * spec.fov / static_cast<double>(n);
}

void scan_laser(const World& world, int robot, const SensorSpec& spec, Rng* noise, Scan& out) {
  const int n = std::clamp(spec.rays, 0, kMaxRays);
  thread_local std::vector<Reading> rs;  // reused: no allocation per scan
  rs.assign(static_cast<std::size_t>(n), Reading{});
  for (int k = 0; k < n; ++k) {
    rs[static_cast<std::size_t>(k)] =
        read_ray(world, robot, spec, laser_ray_angle(spec, k), noise, true);
  }
  emit(rs, spec, spec.fov >= 2 * kPiD - 1e-9, out);
}

void scan_sonar(const World& world, int robot, const SensorSpec& spec, Rng* noise, Scan& out) {
  const std::vector<double> beams =
      spec.sonar_angles.empty() ? pioneer_sonar_angles() : spec.sonar_angles;
  const int sub = std::max(spec.sub_rays, 1);
  thread_local std::vector<Reading> rs;
  rs.clear();
  for (double beam : beams) {
    const double a = beam + spec.mount.theta;
    Reading best;
    best.angle = vpf::wrap(a);
    bool any_valid = false;
    for (int i = 0; i < sub; ++i) {
      const double off =
          sub == 1
              ? 0.0
              : spec.sonar_cone * (-0.5 + static_cast<double>(i) / static_cast<double>(sub - 1));
      // sub-rays are noise-free; the beam's range noise is added once below
      Reading r = read_ray(world, robot, spec, a + off, noise, false);
      if (std::isnan(r.range)) {
        continue;
      }
      any_valid = true;
      if (r.range < best.range) {
        best.range = r.range;
        best.hit = r.hit;
        best.robot = r.robot;
      }
    }
    const double eps =
        (noise != nullptr && spec.noise_sigma > 0) ? noise->normal(0.0, spec.noise_sigma) : 0.0;
    const bool drop = noise != nullptr && spec.dropout > 0 && noise->u01() < spec.dropout;
    if (!any_valid) {
      best.range = kNaN;
    } else if (std::isfinite(best.range)) {
      best.range =
          drop ? kNaN : std::clamp(best.range + spec.noise_bias + eps, 0.0, spec.range_max);
    }
    rs.push_back(best);
  }
  emit(rs, spec, false, out);
}

void scan_robot(const World& world, int robot, const SensorSpec& spec, Rng* noise, Scan& out) {
  if (spec.kind == SensorSpec::Kind::kSonar) {
    scan_sonar(world, robot, spec, noise, out);
  } else {
    scan_laser(world, robot, spec, noise, out);
  }
}

bool line_of_sight(const World& world, int from, int to) {
  const Vec2d a = world.robot_pose(from).position();
  const Vec2d b = world.robot_pose(to).position();
  const Vec2d d = b - a;
  const double len = d.norm();
  if (!(len > 1e-9)) {
    return true;
  }
  const RayHit h = world.cast(a, d / len, len, from);
  if (!h.valid) {
    return false;
  }
  return h.hit == vpf::HitClass::kNone || (h.hit == vpf::HitClass::kRobot && h.robot == to);
}

vpf::LeaderObservation<double> observe_leader(const World& world, int follower, int leader,
                                              const LeaderSensorSpec& spec, Rng* noise,
                                              double leader_v, double leader_omega) {
  vpf::LeaderObservation<double> z;
  const Pose2d& pf = world.robot_pose(follower);
  const Pose2d& pl = world.robot_pose(leader);
  // draw every noise term on every call (stream independent of visibility)
  const double nr = noise != nullptr ? noise->normal(0.0, spec.range_sigma) : 0.0;
  const double nb = noise != nullptr ? noise->normal(0.0, spec.bearing_sigma) : 0.0;
  const double nh = noise != nullptr ? noise->normal(0.0, spec.heading_sigma) : 0.0;
  const Vec2d d = pl.position() - pf.position();
  const double range = d.norm();
  if (spec.estimator == LeaderSensorSpec::Estimator::kOracle) {
    z.visible = true;
    z.oracle = true;
    z.oracle_pose = pl;
    z.oracle_v = leader_v;
    z.oracle_omega = leader_omega;
    z.range = range;
    z.bearing = vpf::wrap(std::atan2(d.y(), d.x()) - pf.theta);
    z.has_heading = true;
    z.relative_heading = vpf::wrap(pl.theta - pf.theta);
    return z;
  }
  z.visible = std::isfinite(range) && range <= spec.max_range &&
              (!spec.line_of_sight || line_of_sight(world, follower, leader));
  if (!z.visible) {
    return z;
  }
  z.range = std::max(0.0, range + nr);
  z.bearing = vpf::wrap(std::atan2(d.y(), d.x()) - pf.theta + nb);
  if (spec.estimator == LeaderSensorSpec::Estimator::kRelativeHeading) {
    z.has_heading = true;
    z.relative_heading = vpf::wrap(pl.theta - pf.theta + nh);
  }
  return z;
}

}  // namespace vpf::sim
