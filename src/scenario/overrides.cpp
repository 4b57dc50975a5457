// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
/// @file
/// Overrides (--set KEY=VALUE): the key path, the value as TOML, and its place in the document.

#include "scenario/overrides.hpp"

#include <algorithm>
#include <cctype>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <vpf/params.hpp>
#include <vpf/sim/run.hpp>
#include <vpf/sim/scenario.hpp>

#include "scenario/parse.hpp"

namespace vpf::sim::loader {

namespace {

struct PathStep {
  std::string key;  // empty for an index
  std::size_t index = 0;
};

std::vector<PathStep> parse_override_path(const std::string& key) {
  const std::string where_ = "--set " + key + ": ";
  std::vector<PathStep> steps;
  std::size_t i = 0;
  const auto bad = [&](const std::string& why) {
    throw ScenarioError(where_ + "bad key path (" + why +
                        "; expected e.g. termination.t_max or robots[0].start.x)");
  };
  if (key.empty()) {
    bad("empty");
  }
  bool need_key = true;
  while (i < key.size()) {
    if (need_key) {
      std::size_t j = i;
      while (j < key.size() && (std::isalnum(static_cast<unsigned char>(key[j])) != 0 ||
                                key[j] == '_' || key[j] == '-')) {
        ++j;
      }
      if (j == i) {
        bad("a key is missing at position " + std::to_string(i + 1));
      }
      steps.push_back({key.substr(i, j - i), 0});
      i = j;
      need_key = false;
    } else if (key[i] == '.') {
      ++i;
      need_key = true;
      if (i == key.size()) {
        bad("it ends with '.'");
      }
    } else if (key[i] == '[') {
      std::size_t j = i + 1;
      while (j < key.size() && std::isdigit(static_cast<unsigned char>(key[j])) != 0) {
        ++j;
      }
      if (j == i + 1 || j >= key.size() || key[j] != ']' || j - i > 7) {
        bad("an index must be [N] with N a non-negative integer");
      }
      steps.push_back({"", static_cast<std::size_t>(std::stoul(key.substr(i + 1, j - i - 1)))});
      i = j + 1;
    } else {
      bad(std::string("unexpected character '") + key[i] + "'");
    }
  }
  return steps;
}

/// Parses VALUE as a TOML value (a bare word is taken as a string); nodes carry "--set KEY".
toml::table parse_override_value(const std::string& key, const std::string& value) {
  const std::string src = "--set " + key;
  screen_bytes(src, value.empty() ? std::string("\"\"") : value);
  if (value.find('\n') != std::string::npos) {
    throw ScenarioError(src + ": the value must be one line");
  }
  try {
    return toml::parse(std::string_view("v = " + value), std::string_view(src));
  } catch (const toml::parse_error& e) {
    const bool bare = !value.empty() && std::all_of(value.begin(), value.end(), [](char c) {
      return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_' || c == '-' || c == '.';
    }) && std::isalpha(static_cast<unsigned char>(value[0])) != 0;
    if (bare) {
      return toml::parse(std::string_view("v = \"" + value + "\""), std::string_view(src));
    }
    throw ScenarioError(src + ": the value '" + value +
                        "' is not a TOML value: " + std::string(e.description()));
  }
}

}  // namespace

void apply_override(toml::table& root, const std::string& key, const std::string& value) {
  const std::vector<PathStep> steps = parse_override_path(key);
  toml::table parsed = parse_override_value(key, value);
  const std::string src = "--set " + key;
  toml::node* cur = &root;
  std::string at;
  for (std::size_t s = 0; s < steps.size(); ++s) {
    const bool last = s + 1 == steps.size();
    const PathStep& st = steps[s];
    if (!st.key.empty()) {
      toml::table* t = cur->as_table();
      if (t == nullptr) {
        throw ScenarioError(src + ": '" + at + "' is " + type_name(*cur) +
                            ", not a table; cannot set '" + st.key + "' in it");
      }
      at += (at.empty() ? "" : ".") + st.key;
      if (last) {
        toml::node* v = parsed.get("v");
        t->insert_or_assign(toml::key(st.key, v->source()), std::move(*v));
        return;
      }
      toml::node* next = t->get(st.key);
      if (next == nullptr) {
        // a missing table on the way is created (it carries the override's location)
        toml::table fresh = toml::parse(std::string_view("v = {}"), std::string_view(src));
        toml::node* empty = fresh.get("v");
        t->insert_or_assign(toml::key(st.key, empty->source()), std::move(*empty));
        next = t->get(st.key);
      }
      cur = next;
    } else {
      toml::array* a = cur->as_array();
      if (a == nullptr) {
        throw ScenarioError(src + ": '" + at + "' is " + type_name(*cur) +
                            ", not an array; cannot index it");
      }
      if (st.index >= a->size()) {
        throw ScenarioError(src + ": index " + std::to_string(st.index) + " is out of range ('" +
                            at + "' has " + std::to_string(a->size()) + " elements)");
      }
      at += "[" + std::to_string(st.index) + "]";
      if (last) {
        toml::node* v = parsed.get("v");
        v->visit([&](auto&& n) {
          a->replace(a->cbegin() + static_cast<std::ptrdiff_t>(st.index), std::move(n));
        });
        return;
      }
      cur = a->get(st.index);
    }
  }
}

}  // namespace vpf::sim::loader
