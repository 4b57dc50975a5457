// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// The pedestrians of a seed (the `people` family, issue #20): each walks at its constant
/// speed with random turns and is the circle obstacle of its name in the World, moved once a
/// control tick before the robots sense, so every robot sees it with its own laser and a
/// contact with it is a collision like any other.

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <vpf/sim/scenario.hpp>

#include "common/rng.hpp"
#include "world/clearance.hpp"
#include "world/world.hpp"

namespace vpf::sim {

/// Margin a pedestrian keeps from robots, other pedestrians and walls when it steps [m].
inline constexpr double kPedestrianMargin = 0.1;

class People {
 public:
  /// The scenario's pedestrians with their own streams of `seed`.
  People(const Scenario& scenario, std::uint64_t seed);

  bool empty() const noexcept { return walkers_.empty(); }

  /// The scenario's static geometry without the pedestrians (a plant's map of its floor).
  const std::vector<StaticGeom>& walls() const noexcept { return walls_; }

  /// One control period of walking from time `t` [s] over `dt` [s], in scenario order. A
  /// pedestrian due to turn turns by a normal draw of turn_deg; one whose step would come
  /// within kPedestrianMargin of a robot (where the robots stand now), a pedestrian (where it
  /// stands after its own step) or a wall stands this tick and turns to a uniform heading.
  void walk(World& world, double t, double dt);

 private:
  struct Walker {
    std::string name;
    Vec2d position{0, 0};
    double heading = 0, speed = 0, radius = 0;
    double next_turn = 0;  ///< [s]
    Rng rng{0, 0, Purpose::kPedestrian};
  };

  double turn_time_ = 1, turn_sd_ = 0;  ///< [s], [rad]
  std::vector<StaticGeom> walls_;       ///< the static geometry without the pedestrians
  std::vector<Walker> walkers_;
  std::vector<std::pair<std::string, Vec2d>> moves_;  ///< this tick's, for World
};

}  // namespace vpf::sim
