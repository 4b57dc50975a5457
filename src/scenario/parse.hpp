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

/// Rejects, with line:col, control characters, bytes that are not valid UTF-8, and non-ASCII
/// text anywhere but in comments and string values (keys stay ASCII, quoted ones too), plus the
/// few places inside strings where toml++ 3.3.0 mishandles it (dependencies.md §4.4).
void screen_bytes(const std::string& file, const std::string& text);

/// The key a syntax error at `line` is most likely in: the last `key =` at or before that line,
/// under the last [table] header (a heuristic: the parser itself does not name keys).
std::string key_near(const std::string& text, std::size_t line, std::size_t col);

toml::table parse_text(const std::string& text, const std::string& file);

}  // namespace vpf::sim::loader
