// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// --set KEY=VALUE on a parsed document (private to src/scenario/).

#include <string>

#include "scenario/toml_access.hpp"

namespace vpf::sim::loader {

void apply_override(toml::table& root, const std::string& key, const std::string& value);

}  // namespace vpf::sim::loader
