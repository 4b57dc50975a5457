// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// Versions of vpfsim's dependencies, as compiled and linked (for manifest.json and --version).

#include <string>

#include "json.hpp"

namespace vpfsim {

/// {"box2d": "2.4.1", "fcl": "0.7.0", ...}.
Json dependency_versions();

/// One line: "box2d 2.4.1, fcl 0.7.0, ...".
std::string dependency_line();

}  // namespace vpfsim
