// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// Where scenarios are found (private to src/scenario/): a name or a path to a file, and its
/// bytes.

#include <filesystem>
#include <string>

#include "scenario/toml_access.hpp"

namespace vpf::sim::loader {

fs::path resolve(const std::string& name_or_path);

std::string read_file(const fs::path& p);

}  // namespace vpf::sim::loader
