// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
/// @file
/// The canonical text of a scenario: every resolved value in a fixed order, SI units, angles
/// in radians, numbers in their shortest exact form (the scenario hash is taken of it).

#include "scenario/canonical.hpp"

#include <array>
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include <vpf/params.hpp>
#include <vpf/sim/run.hpp>
#include <vpf/sim/scenario.hpp>

#include "scenario/params.hpp"

namespace vpf::sim {
namespace loader {
namespace {

// ---- canonical rendering ----

class Emitter {
 public:
  void section(const std::string& header) { out_ << "\n" << header << "\n"; }

  void num(const char* k, double x) { out_ << k << " = " << toml_float(x) << "\n"; }

  void integer(const char* k, std::int64_t x) { out_ << k << " = " << x << "\n"; }

  void uinteger(const char* k, std::uint64_t x) { out_ << k << " = " << x << "\n"; }

  void boolean(const char* k, bool b) { out_ << k << " = " << (b ? "true" : "false") << "\n"; }

  void str(const char* k, const std::string& s) { out_ << k << " = " << quote(s) << "\n"; }

  void vec(const char* k, const Vec2d& v) { out_ << k << " = " << vec_text(v) << "\n"; }

  void points(const char* k, const std::vector<Vec2d>& pts) {
    out_ << k << " = [";
    for (std::size_t i = 0; i < pts.size(); ++i) {
      out_ << (i ? ", " : "") << vec_text(pts[i]);
    }
    out_ << "]\n";
  }

  void nums(const char* k, const std::vector<double>& xs) {
    out_ << k << " = [";
    for (std::size_t i = 0; i < xs.size(); ++i) {
      out_ << (i ? ", " : "") << toml_float(xs[i]);
    }
    out_ << "]\n";
  }

  void raw(const std::string& s) { out_ << s; }

  std::string text() const { return out_.str(); }

  static std::string toml_float(double x) {
    if (x == 0) {
      x = 0;  // no "-0.0"
    }
    std::string s = exact(x);
    if (s.find_first_of(".en") == std::string::npos) {
      s += ".0";
    }
    return s;
  }

 private:
  static std::string vec_text(const Vec2d& v) {
    return "[" + toml_float(v.x()) + ", " + toml_float(v.y()) + "]";
  }

  static std::string quote(const std::string& s) {
    std::string q = "\"";
    for (char c : s) {
      if (c == '"' || c == '\\') {
        q += '\\';
      }
      q += c;
    }
    return q + "\"";
  }

