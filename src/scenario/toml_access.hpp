// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// Typed, located access to a parsed TOML document (private to src/scenario/): the loader's
/// limits, error locations ("file:line:col: key: message"), Item (one node and its key path)
/// and Tab (a table whose unknown keys are refused), plus the common value checks.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include <vpf/sim/scenario.hpp>
#include <vpf/sim/suggest.hpp>

#include "scenario/geometry.hpp"

// toml++ assertions can abort on hostile input in non-NDEBUG builds (dependencies.md §4.4); the
// loader checks what it needs itself
#ifndef TOML_ASSERT
#define TOML_ASSERT(expr) static_cast<void>(0)
#endif
#include <toml++/toml.h>

namespace vpf::sim::loader {

namespace fs = std::filesystem;
using scenario_geom::shape_distance;

inline constexpr double kPiD = 3.141592653589793;
inline constexpr double kDegToRad = kPiD / 180.0;
inline constexpr double kHuge = 1e6;  ///< largest magnitude of any number in a file
inline constexpr std::size_t kMaxFileBytes = 64u << 20;  ///< larger files are rejected unread
inline constexpr int kMaxSubsteps = 10000;
inline constexpr int kMaxRobots = 100000;
inline constexpr int kDefaultSubsteps = 5;  // method.md §1: dt_sim = T_c / 5
/// Most clutter attempts: one attempt is ~13 ms in the shipped 12 x 10 m arena, so at most
/// ~13 s per seed there (the work budget of generate_clutter() caps larger worlds).
inline constexpr std::int64_t kMaxClutterAttempts = 1000;

// ---- locations and errors ----

/// Where an error points: "file:line:col", or "--set KEY" for a node that came from an override.
struct Ctx {
  std::string file;
};

std::string where(const Ctx& ctx, const toml::source_region& src);

[[noreturn]] void fail(const Ctx& ctx, const toml::source_region& src, const std::string& key,
                       const std::string& msg);

/// A number for a message (6 significant digits).
std::string fmt(double x);

/// The shortest text that reads back as exactly x (canonical output).
std::string exact(double x);

const char* type_name(const toml::node& n);

// ---- typed access to one node ----

/// A node together with its key path (for messages).
struct Item {
  const Ctx* ctx;
  const toml::node* node;
  std::string path;

  [[noreturn]] void fail(const std::string& msg) const {
    loader::fail(*ctx, node->source(), path, msg);
  }

  void require(bool ok, const std::string& msg) const {
    if (!ok) {
      fail(msg);
    }
  }

  [[noreturn]] void wrong_type(const char* expected) const {
    fail(std::string("expected ") + expected + ", got " + type_name(*node));
  }

  /// An integer or a float, finite and of sane magnitude (never via the converting value<T>()).
  double number() const {
    double x = 0;
    if (const auto* i = node->as_integer()) {
      const std::int64_t v = i->get();
      require(v >= -static_cast<std::int64_t>(kHuge) && v <= static_cast<std::int64_t>(kHuge),
              "number " + std::to_string(v) + " is out of range (|x| <= 1e6)");
      x = static_cast<double>(v);
    } else if (const auto* f = node->as_floating_point()) {
      x = f->get();
      require(std::isfinite(x), "must be a finite number, got " + fmt(x));
      require(std::fabs(x) <= kHuge, "number " + fmt(x) + " is out of range (|x| <= 1e6)");
    } else {
      wrong_type("a number");
    }
    return x;
  }

  std::int64_t integer() const {
    const auto* i = node->as_integer();
    if (i == nullptr) {
      wrong_type("an integer");
    }
    return i->get();
  }

  bool boolean() const {
    const auto* b = node->as_boolean();
    if (b == nullptr) {
      wrong_type("a boolean (true or false)");
    }
    return b->get();
  }

  std::string string() const {
    const auto* s = node->as_string();
    if (s == nullptr) {
      wrong_type("a string");
    }
    return s->get();
  }

  const toml::table& table() const {
    const auto* t = node->as_table();
    if (t == nullptr) {
      wrong_type("a table");
    }
    return *t;
  }

  const toml::array& array() const {
    const auto* a = node->as_array();
    if (a == nullptr) {
      wrong_type("an array");
    }
    return *a;
  }

  Item at(std::size_t i) const {
    const toml::array& a = array();
    return Item{ctx, a.get(i), path + "[" + std::to_string(i) + "]"};
  }

