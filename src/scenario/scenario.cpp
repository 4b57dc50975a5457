// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
/// @file
/// The scenario loader's entry points (vpf/sim/scenario.hpp): load a file or a text, with
/// overrides and a controller, into a validated Scenario. The format is documented key by key
/// in data/scenarios/README.md; the pieces are in src/scenario/*.hpp.

#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <vpf/params.hpp>
#include <vpf/sim/run.hpp>
#include <vpf/sim/scenario.hpp>

#include "scenario/builder.hpp"
#include "scenario/canonical.hpp"
#include "scenario/lookup.hpp"
#include "scenario/overrides.hpp"
#include "scenario/parse.hpp"

namespace vpf::sim {

// the loader's pieces (src/scenario/*.hpp), used throughout this file
using namespace loader;  // NOLINT(google-build-using-namespace)

std::vector<std::string> controller_names() {
  return {"vpf", "vpf-reactive", "vpf-paper", "vpf-kt0", "apf",       "agv",
          "dwa", "vfh",          "amr",       "orca",    "vpf-memory"};
}

Scenario load_scenario(const std::string& name_or_path,
                       const std::vector<std::pair<std::string, std::string>>& overrides,
                       const std::string& controller) {
  const fs::path path = resolve(name_or_path);
  return load_scenario_text(read_file(path), path.string(), overrides, controller);
}

Scenario load_scenario_text(const std::string& text, const std::string& file,
                            const std::vector<std::pair<std::string, std::string>>& overrides,
                            const std::string& controller) {
  const fs::path path(file);
  const Ctx ctx{file};
  screen_bytes(ctx.file, text);
  toml::table root = parse_text(text, ctx.file);
  for (const auto& [key, value] : overrides) {
    apply_override(root, key, value);
  }
  Builder b(ctx, root, controller);
  b.sc.name = path.stem().string();
  b.sc.source_path = ctx.file;
  b.build();
  b.choose_substeps();
  b.sc.canonical = render(b.sc);
  return std::move(b.sc);
}

std::string scenario_name(const Scenario& scenario) {
  return scenario.name;
}

std::pair<std::uint64_t, std::uint64_t> default_seeds(const Scenario& scenario) {
  return {scenario.seeds_first, scenario.seeds_last};
}

}  // namespace vpf::sim
