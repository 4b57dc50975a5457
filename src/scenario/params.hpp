// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// Controller parameters in a scenario (private to src/scenario/): every field of vpf::Params
/// by its key with its valid range, the reader of a [controller] table, and the switches a
/// controller name stands for.

#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <vpf/params.hpp>

#include "scenario/toml_access.hpp"

namespace vpf::sim::loader {

// ---- controller parameters ----

enum class Range : std::uint8_t {
  kPositive,
  kNonNegative,
  kUnitOpen,
  kUnitHalfOpen,
  kUnitLeftOpen,
  kAtLeastOne,
  kAngle
};

struct ParamField {
  const char* key;
  double vpf::Params<double>::*member;
  Range range;
};

// every double field of vpf::Params by its name (angles: _deg, converted to radians)
const std::vector<ParamField>& param_fields();

/// Where a parameter was last set (for messages about cross-field checks).
using Origins = std::map<std::string, Item>;

/// Applies one controller table (parameters and, if allowed, `name`) onto `p`.
void apply_params(const Ctx& ctx, const toml::table& t, const std::string& path,
                  vpf::Params<double>& p, Origins& origins, std::optional<std::string>* name,
                  const char* name_forbidden_why);

/// The parameter changes a controller name stands for (method.md §2.7, §6.1): the switches
/// only a name sets (method, escape, memory), and the name's own defaults of parameters that
/// can also be set directly (stationary_time, k_t, omega_mode), except those in `given` (the
/// keys the scenario or a --set gave the robot: what a user set explicitly wins).
void apply_controller_name(const std::string& name, vpf::Params<double>& p,
                           const std::set<std::string>& given = {});

}  // namespace vpf::sim::loader
