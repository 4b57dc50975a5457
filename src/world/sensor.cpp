// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#include "world/sensor.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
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

/// The random part of one ray, drawn in a fixed order (jitter, range noise, dropout) so that
/// the stream does not depend on how the ray is cast.
struct RayNoise {
  double jitter = 0;
  double eps = 0;
  bool drop = false;
};

RayNoise draw_noise(const SensorSpec& spec, Rng* noise, bool apply_range_noise) {
  RayNoise n;
  n.jitter =
      (noise != nullptr && spec.angle_jitter > 0) ? noise->normal(0.0, spec.angle_jitter) : 0.0;
  n.eps = (noise != nullptr && spec.noise_sigma > 0 && apply_range_noise)
              ? noise->normal(0.0, spec.noise_sigma)
              : 0.0;
  n.drop = noise != nullptr && spec.dropout > 0 && apply_range_noise && noise->u01() < spec.dropout;
  return n;
}

/// The laser sits at the robot centre: its readings are already in the robot-centre frame.
bool mount_centred(const SensorSpec& spec) {
  return spec.mount.x == 0.0 && spec.mount.y == 0.0;
}

Vec2d mount_in_world(const Pose2d& pose, const SensorSpec& spec) {
  return pose.position() + vpf::rotate(Vec2d(spec.mount.x, spec.mount.y), pose.theta);
}

/// The range a return reports (REP-117): -inf when the cast found it closer than range_min,
/// NaN when dropped, else its distance from the robot centre with bias and noise, clamped to
/// [0, range_max].
double reported_range(double cast_range, double centre_range, const SensorSpec& spec,
                      const RayNoise& n) {
  if (cast_range < spec.range_min) {
    return -kInf;
  }
  if (n.drop) {
    return kNaN;
  }
  return std::clamp(centre_range + spec.noise_bias + n.eps, 0.0, spec.range_max);
}

/// The reading of a ray cast along robot-frame angle alpha_R + jitter from the mount, in the
/// robot-centre polar frame (REP-117), with its noise applied.
Reading finish_ray(const Pose2d& pose, const SensorSpec& spec, double alpha_R, const RayNoise& n,
                   const RayHit& h) {
  const double jitter = n.jitter;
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
  const bool centred = mount_centred(spec);
  double range = h.range;
  if (!centred) {
    // report the hit in the robot-centre polar frame the controllers use
    const Vec2d d = h.point - pose.position();
    range = d.norm();
    r.angle = vpf::wrap(std::atan2(d.y(), d.x()) - pose.theta - jitter);
  }
  r.range = reported_range(h.range, range, spec, n);
  return r;
}

/// Casts one ray of robot `robot` in robot-frame direction `alpha_R` from the sensor mount
/// with Box2D (sonar sub-rays), with noise.
Reading read_ray(const World& world, int robot, const SensorSpec& spec, double alpha_R, Rng* noise,
                 bool apply_range_noise) {
  const Pose2d& pose = world.robot_pose(robot);
  const RayNoise n = draw_noise(spec, noise, apply_range_noise);
  const RayHit h = world.cast(mount_in_world(pose, spec),
                              vpf::unit(pose.theta + alpha_R + n.jitter), spec.range_max, robot);
  return finish_ray(pose, spec, alpha_R, n, h);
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

namespace {

/// A laser's nominal ray angles (laser_ray_angle) and the angles it reports for them (wrapped),
/// and whether those are sorted: the same for every scan of a laser, so a thread keeps the last
/// laser's instead of computing them per ray and scan (issue #21).
struct NominalRays {
  int rays = -1;
  double fov = 0;
  double mount_theta = 0;
  std::vector<double> nominal, reported;
  bool reported_sorted = false;
};

bool same_bits(double a, double b) {
  return std::memcmp(&a, &b, sizeof(double)) == 0;
}

const NominalRays& nominal_rays(const SensorSpec& spec, std::size_t n) {
  thread_local NominalRays c;
  if (c.rays != spec.rays || c.nominal.size() != n || !same_bits(c.fov, spec.fov) ||
      !same_bits(c.mount_theta, spec.mount.theta)) {
    c.rays = spec.rays;
    c.fov = spec.fov;
    c.mount_theta = spec.mount.theta;
    c.nominal.resize(n);
    c.reported.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
      c.nominal[k] = laser_ray_angle(spec, static_cast<int>(k));
      c.reported[k] = vpf::wrap(c.nominal[k]);  // as finish_ray reports it
    }
    c.reported_sorted = std::is_sorted(c.reported.begin(), c.reported.end());
  }
  return c;
}

}  // namespace

