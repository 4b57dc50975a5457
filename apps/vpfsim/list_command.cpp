// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
/// @file
/// `vpfsim list` and `vpfsim show NAME`: the built-in scenarios.

#include <algorithm>
#include <array>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <exception>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <vpf/sim/run.hpp>
#include <vpf/sim/scenario.hpp>
#include <vpf/sim/suggest.hpp>

#include "commands.hpp"

#include <unistd.h>

namespace vpfsim::cli {

namespace {

std::string range_text(const std::array<int, 2>& r) {
  return "[" + std::to_string(r[0]) + ", " + std::to_string(r[1]) + "]";
}

std::string range_text(const std::array<double, 2>& r, const char* unit) {
  std::ostringstream o;
  o << "[" << r[0] << ", " << r[1] << "] " << unit;
  return o.str();
}

/// The generator's parameters of a procedural family, one line (data/scenarios/README.md).
std::string layout_parameters(const vpf::sim::LayoutSpec& L) {
  using F = vpf::sim::LayoutSpec::Family;
  std::ostringstream o;
  o << "family " << vpf::sim::to_string(L.family) << ":";
  switch (L.family) {
    case F::kRooms:
      o << " rooms_x " << range_text(L.rooms_x) << ", rooms_y " << range_text(L.rooms_y)
        << ", door_width " << range_text(L.door_width, "m") << ", extra_door " << L.extra_door;
      break;
    case F::kMaze:
      o << " corridor_width " << range_text(L.corridor_width, "m") << ", dead_end_goal "
        << L.dead_end_goal << ", loops " << L.loops;
      break;
    case F::kCorridorTraffic:
      o << " robots " << range_text(L.robots) << ", corridor_width "
        << range_text(L.corridor_width, "m") << ", bends " << range_text(L.bends) << ", bay_depth "
        << L.bay_depth << " m";
      break;
    case F::kDeadEnds:
      o << " pockets " << range_text(L.pockets) << ", pocket_size "
        << range_text(L.pocket_size, "m");
      break;
    case F::kHall: {
      o << " robots " << range_text(L.robots) << ", flows";
      const char* sep = " ";
      for (const char* name : vpf::sim::hall_flow_names(L.flows)) {
        o << sep << name;
        sep = "|";
      }
      o << ", station_size " << range_text(L.station_size, "m") << ", aisle_width "
        << range_text(L.aisle_width, "m") << ", station_gaps " << L.station_gaps;
      break;
    }
    case F::kPeople:
      o << " robots " << range_text(L.robots) << ", pedestrians " << range_text(L.pedestrians)
        << ", walk_speed " << range_text(L.walk_speed, "m/s") << ", turn_time " << L.turn_time
        << " s, turn_deg " << L.turn_deg;
      break;
    case F::kNone:
      break;
  }
  if (L.followers[1] > 0) {
    o << ", followers " << range_text(L.followers);
  }
  o << ", wall_thickness " << L.wall_thickness << " m";
  return o.str();
}

}  // namespace

int list_command() {
  const auto list = vpf::sim::list_scenarios();
  if (list.empty()) {
    std::cerr << "vpfsim: no built-in scenarios found\n";
    return kExitOther;
  }
  std::size_t w = 0;
  for (const auto& s : list) {
    w = std::max(w, s.name.size());
  }
  for (const auto& s : list) {
    std::cout << s.name << std::string(w + 2 - s.name.size(), ' ') << s.description << "\n";
    // a procedural family: its generator's parameters on a second line
    const auto text = vpfsim::read_file(s.path);
    if (text && text->find("\n[layout]") != std::string::npos) {
      try {
        const vpf::sim::Scenario sc = vpf::sim::load_scenario(s.path);
        std::cout << std::string(w + 2, ' ') << layout_parameters(sc.layout) << "\n";
      } catch (const std::exception& e) {
        std::cout << std::string(w + 2, ' ') << "(does not load: " << e.what() << ")\n";
      }
    }
  }
  return kExitOk;
}

int show_command(const std::string& name) {
  const auto list = vpf::sim::list_scenarios();
  std::vector<std::string> names;
  for (const auto& s : list) {
    if (s.name != name) {
      names.push_back(s.name);
      continue;
    }
    const auto text = vpfsim::read_file(s.path);
    if (!text) {
      throw vpfsim::IoError("show: cannot read " + s.path);
    }
    std::cout.write(text->data(), static_cast<std::streamsize>(text->size()));
    std::cout.flush();
    if (!std::cout) {
      throw vpfsim::IoError("show: cannot write the scenario to stdout");
    }
    if (::isatty(STDOUT_FILENO) == 0) {
      std::cerr << "vpfsim: note: " << s.path << "; save it as " << name
                << ".toml to keep its name (and its hash: a scenario's name is its file name)\n";
    }
    return kExitOk;
  }
  throw vpfsim::UsageError("show: no built-in scenario '" + name + "' (see vpfsim list)" +
                           vpf::sim::did_you_mean(name, names));
}

}  // namespace vpfsim::cli