  /// [x, y] in metres.
  Vec2d vec2() const {
    const toml::array& a = array();
    require(a.size() == 2, "expected [x, y], got an array of " + std::to_string(a.size()));
    return Vec2d(at(0).number(), at(1).number());
  }

  /// A name: 1..64 characters of [A-Za-z0-9_-].
  std::string name() const {
    const std::string s = string();
    const bool ok = !s.empty() && s.size() <= 64 && std::all_of(s.begin(), s.end(), [](char c) {
      return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_' || c == '-';
    });
    require(ok, "'" + s + "' is not a valid name (1-64 characters of A-Z a-z 0-9 _ -)");
    return s;
  }

  /// One of `choices`; returns its index.
  std::size_t choice(std::initializer_list<const char*> choices) const {
    return choice(std::vector<std::string>(choices.begin(), choices.end()));
  }

  std::size_t choice(const std::vector<std::string>& choices) const {
    const std::string s = string();
    std::string list;
    for (std::size_t i = 0; i < choices.size(); ++i) {
      if (s == choices[i]) {
        return i;
      }
      list += (i == 0 ? "" : ", ") + std::string("\"") + choices[i] + "\"";
    }
    fail("unknown value \"" + s + "\" (expected one of " + list + ")" +
         did_you_mean(s, choices, "\""));
  }
};

/// A table being read: every key taken is marked, finish() rejects the rest.
class Tab {
 public:
  Tab(const Ctx& ctx, const toml::table& t, std::string path)
      : ctx_(&ctx), t_(&t), path_(std::move(path)) {}

  const toml::table& raw() const { return *t_; }

  const std::string& path() const { return path_; }

  std::string key_path(std::string_view key) const {
    return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
  }

  /// The item at `key`, or nullopt; marks the key as known.
  std::optional<Item> get(std::string_view key) {
    used_.insert(std::string(key));
    const toml::node* n = t_->get(key);
    if (n == nullptr) {
      return std::nullopt;
    }
    return Item{ctx_, n, key_path(key)};
  }

  Item need(std::string_view key) {
    auto it = get(key);
    if (!it) {
      fail(*ctx_, t_->source(), key_path(key), "missing (required key)");
    }
    return *it;
  }

  bool has(std::string_view key) const { return t_->get(key) != nullptr; }

  [[noreturn]] void fail_here(const std::string& msg) const {
    loader::fail(*ctx_, t_->source(), path_.empty() ? "(top level)" : path_, msg);
  }

  double number(std::string_view key, double def) {
    auto it = get(key);
    return it ? it->number() : def;
  }

  bool boolean(std::string_view key, bool def) {
    auto it = get(key);
    return it ? it->boolean() : def;
  }

  /// Keys the schema does not know, or keys listed in `forbidden` with their reason.
  void finish(const std::map<std::string, std::string>& forbidden = {}) const {
    for (const auto& [k, v] : *t_) {
      const std::string key(k.str());
      if (used_.count(key) != 0) {
        continue;
      }
      const auto f = forbidden.find(key);
      const toml::source_region& src = k.source().begin.line != 0 ? k.source() : v.source();
      if (f != forbidden.end()) {
        loader::fail(*ctx_, src, key_path(key), f->second);
      }
      loader::fail(*ctx_, src, key_path(key), "unknown key" + known_keys_hint(key));
    }
  }

  /// "; did you mean 'k_t'?" for a near miss of a key this table has, else the keys it has
  /// (those the reader asked for: the schema of this table).
  [[nodiscard]] std::string known_keys_hint(const std::string& key) const {
    const std::vector<std::string> known(used_.begin(), used_.end());
    if (known.empty()) {
      return "";
    }
    if (std::string hint = did_you_mean(key, known); !hint.empty()) {
      return hint;
    }
    constexpr std::size_t kListed = 12;
    std::string list;
    for (std::size_t i = 0; i < known.size() && i < kListed; ++i) {
      list += (i == 0 ? "" : ", ") + known[i];
    }
    if (known.size() > kListed) {
      list +=
          ", ... (" + std::to_string(known.size() - kListed) + " more; data/scenarios/README.md)";
    }
    return " (keys here: " + list + ")";
  }

  void forbid(std::string_view key, const std::string& why) {
    auto it = get(key);
    if (it) {
      it->fail(why);
    }
  }

 private:
  const Ctx* ctx_;
  const toml::table* t_;
  std::string path_;
  std::set<std::string> used_;
};

// ---- value checks ----

double positive(const Item& it);

double non_negative(const Item& it);

}  // namespace vpf::sim::loader
