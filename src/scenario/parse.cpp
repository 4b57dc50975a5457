// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
/// @file
/// Byte screening and TOML parsing of parse.hpp.

#include "scenario/parse.hpp"

#include <cctype>
#include <cstdio>
#include <string>
#include <string_view>

#include <vpf/params.hpp>
#include <vpf/sim/run.hpp>
#include <vpf/sim/scenario.hpp>

namespace vpf::sim::loader {

void screen_bytes(const std::string& file, const std::string& text) {
  if (text.empty()) {
    throw ScenarioError(file + ":1:1: empty scenario file");
  }
  std::size_t line = 1;
  std::size_t col = 1;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    const bool ok = c == '\n' || c == '\t' ||
                    (c == '\r' && i + 1 < text.size() && text[i + 1] == '\n') ||
                    (c >= 0x20 && c < 0x7f);
    if (!ok) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "0x%02X", c);
      throw ScenarioError(file + ":" + std::to_string(line) + ":" + std::to_string(col) +
                          ": byte " + hex +
                          (c >= 0x80 ? " is not ASCII (scenario files are plain ASCII)"
                                     : " is a control character (binary or corrupted file?)"));
    }
    if (c == '\n') {
      ++line;
      col = 1;
    } else {
      ++col;
    }
  }
}

std::string key_near(const std::string& text, std::size_t line, std::size_t col) {
  std::string table;
  std::string key;
  std::size_t n = 1;
  std::size_t b = 0;
  while (b < text.size() && n <= line) {
    std::size_t e = text.find('\n', b);
    if (e == std::string::npos) {
      e = text.size();
    }
    std::string l = text.substr(b, e - b);
    if (n == line) {
      l = l.substr(0, col > 0 ? col - 1 : 0);  // only what precedes the error on its line
    }
    const std::size_t first = l.find_first_not_of(" \t");
    l = first == std::string::npos ? "" : l.substr(first);
    if (!l.empty() && l[0] == '[') {
      const std::size_t open = l.find_first_not_of('[');
      const std::size_t close = l.find(']');
      if (open != std::string::npos && close != std::string::npos && close > open) {
        table = l.substr(open, close - open);
        key.clear();
      }
    } else if (!l.empty() && (std::isalnum(static_cast<unsigned char>(l[0])) != 0 || l[0] == '_' ||
                              l[0] == '"')) {
      const std::size_t eq = l.find('=');
      if (eq != std::string::npos) {
        std::string k = l.substr(0, eq);
        while (!k.empty() && (k.back() == ' ' || k.back() == '\t')) {
          k.pop_back();
        }
        key = k;
      }
    }
    b = e + 1;
    ++n;
  }
  if (key.empty()) {
    return table;
  }
  return table.empty() ? key : table + "." + key;
}

toml::table parse_text(const std::string& text, const std::string& file) {
  try {
    return toml::parse(std::string_view(text), std::string_view(file));
  } catch (const toml::parse_error& e) {
    const auto& b = e.source().begin;
    // "cannot redefine" points at the start of the offending key or header itself
    const bool redefine = e.description().find("redefine") != std::string_view::npos;
    const std::string near = key_near(text, b.line, redefine ? std::string::npos : b.column);
    throw ScenarioError(file + ":" + std::to_string(b.line == 0 ? 1 : b.line) + ":" +
                        std::to_string(b.column == 0 ? 1 : b.column) + ": " +
                        (near.empty() ? std::string() : near + ": ") +
                        "syntax error: " + std::string(e.description()));
  }
}

}  // namespace vpf::sim::loader
