// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// JSON for manifest.json and the per-seed metadata: nlohmann-json's ordered_json (objects keep
/// insertion order, so a manifest's bytes are stable), plus the few things vpfsim needs on top:
/// a pretty-printer with vpfsim's layout (2-space indent, arrays of scalars on one line, as
/// manifests have always been written), a strict parse that returns nullopt instead of throwing
/// and can leave out one big top-level member, and null-safe member lookups.

#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace vpfsim {

using Json = nlohmann::ordered_json;

/// A number, or null when it is not finite (JSON cannot express NaN or infinities).
inline Json json_number(double x) {
  return std::isfinite(x) ? Json(x) : Json(nullptr);
}

/// Member `key` of an object, or nullptr (also when `j` is not an object).
inline const Json* json_find(const Json& j, std::string_view key) {
  if (!j.is_object()) {
    return nullptr;
  }
  const auto it = j.find(key);
  return it == j.end() ? nullptr : &*it;
}

inline const Json* json_find(const Json* j, std::string_view key) {
  return j == nullptr ? nullptr : json_find(*j, key);
}

inline const Json* json_find(const std::optional<Json>& j, std::string_view key) {
  return j ? json_find(*j, key) : nullptr;
}

/// The string member `key`, or nullopt when it is missing or not a string.
inline std::optional<std::string> json_string(const Json* j, std::string_view key) {
  const Json* v = json_find(j, key);
  return v != nullptr && v->is_string() ? std::optional<std::string>(v->get<std::string>())
                                        : std::nullopt;
}

inline std::optional<std::string> json_string(const Json& j, std::string_view key) {
  return json_string(&j, key);
}

inline std::optional<std::string> json_string(const std::optional<Json>& j, std::string_view key) {
  return j ? json_string(*j, key) : std::nullopt;
}

/// The boolean member `key`, or nullopt.
inline std::optional<bool> json_bool(const Json* j, std::string_view key) {
  const Json* v = json_find(j, key);
  return v != nullptr && v->is_boolean() ? std::optional<bool>(v->get<bool>()) : std::nullopt;
}

inline std::optional<bool> json_bool(const Json& j, std::string_view key) {
  return json_bool(&j, key);
}

inline std::optional<bool> json_bool(const std::optional<Json>& j, std::string_view key) {
  return j ? json_bool(*j, key) : std::nullopt;
}

/// A scalar as it reads in a message: a string's text, a number's digits, true/false, null.
inline std::string json_text(const Json& v) {
  return v.is_string() ? v.get<std::string>() : v.dump();
}

namespace detail {

inline void pretty_to(std::string& out, const Json& j, int indent) {
  // scalars through nlohmann's own writer (its escaping and number format); a byte that is not
  // UTF-8 (a path is any bytes on Linux) becomes U+FFFD rather than invalid JSON
  const auto scalar = [](const Json& v) {
    return v.dump(-1, ' ', false, Json::error_handler_t::replace);
  };
  const std::string pad(static_cast<std::size_t>(indent + 2), ' ');
  if (j.is_array()) {
    if (j.empty()) {
      out += "[]";
      return;
    }
    bool scalars = true;
    for (const auto& v : j) {
      scalars = scalars && !v.is_structured();
    }
    if (scalars) {  // seed lists and argv stay on one line
      out += '[';
      for (std::size_t i = 0; i < j.size(); ++i) {
        out += i == 0 ? "" : ", ";
        out += scalar(j[i]);
      }
      out += ']';
      return;
    }
    out += "[\n";
    for (std::size_t i = 0; i < j.size(); ++i) {
      out += pad;
      pretty_to(out, j[i], indent + 2);
      out += i + 1 < j.size() ? ",\n" : "\n";
    }
    out += std::string(static_cast<std::size_t>(indent), ' ') + "]";
    return;
  }
  if (j.is_object()) {
    if (j.empty()) {
      out += "{}";
      return;
    }
    out += "{\n";
    std::size_t i = 0;
    for (const auto& [key, value] : j.items()) {
      out += pad;
      out += scalar(Json(key));
      out += ": ";
      pretty_to(out, value, indent + 2);
      out += ++i < j.size() ? ",\n" : "\n";
    }
    out += std::string(static_cast<std::size_t>(indent), ' ') + "}";
    return;
  }
  out += scalar(j);
}

}  // namespace detail

/// Pretty text with a trailing newline: 2-space indent, arrays of scalars on one line.
inline std::string json_pretty(const Json& j) {
  std::string out;
  detail::pretty_to(out, j, 0);
  out += '\n';
  return out;
}

/// Appends `j` as json_pretty() lays it out nested `indent` spaces deep (no trailing newline),
/// so that a writer can stream a long array element by element instead of building it.
inline void json_pretty_nested(std::string& out, const Json& j, int indent) {
  detail::pretty_to(out, j, indent);
}

/// Parses `text`; nullopt on any syntax error, trailing garbage or nesting deeper than 64. A
/// member of the top-level object named `skip` is checked like the rest but left out: the
/// readers of manifest.json's head (--resume, merge) then never hold its per-seed entries, a
/// tree of about a kilobyte per seed (each entry is parsed and dropped in turn).
inline std::optional<Json> json_parse(std::string_view text, std::string_view skip = {}) {
  constexpr int kMaxDepth = 64;
  bool too_deep = false;
  const Json::parser_callback_t keep = [&](int depth, Json::parse_event_t event, Json& parsed) {
    if (depth > kMaxDepth) {
      too_deep = true;
    }
    // a top-level member named `skip`: returning false for its key drops the key and its value
    return skip.empty() || event != Json::parse_event_t::key || depth != 1 || !parsed.is_string() ||
           parsed.get_ref<const std::string&>() != skip;
  };
  Json j = Json::parse(text.begin(), text.end(), keep, /*allow_exceptions=*/false);
  if (j.is_discarded() || too_deep) {
    return std::nullopt;
  }
  return j;
}

}  // namespace vpfsim
