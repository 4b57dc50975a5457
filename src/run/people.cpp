// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
/// @file
/// Pedestrians of the `people` family: constant speed, random turns, never a step into anything.
#include "run/people.hpp"

#include <algorithm>
#include <cmath>

#include <vpf/types.hpp>

#include "scenario/clutter.hpp"

namespace vpf::sim {

namespace {

constexpr double kPi = 3.141592653589793;

/// Time to the next turn: exponential with mean `mean` [s].
double turn_gap(Rng& rng, double mean) {
  return -mean * std::log(1.0 - rng.u01());
}

}  // namespace

People::People(const Scenario& scenario, std::uint64_t seed)
    : turn_time_(scenario.layout.turn_time), turn_sd_(scenario.layout.turn_deg * kPi / 180) {
  if (scenario.pedestrians.empty()) {
    return;
  }
  Scenario without = scenario;
  without.obstacles.erase(std::remove_if(without.obstacles.begin(), without.obstacles.end(),
                                         [&](const Obstacle& o) {
                                           return std::any_of(scenario.pedestrians.begin(),
                                                              scenario.pedestrians.end(),
                                                              [&](const Pedestrian& q) {
                                                                return q.name == o.name;
                                                              });
                                         }),
                          without.obstacles.end());
  walls_ = scenario_geoms(without);
  for (const Pedestrian& q : scenario.pedestrians) {
    Walker w;
    w.name = q.name;
    w.position = q.start;
    w.heading = q.heading;
    w.speed = q.speed;
    w.radius = q.radius;
    w.rng = Rng(seed, robot_key(q.name.c_str()), Purpose::kPedestrian);
    w.next_turn = turn_gap(w.rng, turn_time_);
    walkers_.push_back(std::move(w));
  }
}

void People::walk(World& world, double t, double dt) {
  moves_.clear();
  for (std::size_t k = 0; k < walkers_.size(); ++k) {
    Walker& w = walkers_[k];
    if (t >= w.next_turn) {
      w.heading = vpf::wrap(w.heading + w.rng.normal(0.0, turn_sd_));
      w.next_turn = t + turn_gap(w.rng, turn_time_);
    }
    const Vec2d next = w.position + w.speed * dt * vpf::unit(w.heading);
    bool free = std::all_of(walls_.begin(), walls_.end(), [&](const StaticGeom& g) {
      return disc_clearance(g, next, w.radius) >= kPedestrianMargin;
    });
    for (std::size_t j = 0; free && j < walkers_.size(); ++j) {
      free = j == k || (walkers_[j].position - next).norm() >=
                           walkers_[j].radius + w.radius + kPedestrianMargin;
    }
    for (int i = 0; free && i < world.robot_count(); ++i) {
      free = (world.robot_pose(i).position() - next).norm() >=
             world.robot_radius(i) + w.radius + kPedestrianMargin;
    }
    if (free) {
      w.position = next;
      moves_.emplace_back(w.name, next);
    } else {
      w.heading = w.rng.uniform(-kPi, kPi);
    }
  }
  world.move_obstacles(moves_);
}

}  // namespace vpf::sim
