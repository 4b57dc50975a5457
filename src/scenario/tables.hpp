// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// Readers of the tables that several entries share (private to src/scenario/): a shape (of an
/// obstacle, station or appear event), a range sensor and a leader sensor, and the raw robot
/// record read before cross references are resolved.

#include <optional>
#include <string>

#include <vpf/sim/scenario.hpp>

#include "scenario/params.hpp"
#include "scenario/toml_access.hpp"

namespace vpf::sim::loader {

// ---- shapes ----

/// Reads the shape keys of an obstacle, station or appear event (shape defaults to "box").
Shape read_shape(Tab& t);

/// The name of a shape-bearing entry that a check collided with, for messages.
struct NamedShape {
  std::string what;  // "station 'E1'"
  const Shape* shape;
};

// ---- robots (raw, before cross references are resolved) ----

struct RawRobot {
  RobotSpec spec;
  const toml::table* table = nullptr;
  std::string path;
  std::optional<Item> start_item, goal_item, leader_item, delivery_item;
  std::optional<std::string> controller_name;  // per-robot name
  Origins origins;
  double free_start = -1;  ///< start = { free = c }: a random free start, clearance c [m]
};

void read_sensor(const Ctx& ctx, const toml::table& t, const std::string& path, SensorSpec& s,
                 Origins& origins);

void read_leader_sensor(const Ctx& ctx, const toml::table& t, const std::string& path,
                        LeaderSensorSpec& s);

/// [localisation] and [actuators] (issue #19); `control_period` checks the latency.
void read_localisation(const Ctx& ctx, const toml::table& t, const std::string& path,
                       LocalisationSpec& s);
/// [amr] (top level, or a robot's own): AmrSpec.
void read_amr(const Ctx& ctx, const toml::table& t, const std::string& path, AmrSpec& s);

void read_actuators(const Ctx& ctx, const toml::table& t, const std::string& path,
                    double control_period, ActuatorSpec& s);

}  // namespace vpf::sim::loader
