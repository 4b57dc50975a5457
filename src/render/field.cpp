// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
/// @file
/// command_field() and render_field_svg(): the velocity command of the VP controller across the
/// free space of a scenario.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <vpf/controller.hpp>
#include <vpf/sim/render.hpp>
#include <vpf/sim/run.hpp>
#include <vpf/sim/scenario.hpp>

#include "map/map_query.hpp"
#include "render/legend.hpp"
#include "render/world_layer.hpp"
#include "run/mission.hpp"
#include "world/world.hpp"

namespace vpf::sim {

// the picture helpers of src/render/*.hpp, used throughout this file
using namespace draw;  // NOLINT(google-build-using-namespace)

// ---- the command field --------------------------------------------------------------------

namespace {

using GoalCtl = vpf::GoalController<double, kMaxRays>;

/// The field's colour map stops short of viridis' pale yellow, which is hard to see on white.
constexpr double kFieldTop = 0.82;

/// The world at time t: scenario geometry, this seed's clutter, events up to t applied, one
/// robot (index 0 of the returned world) parked outside while events are applied.
struct FieldWorld {
  Scenario solo;
  std::unique_ptr<World> world;
  std::vector<std::string> names;  ///< named obstacles present at t (for drawing)
};

FieldWorld field_world(const Scenario& sc, int robot, double time_s, std::uint64_t seed) {
  FieldWorld fw;
  fw.solo = sc;
  fw.solo.robots = {sc.robots[static_cast<std::size_t>(robot)]};
  fw.world = std::make_unique<World>(fw.solo, seed_clutter(sc, seed));
  const Vec2d far = sc.world_max + Vec2d(1000, 1000);
  fw.world->set_robot_pose(0, {far.x(), far.y(), 0});
  fw.world->sync();
  for (const auto& o : sc.obstacles) {
    fw.names.push_back(o.name);
  }
  for (const auto& ev : sc.events) {
    if (ev.time_s <= time_s + 1e-9) {
      (void)apply_event(*fw.world, ev, 0.0);
      if (ev.kind == WorldEvent::Kind::kAppear &&
          std::find(fw.names.begin(), fw.names.end(), ev.obstacle) == fw.names.end()) {
        fw.names.push_back(ev.obstacle);
      }
    }
  }
  fw.world->sync();
  return fw;
}

Vec2d field_goal(const Scenario& sc, int robot) {
  if (robot < 0 || static_cast<std::size_t>(robot) >= sc.robots.size()) {
    throw std::invalid_argument("field: robot index " + std::to_string(robot) +
                                " out of range (scenario has " + std::to_string(sc.robots.size()) +
                                " robots)");
  }
  Vec2d g = route_targets(sc)[static_cast<std::size_t>(robot)];
  if (!std::isfinite(g.x()) || !std::isfinite(g.y())) {
    throw std::invalid_argument("field: robot '" + sc.robots[static_cast<std::size_t>(robot)].name +
                                "' has no goal (nor a leader with one)");
  }
  return g;
}

}  // namespace

namespace {

/// One robot probing the field: the world, its sensor and a controller reset per point.
struct FieldProbe {
  World& world;
  const RobotSpec& spec;
  GoalCtl& ctl;
  Scan& scan;
  Vec2d goal;
  double dt = 0.1;
  double turn = 0.5;  ///< tau_h / k_h: heading change that cancels a turn rate [s]
  int iterations = 8;

  /// The converged heading and the command at p (the robot's disc is known to be free).
  void at(FieldSample& fs) {
    const Vec2d d = goal - fs.p;
    double theta = d.norm() > 1e-9 ? std::atan2(d.y(), d.x()) : 0.0;
    vpf::Command<double> cmd{};
    for (int it = 0; it < iterations; ++it) {
      const Pose2d pose{fs.p.x(), fs.p.y(), theta};
      world.set_robot_pose(0, pose);
      world.sync();
      scan_robot(world, 0, spec.sensor, nullptr, scan);
      ctl.reset();
      const vpf::Status st = ctl.step(pose, goal, scan, dt, cmd);
      fs.mode = vpf::to_string(ctl.info().mode);
      if (st != vpf::Status::kOk && st != vpf::Status::kClusterOverflow) {
        cmd = {};
        break;
      }
      // omega = k_h (resultant angle - heading) / tau_h: turn onto the resultant and repeat
      if (std::abs(cmd.omega) < 1e-3 || it + 1 == iterations) {
        break;
      }
      theta = wrap_angle(theta + cmd.omega * turn);
    }
    fs.heading = theta;
    fs.v = cmd.v;
    fs.omega = cmd.omega;
  }
};

}  // namespace

std::vector<FieldSample> command_field(const Scenario& sc, int robot, double time_s,
                                       const FieldOptions& o) {
  const Vec2d goal = field_goal(sc, robot);
  const RobotSpec& spec = sc.robots[static_cast<std::size_t>(robot)];
  FieldWorld fw = field_world(sc, robot, time_s, o.seed);
  const vpf::Params<double> params = resolve_params(spec, sc.control_period);
  auto ctl = std::make_unique<GoalCtl>(params);
  auto scan = std::make_unique<Scan>();
  FieldProbe probe{*fw.world,
                   spec,
                   *ctl,
                   *scan,
                   goal,
                   sc.control_period,
                   params.tau_h / std::max(params.k_h, 1e-9),
                   std::max(o.heading_iterations, 1)};

  // grid over the world, coarsened so that it never exceeds ~40000 points
  const Vec2d lo = sc.world_min, hi = sc.world_max;
  double cell = o.cell_m > 0 ? o.cell_m : 0.25;
  cell = std::max(cell, std::sqrt((hi - lo).prod() / 40000.0));
  const int nx = std::max(1, static_cast<int>(std::floor((hi.x() - lo.x()) / cell)));
  const int ny = std::max(1, static_cast<int>(std::floor((hi.y() - lo.y()) / cell)));
  const double ox = lo.x() + 0.5 * ((hi.x() - lo.x()) - (nx - 1) * cell);
  const double oy = lo.y() + 0.5 * ((hi.y() - lo.y()) - (ny - 1) * cell);

  std::vector<FieldSample> out;
  out.reserve(static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny));
  // a traced map's segments have no inside: its occupied cells (closed shapes) are not free
  std::optional<map::MapQuery> plan;
  if (sc.map.data) {
    plan.emplace(*sc.map.data);
  }
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      FieldSample fs;
      fs.p = Vec2d(ox + i * cell, oy + j * cell);
      fs.free = fw.world->nearest_static(fs.p, params.radius).clearance > 0 &&
                !(plan && plan->inside(fs.p));
      if (fs.free) {
        probe.at(fs);
      }
      out.push_back(fs);
    }
  }
  return out;
}

