// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: bytes -> the strict scenario loader -> a validated scenario or a clean
// ScenarioError whose message names the file. Anything else (a crash, another exception, UB)
// is a finding.
#include <cstdlib>
#include <string>

#include <vpf/sim/run.hpp>
#include <vpf/sim/scenario.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const vpf::sim::Scenario s = vpf::sim::load_scenario_text(text, "fuzz.toml");
    if (s.robots.empty()) {
      std::abort();  // the loader promises at least one robot
    }
  } catch (const vpf::sim::ScenarioError& e) {
    if (std::string(e.what()).rfind("fuzz.toml:", 0) != 0) {
      std::abort();  // every message starts with file:line:col
    }
  }
  return 0;
}
