// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
/// @file
/// The shape and sensor readers of tables.hpp.

#include "scenario/tables.hpp"

#include <cmath>
#include <cstdint>
#include <optional>
#include <string>

#include <vpf/params.hpp>
#include <vpf/sim/run.hpp>
#include <vpf/sim/scenario.hpp>

#include "world/shape_rules.hpp"

namespace vpf::sim::loader {

Shape read_shape(Tab& t) {
  Shape s;
  std::size_t kind = 0;
  // the key a problem with the built shape points at (the world's rules, shape_rules.hpp)
  std::optional<Item> blame;
  if (auto it = t.get("shape")) {
    kind = it->choice({"box", "circle", "polygon", "segment"});
  }
  switch (kind) {
    case 0: {
      s.kind = Shape::Kind::kBox;
      if (t.has("min") || t.has("max")) {
        const Item lo_it = t.need("min");
        const Item hi_it = t.need("max");
        const Vec2d lo = lo_it.vec2();
        const Vec2d hi = hi_it.vec2();
        hi_it.require(hi.x() > lo.x() && hi.y() > lo.y(),
                      "box max must exceed min in x and y (a box of positive size)");
        t.forbid("center", "give either min/max or center/half_extents, not both");
        t.forbid("half_extents", "give either min/max or center/half_extents, not both");
        t.forbid("angle_deg", "a min/max box is axis-aligned; use center/half_extents/angle_deg");
        s.center = (lo + hi) / 2;
        s.half_extents = (hi - lo) / 2;
        blame = hi_it;
      } else {
        s.center = t.need("center").vec2();
        const Item he = t.need("half_extents");
        s.half_extents = he.vec2();
        he.require(s.half_extents.x() > 0 && s.half_extents.y() > 0,
                   "half sizes must be > 0, got [" + fmt(s.half_extents.x()) + ", " +
                       fmt(s.half_extents.y()) + "]");
        s.angle = t.number("angle_deg", 0) * kDegToRad;
        blame = he;
      }
      break;
    }
    case 1: {
      s.kind = Shape::Kind::kCircle;
      s.center = t.need("center").vec2();
      blame = t.need("radius");
      s.radius = positive(*blame);
      break;
    }
    case 2: {
      s.kind = Shape::Kind::kPolygon;
      const Item pts = t.need("points");
      const std::size_t n = pts.array().size();
      pts.require(n >= 3 && n <= 8, "a polygon needs 3 to 8 vertices, got " + std::to_string(n) +
                                        " (split larger shapes into several convex polygons)");
      for (std::size_t i = 0; i < n; ++i) {
        s.points.push_back(pts.at(i).vec2());
      }
      blame = pts;
      break;
    }
    default: {
      s.kind = Shape::Kind::kSegment;
      const Item pts = t.need("points");
      const std::size_t n = pts.array().size();
      pts.require(n == 2, "a segment needs exactly 2 points, got " + std::to_string(n));
      s.points = {pts.at(0).vec2(), pts.at(1).vec2()};
      blame = pts;
      break;
    }
  }
  if (kind != 0) {
    for (const char* k : {"min", "max", "half_extents", "angle_deg"}) {
      t.forbid(k, "not a key of this shape kind");
    }
  }
  if (kind != 1) {
    t.forbid("radius", "only circles have a radius");
  }
  if (kind == 2 || kind == 3) {
    t.forbid("center", "not a key of this shape kind");
  } else {
    t.forbid("points", "only polygons and segments have points");
  }
  const std::string problem = shape_problem(s);
  blame->require(problem.empty(), problem);
  return s;
}

void read_sensor(const Ctx& ctx, const toml::table& t, const std::string& path, SensorSpec& s,
                 Origins& origins) {
  Tab tab(ctx, t, path);
  if (auto it = tab.get("kind")) {
    const bool sonar = it->choice({"laser", "sonar"}) == 1;
    if (sonar && s.kind != SensorSpec::Kind::kSonar) {
      s.kind = SensorSpec::Kind::kSonar;
      if (s.sonar_angles.empty()) {
        for (double a : {90.0, 50.0, 30.0, 10.0, -10.0, -30.0, -50.0, -90.0}) {
          s.sonar_angles.push_back(a * kDegToRad);
        }
      }
    } else if (!sonar) {
      s.kind = SensorSpec::Kind::kLaser;
    }
  }
  if (auto it = tab.get("rays")) {
    const std::int64_t n = it->integer();
    it->require(n >= 1 && n <= kMaxRays,
                "must be in 1.." + std::to_string(kMaxRays) + ", got " + std::to_string(n));
    s.rays = static_cast<int>(n);
  }
  if (auto it = tab.get("fov_deg")) {
    const double x = it->number();
    it->require(x > 0 && x <= 360, "must be in (0, 360] degrees, got " + fmt(x));
    s.fov = x * kDegToRad;
    if (x == 360) {
      s.fov = 2 * kPiD;
    }
  }
  if (auto it = tab.get("range_min")) {
    s.range_min = non_negative(*it);
    origins.insert_or_assign("range_min", *it);
  }
  if (auto it = tab.get("range_max")) {
    s.range_max = positive(*it);
    it->require(s.range_max <= 1000, "must be <= 1000 m, got " + fmt(s.range_max));
    origins.insert_or_assign("range_max", *it);
  }
  if (auto it = tab.get("sub_rays")) {
    origins.insert_or_assign("sub_rays", *it);
  }
  if (auto it = tab.get("mount")) {
    Tab m(ctx, it->table(), it->path);
    s.mount.x = m.number("x", 0);
    s.mount.y = m.number("y", 0);
    s.mount.theta = m.number("theta_deg", 0) * kDegToRad;
    m.finish({{"theta", "angles are given in degrees: use theta_deg"}});
    origins.insert_or_assign("mount", *it);
  }
  if (auto it = tab.get("sonar_angles_deg")) {
    const std::size_t n = it->array().size();
    it->require(n >= 1 && n <= 64, "needs 1 to 64 beams, got " + std::to_string(n));
    s.sonar_angles.clear();
    for (std::size_t i = 0; i < n; ++i) {
      s.sonar_angles.push_back(it->at(i).number() * kDegToRad);
    }
  }
  if (auto it = tab.get("sonar_cone_deg")) {
    const double x = it->number();
    it->require(x > 0 && x <= 180, "must be in (0, 180] degrees, got " + fmt(x));
    s.sonar_cone = x * kDegToRad;
  }
  if (auto it = tab.get("sub_rays")) {
    const std::int64_t n = it->integer();
    it->require(n >= 1 && n <= 64, "must be in 1..64, got " + std::to_string(n));
    s.sub_rays = static_cast<int>(n);
  }
  if (auto it = tab.get("noise_sigma")) {
    s.noise_sigma = non_negative(*it);
  }
  if (auto it = tab.get("noise_bias")) {
    s.noise_bias = it->number();
  }
  if (auto it = tab.get("dropout")) {
    const double x = it->number();
    it->require(x >= 0 && x < 1, "must be in [0, 1), got " + fmt(x));
    s.dropout = x;
  }
  if (auto it = tab.get("angle_jitter_deg")) {
    s.angle_jitter = non_negative(*it) * kDegToRad;
  }
  if (auto it = tab.get("labels")) {
    constexpr SensorSpec::Labels kLabels[] = {
        SensorSpec::Labels::kNone, SensorSpec::Labels::kNeighbours, SensorSpec::Labels::kOracle};
    s.labels = kLabels[it->choice({"none", "neighbours", "oracle"})];
  }
  if (auto it = tab.get("label_margin")) {
    s.label_margin = non_negative(*it);
    it->require(s.label_margin <= 1, "must be <= 1 m, got " + fmt(s.label_margin));
  }
  if (auto it = tab.get("label_depth")) {
    s.label_depth = non_negative(*it);
    it->require(s.label_depth <= 1, "must be <= 1 m, got " + fmt(s.label_depth));
  }
  const std::string deg = "angles are given in degrees: add _deg to the key";
  tab.finish({{"fov", deg}, {"angle_jitter", deg}, {"sonar_cone", deg}, {"sonar_angles", deg}});
}

void read_leader_sensor(const Ctx& ctx, const toml::table& t, const std::string& path,
                        LeaderSensorSpec& s) {
  Tab tab(ctx, t, path);
  if (auto it = tab.get("estimator")) {
    const std::size_t k = it->choice({"rb", "relhead", "oracle"});
    s.estimator = k == 0   ? LeaderSensorSpec::Estimator::kRangeBearing
                  : k == 1 ? LeaderSensorSpec::Estimator::kRelativeHeading
                           : LeaderSensorSpec::Estimator::kOracle;
  }
  if (auto it = tab.get("range_sigma")) {
    s.range_sigma = non_negative(*it);
  }
  if (auto it = tab.get("bearing_sigma_deg")) {
    s.bearing_sigma = non_negative(*it) * kDegToRad;
  }
  if (auto it = tab.get("heading_sigma_deg")) {
    s.heading_sigma = non_negative(*it) * kDegToRad;
  }
  if (auto it = tab.get("max_range")) {
    s.max_range = positive(*it);
  }
  if (auto it = tab.get("line_of_sight")) {
    s.line_of_sight = it->boolean();
  }
  if (auto it = tab.get("dropout")) {
    const double x = it->number();
    it->require(x >= 0 && x < 1, "must be in [0, 1), got " + fmt(x));
    s.dropout = x;
  }
  const std::string deg = "angles are given in degrees: add _deg to the key";
  tab.finish({{"bearing_sigma", deg}, {"heading_sigma", deg}});
}

void read_localisation(const Ctx& ctx, const toml::table& t, const std::string& path,
                       LocalisationSpec& s) {
  Tab tab(ctx, t, path);
  if (auto it = tab.get("mode")) {
    s.mode = it->choice({"model", "oracle"}) == 0 ? LocalisationSpec::Mode::kModel
                                                  : LocalisationSpec::Mode::kOracle;
  }
  if (auto it = tab.get("rate_hz")) {
    s.rate_hz = positive(*it);
  }
  if (auto it = tab.get("sigma_xy")) {
    s.sigma_xy = non_negative(*it);
  }
  if (auto it = tab.get("sigma_theta_deg")) {
    s.sigma_theta = non_negative(*it) * kDegToRad;
  }
  if (auto it = tab.get("correlation_time")) {
    s.correlation_time = non_negative(*it);
  }
  if (auto it = tab.get("odometry_sigma")) {
    s.odometry_sigma = non_negative(*it);
  }
  tab.finish({{"sigma_theta", "angles are given in degrees: add _deg to the key"}});
}

void read_actuators(const Ctx& ctx, const toml::table& t, const std::string& path,
                    double control_period, ActuatorSpec& s) {
  Tab tab(ctx, t, path);
  if (auto it = tab.get("a_max")) {
    s.a_max = non_negative(*it);
  }
  if (auto it = tab.get("alpha_max")) {
    s.alpha_max = non_negative(*it);
  }
  if (auto it = tab.get("latency")) {
    const double x = non_negative(*it);
    const double ticks = x / control_period;
    it->require(std::abs(ticks - std::round(ticks)) < 1e-6 && ticks <= 10.5,
                "must be a whole number of control periods (" + fmt(control_period) +
                    " s), at most 10 of them, got " + fmt(x));
    s.latency = x;
  }
  tab.finish();
}

void read_amr(const Ctx& ctx, const toml::table& t, const std::string& path, AmrSpec& s) {
  Tab tab(ctx, t, path);
  if (auto it = tab.get("margin")) {
    s.margin = non_negative(*it);
  }
  if (auto it = tab.get("lookahead")) {
    s.lookahead = positive(*it);
  }
  if (auto it = tab.get("replan_time")) {
    s.replan_time = positive(*it);
  }
  if (auto it = tab.get("progress")) {
    s.progress = positive(*it);
  }
  tab.finish();
}

}  // namespace vpf::sim::loader