std::string render_field_svg(const Scenario& sc, int robot, double time_s, const FieldOptions& o) {
  const std::vector<FieldSample> field = command_field(sc, robot, time_s, o);
  const RobotSpec& spec = sc.robots[static_cast<std::size_t>(robot)];
  const Vec2d goal = field_goal(sc, robot);
  const vpf::Params<double> params = resolve_params(spec, sc.control_period);
  const View v =
      make_view(sc.world_min, sc.world_max, o.map_width_px, o.max_map_height_px, kLeft, kTop + 20);
  const double width = kLeft + v.width() + 150;
  const double height = v.top + v.height() + kBottom;
  const std::string title = sc.name + " · velocity-command field of " + spec.name + " (" +
                            spec.controller + ") at t = " + seconds(time_s);

  Writer w;
  svg_begin(w, width, height, title);
  title_block(w, kLeft, title,
              "Arrows: direction of the controller's resultant velocity (the heading at which it "
              "stops turning, ω = 0); length and colour:",
              "the forward speed v it commands there. A fresh controller per point (no latched "
              "sides, no trap escape), noise-free scan,");
  text(w, kLeft, 96,
       "other robots left out. Dots: v < 2 % of v_max (the robot stops or only turns).", 14,
       "start", "normal", "#555555");
  draw_frame(w, v, sc);
  draw_axes(w, v);

  // the world at time t
  FieldWorld fw = field_world(sc, robot, time_s, o.seed);
  std::vector<Drawn> items;
  for (const auto& name : fw.names) {
    if (const Shape* s = fw.world->obstacle_shape(name)) {
      items.push_back({name, *s, Drawn::Kind::kObstacle, "", nullptr});
    }
  }
  for (const auto& c : seed_clutter(sc, o.seed)) {
    items.push_back({c.name, c.shape, Drawn::Kind::kClutter, "", nullptr});
  }
  for (const auto& s : sc.stations) {
    if (const Shape* sh = fw.world->obstacle_shape(s.name)) {
      items.push_back({s.name, *sh, Drawn::Kind::kStation, "", &s});
    }
  }
  draw_world(w, v, items);

  // arrows
  double cell = 0;
  if (field.size() >= 2) {
    for (std::size_t k = 1; k < field.size() && cell <= 0; ++k) {
      cell = std::abs(field[k].p.x() - field[0].p.x());
    }
  }
  if (cell <= 0) {
    cell = o.cell_m;
  }
  const double vmax = params.v_max;
  const double len_max = 0.9 * cell * v.s;
  w.open("g", {{"id", "field"}});
  for (const auto& fs : field) {
    if (!fs.free) {
      continue;
    }
    const double t = std::clamp(fs.v / vmax, 0.0, 1.0);
    const std::string col = svg::hex(svg::viridis(kFieldTop * t));
    const double cx = v.px(fs.p.x()), cy = v.py(fs.p.y());
    if (t < 0.02) {
      w.leaf("circle", {{"cx", num(cx)}, {"cy", num(cy)}, {"r", "2.2"}, {"fill", col}});
      continue;
    }
    const double len = std::max(len_max * t, 4.0);
    const double ux = std::cos(fs.heading), uy = -std::sin(fs.heading);
    arrow(w, cx - 0.5 * len * ux, cy - 0.5 * len * uy, cx + 0.5 * len * ux, cy + 0.5 * len * uy,
          std::clamp(0.35 * len_max, 4.0, 9.0), col, std::clamp(0.06 * len_max, 1.2, 2.2));
  }
  w.close("g");

  // goal and the robot's start
  footprint(w, v, spec.start.x, spec.start.y, spec.start.theta, params.radius, "#d55e00", 0.15,
            2.5);
  text(w, v.px(spec.start.x), v.py(spec.start.y) - params.radius * v.s - 6, spec.name + " start",
       14, "middle", "bold", "#d55e00", true);
  goal_marker(w, v.px(goal.x()), v.py(goal.y()), "#d55e00");
  text(w, v.px(goal.x()) + 10, v.py(goal.y()) - 10, "goal", 14, "start", "bold", "#d55e00", true);
  colour_bar(w, v.left + v.width() + 24, v.top, std::min(v.height(), 320.0), 0, vmax,
             "commanded speed v [m/s]", false, kFieldTop);
  draw_scale_bar(w, v, v.top + v.height() + 62);
  w.close("svg");
  return w.str();
}

}  // namespace vpf::sim