void scan_laser(const World& world, int robot, const SensorSpec& spec, Rng* noise, Scan& out,
                int thread) {
  const int n = std::clamp(spec.rays, 0, kMaxRays);
  // reused buffers: no allocation per scan
  thread_local std::vector<Reading> rs;
  thread_local std::vector<RayNoise> noises;
  thread_local std::vector<double> angles, ranges;
  thread_local std::vector<vpf::HitClass> hits;
  thread_local std::vector<std::int32_t> ids;
  const auto nu = static_cast<std::size_t>(n);
  const NominalRays& rays = nominal_rays(spec, nu);
  const std::vector<double>& nominal = rays.nominal;
  noises.resize(nu);
  angles.resize(nu);
  for (std::size_t k = 0; k < nu; ++k) {
    noises[k] = draw_noise(spec, noise, true);
    angles[k] = nominal[k] + noises[k].jitter;
  }
  // every ray of the scan in one call (FastScanner; exact in double, see fast_scan.hpp)
  const Pose2d& pose = world.robot_pose(robot);
  const Vec2d mount_W = mount_in_world(pose, spec);
  const bool centred = mount_centred(spec);
  if (centred && rays.reported_sorted) {
    // the readings are the rays in order: cast straight into the scan and finished in place,
    // as finish_ray and emit would (a laser at the robot centre reports the cast range)
    world.scan_fast(mount_W, pose.theta, angles.data(), n, spec.range_max, robot,
                    FastScanOut{out.range.data(), out.hit.data(), out.robot_id.data(), nullptr},
                    thread);
    out.count = n;
    out.overflow = false;
    out.full_circle = spec.fov >= 2 * kPiD - 1e-9;
    out.range_max = spec.range_max;
    for (std::size_t k = 0; k < nu; ++k) {
      out.angle[k] = rays.reported[k];
      const double range = out.range[k];
      if (std::isnan(range) || out.hit[k] == vpf::HitClass::kNone) {
        out.range[k] = std::isnan(range) ? kNaN : kInf;  // invalid, or no return: no noise
        out.hit[k] = vpf::HitClass::kNone;
        out.robot_id[k] = -1;
      } else {
        out.range[k] = reported_range(range, range, spec, noises[k]);
      }
    }
    return;
  }
  rs.assign(nu, Reading{});
  ranges.resize(nu);
  hits.resize(nu);
  ids.resize(nu);
  world.scan_fast(mount_W, pose.theta, angles.data(), n, spec.range_max, robot,
                  FastScanOut{ranges.data(), hits.data(), ids.data(), nullptr}, thread);
  for (std::size_t k = 0; k < nu; ++k) {
    RayHit h;
    h.valid = !std::isnan(ranges[k]);
    h.range = ranges[k];
    h.hit = hits[k];
    h.robot = ids[k];
    // finish_ray needs the hit point only to re-centre an off-centre mount's reading
    if (!centred && h.valid && h.hit != vpf::HitClass::kNone) {
      h.point = mount_W + ranges[k] * vpf::unit(pose.theta + angles[k]);
    }
    rs[k] = finish_ray(pose, spec, nominal[k], noises[k], h);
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

void scan_robot(const World& world, int robot, const SensorSpec& spec, Rng* noise, Scan& out,
                int thread) {
  if (spec.kind == SensorSpec::Kind::kSonar) {
    scan_sonar(world, robot, spec, noise, out);  // Box2D casts: safe from any thread
  } else {
    scan_laser(world, robot, spec, noise, out, thread);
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
  // a missed detection (a tag not found, a UWB packet lost): drawn only when it can happen
  const bool missed =
      noise != nullptr && spec.dropout > 0 && noise->uniform(0.0, 1.0) < spec.dropout;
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
  z.visible = !missed && std::isfinite(range) && range <= spec.max_range &&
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
