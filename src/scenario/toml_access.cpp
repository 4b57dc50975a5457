// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
/// @file
/// Error locations, number texts and value checks of toml_access.hpp.

#include "scenario/toml_access.hpp"

#include <charconv>
#include <cstdio>
#include <string>

#include <vpf/params.hpp>
#include <vpf/sim/run.hpp>
#include <vpf/sim/scenario.hpp>

namespace vpf::sim::loader {

std::string where(const Ctx& ctx, const toml::source_region& src) {
  if (src.path && src.path->rfind("--set ", 0) == 0) {
    return *src.path;
  }
  if (src.begin.line == 0) {
    return ctx.file + ":1:1";
  }
  return ctx.file + ":" + std::to_string(src.begin.line) + ":" + std::to_string(src.begin.column);
}

[[noreturn]] void fail(const Ctx& ctx, const toml::source_region& src, const std::string& key,
                       const std::string& msg) {
  const std::string at = where(ctx, src);
  if (at == "--set " + key) {
    throw ScenarioError(at + ": " + msg);  // the override names the key already
  }
  throw ScenarioError(at + ": " + key + ": " + msg);
}

std::string fmt(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", x);
  return buf;
}

std::string exact(double x) {
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, res.ptr);
}

const char* type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::table:
      return "a table";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a float";
    case toml::node_type::boolean:
      return "a boolean";
    case toml::node_type::date:
      return "a date";
    case toml::node_type::time:
      return "a time";
    case toml::node_type::date_time:
      return "a date-time";
    default:
      return "nothing";
  }
}

double positive(const Item& it) {
  const double x = it.number();
  it.require(x > 0, "must be > 0, got " + fmt(x));
  return x;
}

double non_negative(const Item& it) {
  const double x = it.number();
  it.require(x >= 0, "must be >= 0, got " + fmt(x));
  return x;
}

}  // namespace vpf::sim::loader
