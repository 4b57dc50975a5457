// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// A scenario's bytes to a TOML table (private to src/scenario/): byte screening and parsing
/// with located syntax errors.

#include <cstddef>
#include <string>

#include "scenario/toml_access.hpp"

namespace vpf::sim::loader {

// ---- files, bytes, overrides ----

/// Rejects bytes toml++ 3.3.0 mishandles (>= 0x80) and control characters, with line:col.
void screen_bytes(const std::string& file, const std::string& text);

/// The key a syntax error at `line` is most likely in: the last `key =` at or before that line,
/// under the last [table] header (a heuristic: the parser itself does not name keys).
std::string key_near(const std::string& text, std::size_t line, std::size_t col);

toml::table parse_text(const std::string& text, const std::string& file);

}  // namespace vpf::sim::loader
