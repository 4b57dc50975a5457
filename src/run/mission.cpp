// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
/// @file
/// Per-seed set-up of a run (parameters by controller name, start poses) and world events.
#include "run/mission.hpp"

#include <cmath>
#include <string>

#include "common/rng.hpp"
#include "scenario/params.hpp"

namespace vpf::sim {

vpf::Params<double> resolve_params(const RobotSpec& spec, double control_period) {
  vpf::Params<double> p = spec.params;
  if (std::isfinite(control_period) && control_period > 0) {
    p.control_period = control_period;
  }
  // the safety layer brakes with the robot's own drive, as firmware is configured from the
  // drive's datasheet (an ideal drive, a_max = 0, stops at once)
  p.a_brake = spec.actuators.a_max;
  p.command_latency = spec.actuators.latency;
  p.turn_accel = spec.actuators.alpha_max;
  if (!spec.controller.empty()) {
    // as the loader does (for followers too); a RobotSpec built in code has only the name
    loader::apply_controller_name(spec.controller, p, spec.params_given);
  }
  return p;
}

std::vector<Pose2d> randomized_starts(const Scenario& scenario, std::uint64_t seed) {
  const auto& rz = scenario.randomization;
  const std::vector<StaticGeom> geoms = scenario_geoms(scenario);
  std::vector<Pose2d> out;
  out.reserve(scenario.robots.size());
  for (std::size_t i = 0; i < scenario.robots.size(); ++i) {
    const auto& spec = scenario.robots[i];
    const double r = spec.params.radius;
    Rng rng(seed, robot_key(spec.name.c_str()), Purpose::kStartPose);
    auto fits = [&](const Pose2d& p) {
      for (const auto& g : geoms) {
        if (disc_clearance(g, p.position(), r) < 0.01) {
          return false;
        }
      }
      for (std::size_t j = 0; j < out.size(); ++j) {
        if (disc_disc(p.position(), r, out[j].position(), scenario.robots[j].params.radius) <
            0.01) {
          return false;
        }
      }
      return true;
    };
    Pose2d chosen = spec.start;
    for (int attempt = 0; attempt < 16; ++attempt) {
      Pose2d p = spec.start;
      const double dx = rng.uniform(-rz.start_xy, rz.start_xy);
      const double dy = rng.uniform(-rz.start_xy, rz.start_xy);
      const double dth = rng.uniform(-rz.start_theta, rz.start_theta);
      const double y_range = rng.uniform(rz.y_lo, rz.y_hi);
      p.x += dx;
      p.y = rz.start_y_range ? y_range : p.y + dy;
      p.theta = vpf::wrap(p.theta + dth);
      if (fits(p)) {
        chosen = p;
        break;
      }
    }
    out.push_back(chosen);
  }
  return out;
}

bool apply_event(World& world, const WorldEvent& event, double margin) {
  switch (event.kind) {
    case WorldEvent::Kind::kAppear:
      if (world.obstacle_shape(event.obstacle) != nullptr) {
        return true;  // the name exists already: nothing to add
      }
      if (!world.footprint_free(event.shape, margin)) {
        return false;
      }
      world.add_obstacle(event.obstacle, event.shape);
      return true;
    case WorldEvent::Kind::kMove: {
      const Shape* cur = world.obstacle_shape(event.obstacle);
      if (cur == nullptr) {
        return true;
      }
      if (!world.footprint_free(World::moved(*cur, event.to), margin)) {
        return false;
      }
      world.move_obstacle(event.obstacle, event.to);
      return true;
    }
    case WorldEvent::Kind::kDisappear:
      world.remove_obstacle(event.obstacle);
      return true;
  }
  return true;
}

}  // namespace vpf::sim
