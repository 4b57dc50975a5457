// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: bytes -> the scenario loader -> the Box2D world (issue #16). Whatever the
// loader accepts, World must build: at the nominal starts and at seed 0's, with every appear,
// move and disappear event applied. A loader message without "fuzz.toml:", an exception from
// World or an abort inside Box2D is a finding. Procedural clutter is left out (its route
// checks make an input take seconds); its shapes obey the same size rules, checked at load.
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include <vpf/sim/run.hpp>
#include <vpf/sim/scenario.hpp>

#include "run/mission.hpp"
#include "world/world.hpp"

namespace {

void build_worlds(const vpf::sim::Scenario& s) {
  vpf::sim::World nominal(s);
  for (const vpf::sim::WorldEvent& ev : s.events) {
    switch (ev.kind) {
      case vpf::sim::WorldEvent::Kind::kAppear:
        (void)nominal.add_obstacle(ev.obstacle, ev.shape);
        break;
      case vpf::sim::WorldEvent::Kind::kMove:
        (void)nominal.move_obstacle(ev.obstacle, ev.to);
        break;
      case vpf::sim::WorldEvent::Kind::kDisappear:
        (void)nominal.remove_obstacle(ev.obstacle);
        break;
    }
  }
  vpf::sim::Scenario placed = s;
  const std::vector<vpf::sim::Pose2d> starts = vpf::sim::randomized_starts(s, 0);
  for (std::size_t i = 0; i < placed.robots.size() && i < starts.size(); ++i) {
    placed.robots[i].start = starts[i];
  }
  const vpf::sim::World seeded(placed);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  vpf::sim::Scenario s;
  try {
    s = vpf::sim::load_scenario_text(text, "fuzz.toml");
  } catch (const vpf::sim::ScenarioError& e) {
    if (std::string(e.what()).rfind("fuzz.toml:", 0) != 0) {
      std::abort();  // every message starts with file:line:col
    }
    return 0;
  }
  try {
    build_worlds(s);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "world_fuzz: the loader accepted what the world refuses: %s\n", e.what());
    std::abort();
  }
  return 0;
}