  std::ostringstream out_;
};

void emit_shape(Emitter& e, const Shape& s) {
  switch (s.kind) {
    case Shape::Kind::kBox:
      e.str("shape", "box");
      e.vec("center", s.center);
      e.vec("half_extents", s.half_extents);
      e.num("angle", s.angle);
      break;
    case Shape::Kind::kCircle:
      e.str("shape", "circle");
      e.vec("center", s.center);
      e.num("radius", s.radius);
      break;
    case Shape::Kind::kPolygon:
      e.str("shape", "polygon");
      e.points("points", s.points);
      break;
    case Shape::Kind::kSegment:
      e.str("shape", "segment");
      e.points("points", s.points);
      break;
  }
}

void emit_params(Emitter& e, const vpf::Params<double>& p) {
  constexpr std::array<const char*, 5> kMethods{"vp", "apf", "dwa", "vfh", "orca"};
  const auto m = static_cast<std::size_t>(p.method);
  e.str("method", m < kMethods.size() ? kMethods[m] : "vp");
  for (const ParamField& f : param_fields()) {
    std::string k = f.key;
    if (f.range == Range::kAngle) {
      k = k.substr(0, k.size() - 4);  // radians in the canonical form
    }
    e.num(k.c_str(), p.*(f.member));
  }
  e.num("control_period", p.control_period);
  e.boolean("gnron", p.gnron);
  e.boolean("gap_close", p.gap_close);
  e.boolean("escape", p.escape);
  e.boolean("safety_arc", p.safety_arc);
  if (p.memory) {  // (only then: the texts, and the run identities, of all other runs stand)
    e.boolean("memory", p.memory);
    e.num("memory_cell", p.memory_cell);
    e.num("memory_lookahead", p.memory_lookahead);
  }
  e.str("obstacle_mode",
        p.obstacle_mode == vpf::ObstacleMode::kClosest ? "closest" : "all_clusters");
  e.str("vortex_sign", p.vortex_sign == vpf::VortexSign::kCounterClockwise ? "ccw"
                       : p.vortex_sign == vpf::VortexSign::kClockwise      ? "cw"
                       : p.vortex_sign == vpf::VortexSign::kTraffic        ? "traffic"
                       : p.vortex_sign == vpf::VortexSign::kIsland         ? "island"
                                                                           : "goal");
  e.str("omega_mode", p.omega_mode == vpf::OmegaMode::kPaperSum ? "paper_sum" : "resultant");
  e.str("speed_mode", p.speed_mode == vpf::SpeedMode::kMagnitude ? "magnitude" : "projection");
}

}  // namespace

std::string render(const Scenario& sc) {
  Emitter e;
  e.raw("# vpf canonical scenario, format 1: resolved values, SI units, angles in radians\n");
  e.str("name", sc.name);
  e.str("description", sc.description);
  e.section("[run]");
  e.num("control_period", sc.control_period);
  e.integer("substeps", sc.substeps);
  e.raw("seeds = [" + std::to_string(sc.seeds_first) + ", " + std::to_string(sc.seeds_last) +
        "]\n");
  e.section("[world]");
  e.vec("min", sc.world_min);
  e.vec("max", sc.world_max);
  e.boolean("boundary_walls", sc.boundary_walls);
  if (sc.map.kind != MapSpec::Kind::kNone) {
    // the files by their path as written and their bytes' hashes: the run directory names
    // exactly which plan it ran on, wherever the checkout lies
    const MapSpec& m = sc.map;
    e.section("[map]");
    e.str("kind", m.kind == MapSpec::Kind::kYaml    ? "yaml"
                  : m.kind == MapSpec::Kind::kImage ? "image"
                                                    : "svg");
    e.str("path", m.path);
    e.str("sha256", m.sha256);
    if (m.kind == MapSpec::Kind::kYaml) {
      e.str("image", m.image);
      e.str("image_sha256", m.image_sha256);
    }
    if (m.kind == MapSpec::Kind::kSvg) {
      e.num("scale", m.scale);
      e.vec("offset", m.svg_offset);
      e.num("flatten", m.flatten);
    } else {
      e.num("resolution", m.resolution);
      e.vec("origin", m.origin.position());
      e.num("yaw", m.origin.theta);
      e.boolean("negate", m.negate);
      e.num("occupied_thresh", m.occupied_thresh);
      e.num("free_thresh", m.free_thresh);
      e.str("mode", m.mode == MapSpec::Mode::kScale ? "scale"
                    : m.mode == MapSpec::Mode::kRaw ? "raw"
                                                    : "trinary");
      e.str("unknown", m.unknown_occupied ? "occupied" : "free");
      e.num("tolerance", m.tolerance);
    }
    e.boolean("draw_image", m.draw_image);
    e.uinteger("segments", m.data ? m.data->segment_count() : 0);
  }
  for (const Station& s : sc.stations) {
    e.section("[[stations]]");
    e.str("name", s.name);
    emit_shape(e, s.shape);
    e.points("delivery_points", s.delivery_points);
  }
  for (const Obstacle& o : sc.obstacles) {
    e.section("[[obstacles]]");
    e.str("name", o.name);
    emit_shape(e, o.shape);
  }
  for (const RobotSpec& r : sc.robots) {
    e.section("[[robots]]");
    e.str("name", r.name);
    e.str("role", to_string(r.role));
    e.str("controller", r.controller);
    e.raw("start = { x = " + Emitter::toml_float(r.start.x) +
          ", y = " + Emitter::toml_float(r.start.y) +
          ", theta = " + Emitter::toml_float(r.start.theta) + " }\n");
    e.boolean("has_goal", r.has_goal);
    e.vec("goal", r.goal);
    e.str("station", r.station);
    e.boolean("carries_pallet", r.carries_pallet);
    e.str("leader", r.leader);
    e.num("slot_range", r.slot_range);
    e.num("slot_bearing", r.slot_bearing);
    e.points("route", r.route);
    e.section("[robots.params]");
    emit_params(e, r.params);
    e.section("[robots.sensor]");
    const SensorSpec& s = r.sensor;
    e.str("kind", s.kind == SensorSpec::Kind::kSonar ? "sonar" : "laser");
    e.integer("rays", s.rays);
    e.num("fov", s.fov);
    e.num("range_min", s.range_min);
    e.num("range_max", s.range_max);
    e.raw("mount = { x = " + Emitter::toml_float(s.mount.x) +
          ", y = " + Emitter::toml_float(s.mount.y) +
          ", theta = " + Emitter::toml_float(s.mount.theta) + " }\n");
    e.nums("sonar_angles", s.sonar_angles);
    e.num("sonar_cone", s.sonar_cone);
    e.integer("sub_rays", s.sub_rays);
    e.num("noise_sigma", s.noise_sigma);
    e.num("noise_bias", s.noise_bias);
    e.num("dropout", s.dropout);
    e.num("angle_jitter", s.angle_jitter);
    e.str("labels", s.labels == SensorSpec::Labels::kNone         ? "none"
                    : s.labels == SensorSpec::Labels::kNeighbours ? "neighbours"
                                                                  : "oracle");
    e.num("label_margin", s.label_margin);
    e.num("label_depth", s.label_depth);
    if (r.role == RobotSpec::Role::kFollower) {
      e.section("[robots.leader_sensor]");
      const LeaderSensorSpec& l = r.leader_sensor;
      e.str("estimator", l.estimator == LeaderSensorSpec::Estimator::kOracle            ? "oracle"
                         : l.estimator == LeaderSensorSpec::Estimator::kRelativeHeading ? "relhead"
                                                                                        : "rb");
      e.num("range_sigma", l.range_sigma);
      e.num("bearing_sigma", l.bearing_sigma);
      e.num("heading_sigma", l.heading_sigma);
      e.num("max_range", l.max_range);
      e.boolean("line_of_sight", l.line_of_sight);
      e.num("dropout", l.dropout);
    }
    e.section("[robots.localisation]");
    const LocalisationSpec& lo = r.localisation;
    e.str("mode", lo.mode == LocalisationSpec::Mode::kOracle ? "oracle" : "model");
    e.num("rate_hz", lo.rate_hz);
    e.num("sigma_xy", lo.sigma_xy);
    e.num("sigma_theta", lo.sigma_theta);
    e.num("correlation_time", lo.correlation_time);
    e.num("odometry_sigma", lo.odometry_sigma);
    e.section("[robots.actuators]");
    e.num("a_max", r.actuators.a_max);
    e.num("alpha_max", r.actuators.alpha_max);
    e.num("latency", r.actuators.latency);
    if (r.controller == "amr") {  // the others plan nothing: no keys to write
      e.section("[robots.amr]");
      e.num("margin", r.amr.margin);
      e.num("lookahead", r.amr.lookahead);
      e.num("replan_time", r.amr.replan_time);
      e.num("progress", r.amr.progress);
    }
  }
  for (const WorldEvent& ev : sc.events) {
    e.section("[[events]]");
    e.num("time", ev.time_s);
    e.str("kind", ev.kind == WorldEvent::Kind::kAppear ? "appear"
                  : ev.kind == WorldEvent::Kind::kMove ? "move"
                                                       : "disappear");
    e.str("obstacle", ev.obstacle);
    if (ev.kind == WorldEvent::Kind::kAppear) {
      emit_shape(e, ev.shape);
    } else if (ev.kind == WorldEvent::Kind::kMove) {
      e.vec("to", ev.to);
    }
  }
  const ClutterSpec& c = sc.clutter;
  e.section("[clutter]");
  e.boolean("enabled", c.enabled);
  e.vec("area_min", c.area_min);
  e.vec("area_max", c.area_max);
  e.num("density", c.density);
  e.num("box_half_min", c.box_half_min);
  e.num("box_half_max", c.box_half_max);
  e.num("pillar_radius_min", c.pillar_radius_min);
  e.num("pillar_radius_max", c.pillar_radius_max);
  e.num("keep_clear", c.keep_clear);
  e.num("route_inflation", c.route_inflation);
  e.integer("max_attempts", c.max_attempts);
  // only for a family: every fixed layout's canonical text (and run identity) stays as it was
  if (const LayoutSpec& L = sc.layout; L.family != LayoutSpec::Family::kNone) {
    const auto ints = [&](const char* key, const std::array<int, 2>& r) {
      e.raw(std::string(key) + " = [" + std::to_string(r[0]) + ", " + std::to_string(r[1]) + "]\n");
    };
    const auto reals = [&](const char* key, const std::array<double, 2>& r) {
      e.nums(key, {r[0], r[1]});
    };
    e.section("[layout]");
    e.str("family", to_string(L.family));
    e.num("wall_thickness", L.wall_thickness);
    e.num("route_inflation", L.route_inflation);
    e.integer("max_attempts", L.max_attempts);
    ints("followers", L.followers);
    ints("rooms_x", L.rooms_x);
    ints("rooms_y", L.rooms_y);
    reals("door_width", L.door_width);
    e.num("extra_door", L.extra_door);
    reals("corridor_width", L.corridor_width);
    e.num("dead_end_goal", L.dead_end_goal);
    e.num("loops", L.loops);
    ints("robots", L.robots);
    ints("bends", L.bends);
    e.num("bay_depth", L.bay_depth);
    ints("pockets", L.pockets);
    reals("pocket_size", L.pocket_size);
    if (L.family == LayoutSpec::Family::kHall) {  // the other families' texts stay as they were
      std::string flows;
      for (const char* name : hall_flow_names(L.flows)) {
        flows += std::string(flows.empty() ? "" : ", ") + "\"" + name + "\"";
      }
      e.raw("flows = [" + flows + "]\n");
      reals("station_size", L.station_size);
      reals("aisle_width", L.aisle_width);
      e.num("station_gaps", L.station_gaps);
    }
    if (L.family == LayoutSpec::Family::kPeople) {
      ints("pedestrians", L.pedestrians);
      reals("walk_speed", L.walk_speed);
      e.num("turn_time", L.turn_time);
      e.num("turn_deg", L.turn_deg);
    }
  }
  const Randomization& z = sc.randomization;
  e.section("[randomization]");
  e.num("start_xy", z.start_xy);
  e.num("start_theta", z.start_theta);
  e.boolean("start_y_range", z.start_y_range);
  e.num("y_lo", z.y_lo);
  e.num("y_hi", z.y_hi);
  const Termination& t = sc.termination;
  e.section("[termination]");
  e.str("mode", t.mode == Termination::Mode::kPaper        ? "paper"
                : t.mode == Termination::Mode::kContinuous ? "continuous"
                                                           : "all");
  e.num("t_max", t.t_max);
  e.num("stuck_time", t.stuck_time);
  e.num("stuck_distance", t.stuck_distance);
  e.num("park_time", t.park_time);
  const CommsSpec& radio = sc.comms;
  e.section("[comms]");
  e.num("rate_hz", radio.rate_hz);
  e.num("latency_s", radio.latency_s);
  e.num("loss", radio.loss);
  e.num("position_sigma_m", radio.position_sigma);
  e.num("heading_sigma", radio.heading_sigma);
  e.num("range_m", radio.range);
  e.num("stale_s", radio.stale_s);
  return e.text();
}

}  // namespace loader

std::string canonical_text(const Scenario& scenario) {
  return scenario.canonical.empty() ? loader::render(scenario) : scenario.canonical;
}

}  // namespace vpf::sim
