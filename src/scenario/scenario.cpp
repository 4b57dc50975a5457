// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
/// @file
/// Strict TOML scenarios (toml++ 3.3.0): lookup, byte screening, overrides, validation of every
/// key and every invariant of vpf/sim/scenario.hpp, and the canonical rendering. The format is
/// documented key by key in data/scenarios/README.md.

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include <vpf/params.hpp>
#include <vpf/sim/run.hpp>
#include <vpf/sim/scenario.hpp>

#include "run/mission.hpp"
#include "scenario/geometry.hpp"
#include "world/shape_rules.hpp"

// toml++ assertions can abort on hostile input in non-NDEBUG builds (dependencies.md §4.4); the
// loader checks what it needs itself
#ifndef TOML_ASSERT
#define TOML_ASSERT(expr) static_cast<void>(0)
#endif
#include <toml++/toml.h>

namespace vpf::sim {
namespace {

namespace fs = std::filesystem;
using scenario_geom::shape_distance;

constexpr double kPiD = 3.141592653589793;
constexpr double kDegToRad = kPiD / 180.0;
constexpr double kHuge = 1e6;                     ///< largest magnitude of any number in a file
constexpr std::size_t kMaxFileBytes = 64u << 20;  ///< larger files are rejected unread
constexpr int kMaxSubsteps = 10000;
constexpr int kMaxRobots = 100000;
constexpr int kDefaultSubsteps = 5;  // method.md §1: dt_sim = T_c / 5
/// Most clutter attempts: one attempt is ~13 ms in the shipped 12 x 10 m arena, so at most
/// ~13 s per seed there (the work budget of generate_clutter() caps larger worlds).
constexpr std::int64_t kMaxClutterAttempts = 1000;

// ---- locations and errors ----

/// Where an error points: "file:line:col", or "--set KEY" for a node that came from an override.
struct Ctx {
  std::string file;
};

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

/// A number for a message (6 significant digits).
std::string fmt(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", x);
  return buf;
}

/// The shortest text that reads back as exactly x (canonical output).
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

// ---- typed access to one node ----

/// A node together with its key path (for messages).
struct Item {
  const Ctx* ctx;
  const toml::node* node;
  std::string path;

  [[noreturn]] void fail(const std::string& msg) const {
    vpf::sim::fail(*ctx, node->source(), path, msg);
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
    const std::string s = string();
    std::size_t i = 0;
    std::string list;
    for (const char* c : choices) {
      if (s == c) {
        return i;
      }
      list += (i == 0 ? "" : ", ") + std::string("\"") + c + "\"";
      ++i;
    }
    fail("unknown value \"" + s + "\" (expected one of " + list + ")");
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
    vpf::sim::fail(*ctx_, t_->source(), path_.empty() ? "(top level)" : path_, msg);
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
        vpf::sim::fail(*ctx_, src, key_path(key), f->second);
      }
      vpf::sim::fail(*ctx_, src, key_path(key), "unknown key");
    }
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

// ---- controller parameters ----

enum class Range : std::uint8_t {
  kPositive,
  kNonNegative,
  kUnitOpen,
  kUnitHalfOpen,
  kUnitLeftOpen,
  kAtLeastOne,
  kAngle
};

struct ParamField {
  const char* key;
  double vpf::Params<double>::*member;
  Range range;
};

// every double field of vpf::Params by its name (angles: _deg, converted to radians)
const std::vector<ParamField>& param_fields() {
  using P = vpf::Params<double>;
  static const std::vector<ParamField> fields = {
      {"radius", &P::radius, Range::kPositive},
      {"v_max", &P::v_max, Range::kPositive},
      {"v_min", &P::v_min, Range::kNonNegative},
      {"omega_max", &P::omega_max, Range::kPositive},
      {"k_a", &P::k_a, Range::kNonNegative},
      {"rho_gr", &P::rho_gr, Range::kPositive},
      {"eps_goal", &P::eps_goal, Range::kPositive},
      {"rho_or", &P::rho_or, Range::kPositive},
      {"k_n", &P::k_n, Range::kNonNegative},
      {"k_t", &P::k_t, Range::kNonNegative},
      {"rho_floor", &P::rho_floor, Range::kPositive},
      {"d_link", &P::d_link, Range::kPositive},
      {"d_assoc", &P::d_assoc, Range::kNonNegative},
      {"tau_tie", &P::tau_tie, Range::kUnitHalfOpen},
      {"release_factor", &P::release_factor, Range::kAtLeastOne},
      {"release_time", &P::release_time, Range::kNonNegative},
      {"k_h", &P::k_h, Range::kNonNegative},
      {"tau_h", &P::tau_h, Range::kPositive},
      {"k_o", &P::k_o, Range::kNonNegative},
      {"c_stop", &P::c_stop, Range::kNonNegative},
      {"c_slow", &P::c_slow, Range::kNonNegative},
      {"safety_sector_deg", &P::safety_sector, Range::kAngle},
      {"rho_rr", &P::rho_rr, Range::kPositive},
      {"k_nr", &P::k_nr, Range::kNonNegative},
      {"k_tr", &P::k_tr, Range::kNonNegative},
      {"trap_window", &P::trap_window, Range::kPositive},
      {"trap_progress", &P::trap_progress, Range::kUnitOpen},
      {"leave_margin", &P::leave_margin, Range::kNonNegative},
      {"c_ref", &P::c_ref, Range::kPositive},
      {"k_c", &P::k_c, Range::kNonNegative},
      {"circulation_timeout", &P::circulation_timeout, Range::kPositive},
      {"loop_radius", &P::loop_radius, Range::kNonNegative},
      {"traffic_clearance", &P::traffic_clearance, Range::kNonNegative},
      {"traffic_patience", &P::traffic_patience, Range::kNonNegative},
      {"stationary_time", &P::stationary_time, Range::kNonNegative},
      {"stall_time", &P::stall_time, Range::kNonNegative},
      {"apf_d_star", &P::apf_d_star, Range::kPositive},
      {"apf_rho0", &P::apf_rho0, Range::kPositive},
      {"apf_eta", &P::apf_eta, Range::kNonNegative},
      {"offset_d", &P::offset_d, Range::kPositive},
      {"a1", &P::a1, Range::kPositive},
      {"a2", &P::a2, Range::kPositive},
      {"est_alpha", &P::est_alpha, Range::kUnitLeftOpen},
      {"est_v_threshold", &P::est_v_threshold, Range::kNonNegative},
      {"est_window", &P::est_window, Range::kPositive},
      {"slot_seek_time", &P::slot_seek_time, Range::kNonNegative},
      {"slot_seek_near", &P::slot_seek_near, Range::kPositive},
      {"dead_reckon_time", &P::dead_reckon_time, Range::kNonNegative},
      {"agv_lookahead", &P::agv_lookahead, Range::kPositive},
      {"agv_safety_distance", &P::agv_safety_distance, Range::kPositive},
      {"agv_safety_sector_deg", &P::agv_safety_sector, Range::kAngle},
  };
  return fields;
}

/// Where a parameter was last set (for messages about cross-field checks).
using Origins = std::map<std::string, Item>;

/// Applies one controller table (parameters and, if allowed, `name`) onto `p`.
void apply_params(const Ctx& ctx, const toml::table& t, const std::string& path,
                  vpf::Params<double>& p, Origins& origins, std::optional<std::string>* name,
                  const char* name_forbidden_why) {
  Tab tab(ctx, t, path);
  for (const ParamField& f : param_fields()) {
    auto it = tab.get(f.key);
    if (!it) {
      continue;
    }
    const double x = it->number();
    switch (f.range) {
      case Range::kPositive:
        it->require(x > 0, "must be > 0, got " + fmt(x));
        break;
      case Range::kNonNegative:
        it->require(x >= 0, "must be >= 0, got " + fmt(x));
        break;
      case Range::kUnitOpen:
        it->require(x > 0 && x < 1, "must be in (0, 1), got " + fmt(x));
        break;
      case Range::kUnitHalfOpen:
        it->require(x >= 0 && x < 1, "must be in [0, 1), got " + fmt(x));
        break;
      case Range::kUnitLeftOpen:
        it->require(x > 0 && x <= 1, "must be in (0, 1], got " + fmt(x));
        break;
      case Range::kAtLeastOne:
        it->require(x >= 1, "must be >= 1, got " + fmt(x));
        break;
      case Range::kAngle:
        it->require(x > 0 && x <= 180, "must be in (0, 180] degrees, got " + fmt(x));
        break;
    }
    p.*(f.member) = f.range == Range::kAngle ? x * kDegToRad : x;
    origins.insert_or_assign(f.key, *it);
  }
  if (auto it = tab.get("gnron")) {
    p.gnron = it->boolean();
  }
  if (auto it = tab.get("gap_close")) {
    p.gap_close = it->boolean();
  }
  if (auto it = tab.get("obstacle_mode")) {
    p.obstacle_mode = it->choice({"all_clusters", "closest"}) == 0 ? vpf::ObstacleMode::kAllClusters
                                                                   : vpf::ObstacleMode::kClosest;
  }
  if (auto it = tab.get("vortex_sign")) {
    constexpr std::array<vpf::VortexSign, 3> kSigns{
        vpf::VortexSign::kGoal, vpf::VortexSign::kCounterClockwise, vpf::VortexSign::kClockwise};
    p.vortex_sign = kSigns[it->choice({"goal", "ccw", "cw"})];
  }
  if (auto it = tab.get("omega_mode")) {
    p.omega_mode = it->choice({"resultant", "paper_sum"}) == 0 ? vpf::OmegaMode::kResultant
                                                               : vpf::OmegaMode::kPaperSum;
  }
  if (auto it = tab.get("speed_mode")) {
    p.speed_mode = it->choice({"projection", "magnitude"}) == 0 ? vpf::SpeedMode::kProjection
                                                                : vpf::SpeedMode::kMagnitude;
  }
  if (auto it = tab.get("name")) {
    if (name == nullptr) {
      it->fail(name_forbidden_why);
    }
    const std::size_t k = it->choice({"vpf", "vpf-reactive", "vpf-paper", "vpf-kt0", "apf", "agv"});
    *name = controller_names()[k];
  }
  const std::string by_name =
      "is set by the controller name (name = \"vpf\" | \"vpf-reactive\" | "
      "\"vpf-paper\" | \"vpf-kt0\" | \"apf\" | \"agv\"), not directly";
  tab.finish({{"method", by_name},
              {"escape", by_name},
              {"control_period", "is run.control_period (one period for every robot)"},
              {"safety_sector", "angles are given in degrees: use safety_sector_deg"},
              {"agv_safety_sector", "angles are given in degrees: use agv_safety_sector_deg"}});
}

/// The parameter changes a controller name stands for (method.md §2.7, §6.1).
void apply_controller_name(const std::string& name, vpf::Params<double>& p) {
  p.method = vpf::Method::kVelocityPotential;
  if (name != "vpf") {
    p.stationary_time = 0;  // the paper's laws and the APF: every robot keeps right (§3)
  }
  if (name == "vpf") {
    p.escape = true;
  } else if (name == "vpf-reactive") {
    p.escape = false;
  } else if (name == "vpf-paper") {
    p.omega_mode = vpf::OmegaMode::kPaperSum;
    p.escape = false;
  } else if (name == "vpf-kt0") {
    p.k_t = 0;
    p.escape = false;
  } else if (name == "apf") {
    p.method = vpf::Method::kApf;
    p.escape = false;
  }
  // "agv": the route follower (vpf/agv.hpp) reads only its own fields; nothing to switch
}

// ---- shapes ----

/// Reads the shape keys of an obstacle, station or appear event (shape defaults to "box").
Shape read_shape(Tab& t) {
  Shape s;
  std::size_t kind = 0;
  // the key a problem with the built shape points at (the world's rules, shape_rules.hpp)
  std::optional<Item> blame;
  if (auto it = t.get("shape")) {
    kind = it->choice({"box", "circle", "polygon", "segment"});
  }
  switch (kind) {
    case 0: {
      s.kind = Shape::Kind::kBox;
      if (t.has("min") || t.has("max")) {
        const Item lo_it = t.need("min");
        const Item hi_it = t.need("max");
        const Vec2d lo = lo_it.vec2();
        const Vec2d hi = hi_it.vec2();
        hi_it.require(hi.x() > lo.x() && hi.y() > lo.y(),
                      "box max must exceed min in x and y (a box of positive size)");
        t.forbid("center", "give either min/max or center/half_extents, not both");
        t.forbid("half_extents", "give either min/max or center/half_extents, not both");
        t.forbid("angle_deg", "a min/max box is axis-aligned; use center/half_extents/angle_deg");
        s.center = (lo + hi) / 2;
        s.half_extents = (hi - lo) / 2;
        blame = hi_it;
      } else {
        s.center = t.need("center").vec2();
        const Item he = t.need("half_extents");
        s.half_extents = he.vec2();
        he.require(s.half_extents.x() > 0 && s.half_extents.y() > 0,
                   "half sizes must be > 0, got [" + fmt(s.half_extents.x()) + ", " +
                       fmt(s.half_extents.y()) + "]");
        s.angle = t.number("angle_deg", 0) * kDegToRad;
        blame = he;
      }
      break;
    }
    case 1: {
      s.kind = Shape::Kind::kCircle;
      s.center = t.need("center").vec2();
      blame = t.need("radius");
      s.radius = positive(*blame);
      break;
    }
    case 2: {
      s.kind = Shape::Kind::kPolygon;
      const Item pts = t.need("points");
      const std::size_t n = pts.array().size();
      pts.require(n >= 3 && n <= 8, "a polygon needs 3 to 8 vertices, got " + std::to_string(n) +
                                        " (split larger shapes into several convex polygons)");
      for (std::size_t i = 0; i < n; ++i) {
        s.points.push_back(pts.at(i).vec2());
      }
      blame = pts;
      break;
    }
    default: {
      s.kind = Shape::Kind::kSegment;
      const Item pts = t.need("points");
      const std::size_t n = pts.array().size();
      pts.require(n == 2, "a segment needs exactly 2 points, got " + std::to_string(n));
      s.points = {pts.at(0).vec2(), pts.at(1).vec2()};
      blame = pts;
      break;
    }
  }
  if (kind != 0) {
    for (const char* k : {"min", "max", "half_extents", "angle_deg"}) {
      t.forbid(k, "not a key of this shape kind");
    }
  }
  if (kind != 1) {
    t.forbid("radius", "only circles have a radius");
  }
  if (kind == 2 || kind == 3) {
    t.forbid("center", "not a key of this shape kind");
  } else {
    t.forbid("points", "only polygons and segments have points");
  }
  const std::string problem = shape_problem(s);
  blame->require(problem.empty(), problem);
  return s;
}

/// The name of a shape-bearing entry that a check collided with, for messages.
struct NamedShape {
  std::string what;  // "station 'E1'"
  const Shape* shape;
};

// ---- robots (raw, before cross references are resolved) ----

struct RawRobot {
  RobotSpec spec;
  const toml::table* table = nullptr;
  std::string path;
  std::optional<Item> start_item, goal_item, leader_item, delivery_item;
  std::optional<std::string> controller_name;  // per-robot name
  Origins origins;
};

void read_sensor(const Ctx& ctx, const toml::table& t, const std::string& path, SensorSpec& s,
                 Origins& origins) {
  Tab tab(ctx, t, path);
  if (auto it = tab.get("kind")) {
    const bool sonar = it->choice({"laser", "sonar"}) == 1;
    if (sonar && s.kind != SensorSpec::Kind::kSonar) {
      s.kind = SensorSpec::Kind::kSonar;
      if (s.sonar_angles.empty()) {
        for (double a : {90.0, 50.0, 30.0, 10.0, -10.0, -30.0, -50.0, -90.0}) {
          s.sonar_angles.push_back(a * kDegToRad);
        }
      }
    } else if (!sonar) {
      s.kind = SensorSpec::Kind::kLaser;
    }
  }
  if (auto it = tab.get("rays")) {
    const std::int64_t n = it->integer();
    it->require(n >= 1 && n <= kMaxRays,
                "must be in 1.." + std::to_string(kMaxRays) + ", got " + std::to_string(n));
    s.rays = static_cast<int>(n);
  }
  if (auto it = tab.get("fov_deg")) {
    const double x = it->number();
    it->require(x > 0 && x <= 360, "must be in (0, 360] degrees, got " + fmt(x));
    s.fov = x * kDegToRad;
    if (x == 360) {
      s.fov = 2 * kPiD;
    }
  }
  if (auto it = tab.get("range_min")) {
    s.range_min = non_negative(*it);
    origins.insert_or_assign("range_min", *it);
  }
  if (auto it = tab.get("range_max")) {
    s.range_max = positive(*it);
    it->require(s.range_max <= 1000, "must be <= 1000 m, got " + fmt(s.range_max));
    origins.insert_or_assign("range_max", *it);
  }
  if (auto it = tab.get("sub_rays")) {
    origins.insert_or_assign("sub_rays", *it);
  }
  if (auto it = tab.get("mount")) {
    Tab m(ctx, it->table(), it->path);
    s.mount.x = m.number("x", 0);
    s.mount.y = m.number("y", 0);
    s.mount.theta = m.number("theta_deg", 0) * kDegToRad;
    m.finish({{"theta", "angles are given in degrees: use theta_deg"}});
    origins.insert_or_assign("mount", *it);
  }
  if (auto it = tab.get("sonar_angles_deg")) {
    const std::size_t n = it->array().size();
    it->require(n >= 1 && n <= 64, "needs 1 to 64 beams, got " + std::to_string(n));
    s.sonar_angles.clear();
    for (std::size_t i = 0; i < n; ++i) {
      s.sonar_angles.push_back(it->at(i).number() * kDegToRad);
    }
  }
  if (auto it = tab.get("sonar_cone_deg")) {
    const double x = it->number();
    it->require(x > 0 && x <= 180, "must be in (0, 180] degrees, got " + fmt(x));
    s.sonar_cone = x * kDegToRad;
  }
  if (auto it = tab.get("sub_rays")) {
    const std::int64_t n = it->integer();
    it->require(n >= 1 && n <= 64, "must be in 1..64, got " + std::to_string(n));
    s.sub_rays = static_cast<int>(n);
  }
  if (auto it = tab.get("noise_sigma")) {
    s.noise_sigma = non_negative(*it);
  }
  if (auto it = tab.get("noise_bias")) {
    s.noise_bias = it->number();
  }
  if (auto it = tab.get("dropout")) {
    const double x = it->number();
    it->require(x >= 0 && x < 1, "must be in [0, 1), got " + fmt(x));
    s.dropout = x;
  }
  if (auto it = tab.get("angle_jitter_deg")) {
    s.angle_jitter = non_negative(*it) * kDegToRad;
  }
  const std::string deg = "angles are given in degrees: add _deg to the key";
  tab.finish({{"fov", deg}, {"angle_jitter", deg}, {"sonar_cone", deg}, {"sonar_angles", deg}});
}

void read_leader_sensor(const Ctx& ctx, const toml::table& t, const std::string& path,
                        LeaderSensorSpec& s) {
  Tab tab(ctx, t, path);
  if (auto it = tab.get("estimator")) {
    const std::size_t k = it->choice({"rb", "relhead", "oracle"});
    s.estimator = k == 0   ? LeaderSensorSpec::Estimator::kRangeBearing
                  : k == 1 ? LeaderSensorSpec::Estimator::kRelativeHeading
                           : LeaderSensorSpec::Estimator::kOracle;
  }
  if (auto it = tab.get("range_sigma")) {
    s.range_sigma = non_negative(*it);
  }
  if (auto it = tab.get("bearing_sigma_deg")) {
    s.bearing_sigma = non_negative(*it) * kDegToRad;
  }
  if (auto it = tab.get("heading_sigma_deg")) {
    s.heading_sigma = non_negative(*it) * kDegToRad;
  }
  if (auto it = tab.get("max_range")) {
    s.max_range = positive(*it);
  }
  if (auto it = tab.get("line_of_sight")) {
    s.line_of_sight = it->boolean();
  }
  const std::string deg = "angles are given in degrees: add _deg to the key";
  tab.finish({{"bearing_sigma", deg}, {"heading_sigma", deg}});
}

// ---- the whole document ----

struct Builder {
  const Ctx& ctx;
  const toml::table& root;
  const std::string& controller_arg;
  Scenario sc;

  Builder(const Ctx& c, const toml::table& r, const std::string& arg)
      : ctx(c), root(r), controller_arg(arg) {}

  std::vector<NamedShape> statics() const {
    std::vector<NamedShape> out;
    for (const Station& s : sc.stations) {
      out.push_back({"station '" + s.name + "'", &s.shape});
    }
    for (const Obstacle& o : sc.obstacles) {
      out.push_back({"obstacle '" + o.name + "'", &o.shape});
    }
    return out;
  }

  /// Fails when a disc of `radius` at `p` (+ margin) leaves the world or touches static geometry.
  void check_disc(const Item& it, Vec2d p, double radius, double margin, const std::string& what,
                  const std::vector<NamedShape>& shapes) const {
    const double need = radius + margin;
    const bool inside = p.x() - need >= sc.world_min.x() && p.x() + need <= sc.world_max.x() &&
                        p.y() - need >= sc.world_min.y() && p.y() + need <= sc.world_max.y();
    const std::string m = margin > 0 ? " (including the " + fmt(margin) + " m start jitter)" : "";
    it.require(inside, what + " (" + fmt(p.x()) + ", " + fmt(p.y()) + ") with radius " +
                           fmt(radius) + " is not inside the world [" + fmt(sc.world_min.x()) +
                           ", " + fmt(sc.world_max.x()) + "] x [" + fmt(sc.world_min.y()) + ", " +
                           fmt(sc.world_max.y()) + "]" + m);
    for (const NamedShape& s : shapes) {
      const double d = shape_distance(*s.shape, p);
      it.require(need > 0 ? d >= need : d > 0, what + " (" + fmt(p.x()) + ", " + fmt(p.y()) + ") " +
                                                   (d <= 0 ? "is inside " : "overlaps ") + s.what +
                                                   " (clearance " + fmt(d - radius) + " m)" + m);
    }
  }

  void check_in_world(const Item& it, const Shape& s) const {
    const auto [lo, hi] = scenario_geom::shape_bounds(s);
    const double tol = 1e-9;
    it.require(lo.x() >= sc.world_min.x() - tol && lo.y() >= sc.world_min.y() - tol &&
                   hi.x() <= sc.world_max.x() + tol && hi.y() <= sc.world_max.y() + tol,
               "shape reaches outside the world [" + fmt(sc.world_min.x()) + ", " +
                   fmt(sc.world_max.x()) + "] x [" + fmt(sc.world_min.y()) + ", " +
                   fmt(sc.world_max.y()) + "]");
  }

  void build() {
    Tab top(ctx, root, "");
    // description
    {
      const Item d = top.need("description");
      sc.description = d.string();
      d.require(!sc.description.empty() && sc.description.size() <= 200,
                "must be one line of 1 to 200 characters");
      d.require(std::none_of(sc.description.begin(), sc.description.end(),
                             [](char c) {
                               return static_cast<unsigned char>(c) < 0x20;
                             }),
                "must be one line (no control characters)");
    }
    read_run(top);
    read_world(top);
    read_termination(top);  // before events (their times are checked against t_max)
    check_tick_count();
    read_randomization(top);
    std::set<std::string> shape_names;
    read_stations(top, shape_names);
    read_obstacles(top, shape_names);
    read_robots(top);
    read_events(top, shape_names);
    read_clutter(top);
    check_clutter_route();
    top.forbid("name", "the scenario's name is its file name; remove this key");
    top.finish();
  }

  std::optional<Item> run_period_item;
  std::optional<Item> run_substeps_item;

  void read_run(Tab& top) {
    auto it = top.get("run");
    if (!it) {
      return;
    }
    Tab t(ctx, it->table(), "run");
    if (auto p = t.get("control_period")) {
      sc.control_period = positive(*p);
      p->require(sc.control_period <= 1, "must be <= 1 s, got " + fmt(sc.control_period));
      run_period_item = p;
    }
    if (auto s = t.get("substeps")) {
      const std::int64_t n = s->integer();
      s->require(n >= 1 && n <= kMaxSubsteps,
                 "must be in 1.." + std::to_string(kMaxSubsteps) + ", got " + std::to_string(n));
      sc.substeps = static_cast<int>(n);
      run_substeps_item = s;
    }
    if (auto s = t.get("seeds")) {
      const toml::array& a = s->array();
      s->require(a.size() == 2, "expected [first, last] (last excluded)");
      const std::int64_t first = s->at(0).integer();
      const std::int64_t last = s->at(1).integer();
      s->require(first >= 0 && last > first, "needs 0 <= first < last, got [" +
                                                 std::to_string(first) + ", " +
                                                 std::to_string(last) + "]");
      // the runner's limit, checked here so the message points at this key, not at a --seeds
      // that was never given
      s->require(static_cast<std::uint64_t>(last - first) <= kMaxSeedsPerRun,
                 "the range holds " + std::to_string(last - first) + " seeds, more than the " +
                     "maximum " + std::to_string(kMaxSeedsPerRun));
      sc.seeds_first = static_cast<std::uint64_t>(first);
      sc.seeds_last = static_cast<std::uint64_t>(last);
    }
    t.finish({{"dt", "use control_period [s]"}});
  }

  void read_world(Tab& top) {
    const Item w = top.need("world");
    Tab t(ctx, w.table(), "world");
    sc.world_min = t.need("min").vec2();
    const Item hi = t.need("max");
    sc.world_max = hi.vec2();
    hi.require(sc.world_max.x() > sc.world_min.x() && sc.world_max.y() > sc.world_min.y(),
               "world max must exceed min in x and y");
    sc.boundary_walls = t.boolean("boundary_walls", true);
    if (sc.boundary_walls) {
      const std::string problem = world_bounds_problem(sc.world_min, sc.world_max);
      hi.require(problem.empty(), problem);
    }
    t.finish();
  }

  void read_termination(Tab& top) {
    auto it = top.get("termination");
    if (!it) {
      return;
    }
    Tab t(ctx, it->table(), "termination");
    if (auto m = t.get("mode")) {
      sc.termination.mode =
          m->choice({"all", "paper"}) == 0 ? Termination::Mode::kAll : Termination::Mode::kPaper;
    }
    if (auto m = t.get("t_max")) {
      sc.termination.t_max = positive(*m);
      t_max_item = m;
    }
    if (auto m = t.get("stuck_time")) {
      sc.termination.stuck_time = positive(*m);
    }
    if (auto m = t.get("stuck_distance")) {
      sc.termination.stuck_distance = non_negative(*m);
    }
    if (auto m = t.get("park_time")) {
      sc.termination.park_time = positive(*m);
    }
    t.finish();
  }

  std::optional<Item> t_max_item;

  /// ticks_per_seed() <= kMaxTicksPerSeed, blamed on the period if the file sets it (a tiny
  /// period is the usual cause), else on t_max.
  void check_tick_count() const {
    const double ticks = ticks_per_seed(sc.termination.t_max, sc.control_period);
    if (ticks <= static_cast<double>(kMaxTicksPerSeed)) {
      return;
    }
    const std::string msg = "t_max / control_period = " + fmt(sc.termination.t_max) + " s / " +
                            fmt(sc.control_period) + " s is " + fmt(ticks) +
                            " control ticks per seed, more than the maximum " +
                            std::to_string(kMaxTicksPerSeed);
    if (run_period_item) {
      run_period_item->fail(msg);
    }
    if (t_max_item) {
      t_max_item->fail(msg);
    }
    throw ScenarioError(ctx.file + ":1:1: " + msg);
  }

  void read_randomization(Tab& top) {
    auto it = top.get("randomization");
    if (!it) {
      return;
    }
    Tab t(ctx, it->table(), "randomization");
    if (auto m = t.get("start_xy")) {
      sc.randomization.start_xy = non_negative(*m);
      m->require(sc.randomization.start_xy <= 1, "must be <= 1 m");
    }
    if (auto m = t.get("start_theta_deg")) {
      const double x = non_negative(*m);
      m->require(x <= 180, "must be <= 180 degrees");
      sc.randomization.start_theta = x * kDegToRad;
    }
    if (auto m = t.get("start_y_range")) {
      const Vec2d r = m->vec2();
      m->require(r.x() <= r.y(), "expected [y_lo, y_hi] with y_lo <= y_hi");
      sc.randomization.start_y_range = true;
      sc.randomization.y_lo = r.x();
      sc.randomization.y_hi = r.y();
    }
    t.finish({{"start_theta", "angles are given in degrees: use start_theta_deg"}});
  }

  /// Iterates an array of tables at `key` (an absent key is an empty list).
  template <class F>
  void each_table(Tab& top, const char* key, F&& f) {
    auto it = top.get(key);
    if (!it) {
      return;
    }
    const toml::array& a = it->array();
    for (std::size_t i = 0; i < a.size(); ++i) {
      const Item e = it->at(i);
      Tab t(ctx, e.table(), e.path);
      f(i, t, e);
      t.finish();
    }
  }

  /// A station/obstacle name: unique, and not one the world uses for its own shapes.
  std::string shape_name(const Item& n, std::set<std::string>& names) const {
    const std::string name = n.name();
    n.require(name.rfind("__", 0) != 0 && name.rfind("clutter_", 0) != 0,
              "names starting with \"__\" or \"clutter_\" are reserved for the simulator");
    n.require(names.insert(name).second, "duplicate name '" + name + "'");
    return name;
  }

  void read_stations(Tab& top, std::set<std::string>& names) {
    each_table(top, "stations", [&](std::size_t, Tab& t, const Item& e) {
      Station s;
      s.name = shape_name(t.need("name"), names);
      s.shape = read_shape(t);
      check_in_world(e, s.shape);
      if (auto dp = t.get("delivery_points")) {
        const std::size_t k = dp->array().size();
        for (std::size_t j = 0; j < k; ++j) {
          s.delivery_points.push_back(dp->at(j).vec2());
        }
      }
      sc.stations.push_back(std::move(s));
    });
  }

  void read_obstacles(Tab& top, std::set<std::string>& names) {
    each_table(top, "obstacles", [&](std::size_t i, Tab& t, const Item& e) {
      Obstacle o;
      if (auto n = t.get("name")) {
        o.name = shape_name(*n, names);
      } else {
        o.name = "obstacle" + std::to_string(i);
        e.require(names.insert(o.name).second, "duplicate name '" + o.name + "' (give a name)");
      }
      o.shape = read_shape(t);
      check_in_world(e, o.shape);
      sc.obstacles.push_back(std::move(o));
    });
  }

  // defaults for all robots, read once
  std::optional<Item> def_controller, def_follower_controller, def_sensor, def_leader_sensor;

  void read_robots(Tab& top) {
    def_controller = top.get("controller");
    def_follower_controller = top.get("follower_controller");
    def_sensor = top.get("sensor");
    def_leader_sensor = top.get("leader_sensor");
    for (auto* d : {&def_controller, &def_follower_controller, &def_sensor, &def_leader_sensor}) {
      if (*d) {
        (void)(*d)->table();
      }
    }
    std::optional<std::string> default_name;
    if (def_controller) {
      vpf::Params<double> scratch;
      Origins o;
      apply_params(ctx, def_controller->table(), "controller", scratch, o, &default_name, "");
    }
    if (def_follower_controller) {
      vpf::Params<double> scratch;
      Origins o;
      apply_params(ctx, def_follower_controller->table(), "follower_controller", scratch, o,
                   nullptr, "followers always use the follower law; no controller name here");
    }
    if (!controller_arg.empty()) {
      const auto names = controller_names();
      if (std::find(names.begin(), names.end(), controller_arg) == names.end()) {
        std::string list;
        for (const auto& n : names) {
          list += (list.empty() ? "" : ", ") + n;
        }
        throw ScenarioError("--controller " + controller_arg + ": unknown controller '" +
                            controller_arg + "' (expected one of " + list + ")");
      }
    }

    std::vector<RawRobot> raw;
    auto robots_it = top.get("robots");
    if (!robots_it) {
      top.fail_here("robots: at least one [[robots]] entry is required");
    }
    const toml::array& arr = robots_it->array();
    robots_it->require(!arr.empty(), "at least one robot is required");
    robots_it->require(arr.size() <= static_cast<std::size_t>(kMaxRobots),
                       "at most " + std::to_string(kMaxRobots) + " robots");
    for (std::size_t i = 0; i < arr.size(); ++i) {
      const Item e = robots_it->at(i);
      raw.push_back(read_robot(e, i, default_name));
    }
    resolve_robots(raw);
  }

  RawRobot read_robot(const Item& e, std::size_t i, const std::optional<std::string>& def_name) {
    RawRobot r;
    r.table = &e.table();
    r.path = e.path;
    Tab t(ctx, *r.table, e.path);
    RobotSpec& s = r.spec;
    if (auto n = t.get("name")) {
      s.name = n->name();
    } else {
      s.name = "R" + std::to_string(i);
    }
    r.leader_item = t.get("leader");
    if (auto ro = t.get("role")) {
      const std::size_t k = ro->choice({"single", "leader", "follower"});
      s.role = k == 0   ? RobotSpec::Role::kSingle
               : k == 1 ? RobotSpec::Role::kLeader
                        : RobotSpec::Role::kFollower;
    } else {
      s.role = r.leader_item ? RobotSpec::Role::kFollower : RobotSpec::Role::kSingle;
    }
    const bool follower = s.role == RobotSpec::Role::kFollower;

    // controller parameters: role defaults < [controller] < [follower_controller] < robot's own.
    // Under "agv" a follower is a vehicle on its own route like any other (same cruise speed):
    // it starts from the single-robot defaults and [follower_controller] does not apply.
    const bool agv_follower =
        follower && (controller_arg.empty() ? def_name.value_or("vpf") : controller_arg) == "agv";
    s.params = follower && !agv_follower ? vpf::default_follower_params<double>()
                                         : vpf::default_params<double>();
    std::optional<std::string> own_name;
    if (def_controller) {
      std::optional<std::string> ignored;
      apply_params(ctx, def_controller->table(), "controller", s.params, r.origins, &ignored, "");
    }
    if (follower && !agv_follower && def_follower_controller) {
      apply_params(ctx, def_follower_controller->table(), "follower_controller", s.params,
                   r.origins, nullptr, "");
    }
    if (auto c = t.get("controller")) {
      apply_params(ctx, c->table(), c->path, s.params, r.origins, follower ? nullptr : &own_name,
                   "followers always use the follower law; a controller name applies only to "
                   "single robots and leaders");
    }
    s.params.control_period = sc.control_period;
    s.controller =
        controller_arg.empty() ? own_name.value_or(def_name.value_or("vpf")) : controller_arg;
    if (!follower) {
      apply_controller_name(s.controller, s.params);
    }

    // sensors
    Origins sensor_origins;
    if (def_sensor) {
      read_sensor(ctx, def_sensor->table(), "sensor", s.sensor, sensor_origins);
    }
    if (auto it = t.get("sensor")) {
      read_sensor(ctx, it->table(), it->path, s.sensor, sensor_origins);
    }
    const auto sensor_blame = [&](const char* key) -> Item {
      const auto o = sensor_origins.find(key);
      return o != sensor_origins.end() ? o->second : Item{&ctx, r.table, r.path + ".sensor." + key};
    };
    if (follower && def_leader_sensor) {
      read_leader_sensor(ctx, def_leader_sensor->table(), "leader_sensor", s.leader_sensor);
    }
    if (auto it = t.get("leader_sensor")) {
      it->require(follower, "only followers measure a leader");
      read_leader_sensor(ctx, it->table(), it->path, s.leader_sensor);
    }

    // pose, goal, formation slot
    r.start_item = t.get("start");
    if (r.start_item) {
      Tab st(ctx, r.start_item->table(), r.start_item->path);
      s.start.x = st.need("x").number();
      s.start.y = st.need("y").number();
      s.start.theta = vpf::wrap(st.number("theta_deg", 0) * kDegToRad);
      st.finish({{"theta", "angles are given in degrees: use theta_deg"}});
    } else if (!follower) {
      t.fail_here(
          "start: missing (required for single robots and leaders; followers may omit "
          "it and start on their slot)");
    }
    r.goal_item = t.get("goal");
    r.delivery_item = t.get("delivery_point");
    if (auto it = t.get("carries_pallet")) {
      s.carries_pallet = it->boolean();
    }
    // a route is used only under the "agv" controller (followers too: each AGV drives its own
    // trace); other controllers ignore it, so one scenario file serves every controller
    if (auto it = t.get("route")) {
      const std::size_t n = it->array().size();
      it->require(n >= 2 && n <= 10000,
                  "a route needs 2 to 10000 points, got " + std::to_string(n));
      for (std::size_t j = 0; j < n; ++j) {
        s.route.push_back(it->at(j).vec2());
        const Vec2d& q = s.route.back();
        it->at(j).require(q.x() >= sc.world_min.x() && q.y() >= sc.world_min.y() &&
                              q.x() <= sc.world_max.x() && q.y() <= sc.world_max.y(),
                          "route point outside the world");
        if (j > 0) {
          it->at(j).require((s.route[j] - s.route[j - 1]).norm() > 1e-9,
                            "repeats the previous route point");
        }
      }
    }
    if (follower) {
      if (!r.leader_item) {
        t.fail_here("leader: missing (a follower needs the name of the robot it follows)");
      }
      s.leader = r.leader_item->name();
      if (auto it = t.get("slot_range")) {
        s.slot_range = positive(*it);
      }
      if (auto it = t.get("slot_bearing_deg")) {
        s.slot_bearing = vpf::wrap(it->number() * kDegToRad);
      }
      if (r.goal_item) {
        r.goal_item->fail("a follower has no goal (it follows its leader)");
      }
      if (r.delivery_item) {
        r.delivery_item->fail("a follower has no goal (it follows its leader)");
      }
    } else {
      if (r.leader_item) {
        r.leader_item->fail(std::string("only followers have a leader (this robot's role is \"") +
                            to_string(s.role) + "\")");
      }
      t.forbid("slot_range", "only followers have a formation slot");
      t.forbid("slot_bearing_deg", "only followers have a formation slot");
      if (!r.goal_item) {
        t.fail_here("goal: missing (a station name or [x, y])");
      }
    }

    // limits that depend on several keys
    const auto blame = [&](const char* field) -> Item {
      const auto o = r.origins.find(field);
      if (o != r.origins.end()) {
        return o->second;
      }
      if (run_period_item) {
        return *run_period_item;
      }
      return Item{&ctx, r.table, r.path};
    };
    const vpf::Params<double>& p = s.params;
    blame("v_max").require(p.v_max * sc.control_period < 2.0,
                           "v_max * control_period = " + fmt(p.v_max * sc.control_period) +
                               " m per control period, must be < 2 m");
    blame("v_min").require(
        p.v_min <= p.v_max,
        "v_min (" + fmt(p.v_min) + ") must not exceed v_max (" + fmt(p.v_max) + ")");
    blame("trap_window")
        .require(p.trap_window > sc.control_period, "trap_window must exceed the control period");
    blame("radius").require(p.radius <= 10, "must be <= 10 m, got " + fmt(p.radius));
    // the sub-step rule of choose_substeps(), per robot so the message can point at the key
    const double substeps_needed = std::ceil(p.v_max * sc.control_period / (p.radius / 4) - 1e-12);
    blame(r.origins.count("radius") != 0 ? "radius" : "v_max")
        .require(substeps_needed <= kMaxSubsteps,
                 "robot '" + s.name + "' would need " + fmt(substeps_needed) +
                     " sub-steps (v_max * control_period / (radius / 4)), more than " +
                     std::to_string(kMaxSubsteps) + ": radius " + fmt(p.radius) +
                     " m is too small for v_max " + fmt(p.v_max) + " m/s");
    if (s.sensor.range_min >= s.sensor.range_max) {
      sensor_blame(sensor_origins.count("range_min") != 0 ? "range_min" : "range_max")
          .fail("range_min (" + fmt(s.sensor.range_min) + ") must be < range_max (" +
                fmt(s.sensor.range_max) + ")");
    }
    if (std::hypot(s.sensor.mount.x, s.sensor.mount.y) >= p.radius) {
      sensor_blame("mount").fail(
          "the sensor mount must lie inside the robot body (|(x, y)| < radius " + fmt(p.radius) +
          ")");
    }
    if (s.sensor.kind == SensorSpec::Kind::kSonar &&
        s.sensor.sonar_angles.size() * static_cast<std::size_t>(s.sensor.sub_rays) >
            static_cast<std::size_t>(kMaxRays)) {
      sensor_blame("sub_rays").fail("beams * sub_rays exceeds " + std::to_string(kMaxRays));
    }
    if (vpf::validate(p) != vpf::Status::kOk) {
      Item{&ctx, r.table, r.path + ".controller"}.fail("parameters out of range");
    }
    t.finish({{"theta_deg", "the heading is start.theta_deg"},
              {"slot_bearing", "angles are given in degrees: use slot_bearing_deg"}});
    return r;
  }

  void resolve_robots(std::vector<RawRobot>& raw) {
    std::map<std::string, std::size_t> index;
    for (std::size_t i = 0; i < raw.size(); ++i) {
      const Item at{&ctx, raw[i].table, raw[i].path + ".name"};
      at.require(index.emplace(raw[i].spec.name, i).second,
                 "duplicate robot name '" + raw[i].spec.name + "'");
    }
    // leaders: exist, may lead, no cycle, listed first
    for (std::size_t i = 0; i < raw.size(); ++i) {
      RawRobot& r = raw[i];
      if (r.spec.role != RobotSpec::Role::kFollower) {
        continue;
      }
      const Item& li = *r.leader_item;
      const auto it = index.find(r.spec.leader);
      li.require(it != index.end(), "no robot named '" + r.spec.leader + "'");
      li.require(it->second != i, "a robot cannot follow itself");
      li.require(raw[it->second].spec.role != RobotSpec::Role::kSingle,
                 "'" + r.spec.leader + "' is a single robot; give it role = \"leader\"");
      // walk up the chain: a cycle returns to i
      std::size_t k = it->second;
      std::string chain = r.spec.name + " -> " + r.spec.leader;
      for (std::size_t steps = 0; steps <= raw.size(); ++steps) {
        if (raw[k].spec.role != RobotSpec::Role::kFollower) {
          break;
        }
        const auto next = index.find(raw[k].spec.leader);
        if (next == index.end()) {
          break;  // reported at that robot
        }
        chain += " -> " + raw[k].spec.leader;
        li.require(next->second != i, "leader cycle " + chain);
        if (steps == raw.size()) {
          break;
        }
        k = next->second;
      }
      li.require(it->second < i, "leader '" + r.spec.leader +
                                     "' must be listed before its followers (robots[" +
                                     std::to_string(it->second) + "] comes after robots[" +
                                     std::to_string(i) + "])");
    }
    // followers without a start sit on their slot: p_F = p_L + l_d e(th_L + psi_d) - d e(th_L)
    for (RawRobot& r : raw) {
      if (r.spec.role == RobotSpec::Role::kFollower && !r.start_item) {
        const RobotSpec& l = raw[index.at(r.spec.leader)].spec;
        const Vec2d p = l.start.position() +
                        r.spec.slot_range * vpf::unit(l.start.theta + r.spec.slot_bearing) -
                        r.spec.params.offset_d * vpf::unit(l.start.theta);
        r.spec.start = Pose2d{p.x(), p.y(), l.start.theta};
      }
    }
    // goals
    std::map<std::string, const Station*> stations;
    for (const Station& st : sc.stations) {
      stations.emplace(st.name, &st);
    }
    const std::vector<NamedShape> shapes = statics();
    // every delivery point lies in the world and outside all static shapes
    if (auto st_item = Item{&ctx, root.get("stations"), "stations"}; st_item.node != nullptr) {
      for (std::size_t i = 0; i < sc.stations.size(); ++i) {
        const Station& st = sc.stations[i];
        for (std::size_t j = 0; j < st.delivery_points.size(); ++j) {
          const Item dp = st_item.at(i);
          const Item pt{&ctx, dp.table().get("delivery_points"), dp.path + ".delivery_points"};
          check_disc(pt.at(j), st.delivery_points[j], 0.0, 0.0, "delivery point", shapes);
          const double d = shape_distance(st.shape, st.delivery_points[j]);
          pt.at(j).require(d > 0, "delivery point lies on its own station");
        }
      }
    }
    for (RawRobot& r : raw) {
      if (r.spec.role == RobotSpec::Role::kFollower) {
        continue;
      }
      const Item& g = *r.goal_item;
      r.spec.has_goal = true;
      if (g.node->is_string()) {
        const std::string name = g.name();
        const auto it = stations.find(name);
        g.require(it != stations.end(), "no station named '" + name + "'");
        const Station& st = *it->second;
        g.require(!st.delivery_points.empty(), "station '" + name + "' has no delivery_points");
        std::int64_t k = 0;
        if (r.delivery_item) {
          k = r.delivery_item->integer();
          r.delivery_item->require(
              k >= 0 && k < static_cast<std::int64_t>(st.delivery_points.size()),
              "station '" + name + "' has delivery points 0.." +
                  std::to_string(st.delivery_points.size() - 1) + ", got " + std::to_string(k));
        }
        r.spec.station = name;
        r.spec.goal = st.delivery_points[static_cast<std::size_t>(k)];
      } else if (g.node->is_array()) {
        if (r.delivery_item) {
          r.delivery_item->fail("only a station goal has delivery points");
        }
        r.spec.goal = g.vec2();
      } else {
        g.wrong_type("a station name or [x, y]");
      }
      check_disc(g, r.spec.goal, r.spec.params.radius, 0, "goal", shapes);
    }
    // starts: inside the world, clear of static geometry and of each other, with the jitter
    const Randomization& rz = sc.randomization;
    const double jitter = std::hypot(rz.start_xy, rz.start_y_range ? 0.0 : rz.start_xy);
    for (RawRobot& r : raw) {
      const Item at = start_blame(r);
      const Vec2d p = r.spec.start.position();
      if (rz.start_y_range) {
        check_disc(at, Vec2d(p.x(), rz.y_lo), r.spec.params.radius, rz.start_xy, "start", shapes);
        check_disc(at, Vec2d(p.x(), rz.y_hi), r.spec.params.radius, rz.start_xy, "start", shapes);
      } else {
        check_disc(at, p, r.spec.params.radius, jitter, "start", shapes);
      }
    }
    // robots only at their nominal starts: the runner redraws a jitter that makes two overlap
    check_robot_overlaps(raw, 0.0);
    for (RawRobot& r : raw) {
      sc.robots.push_back(std::move(r.spec));
    }
  }

  /// The item a problem with a start pose points at: an overridden start.x/start.y if any (so
  /// the message names the --set KEY), else the start table, else the follower's leader key.
  Item start_blame(const RawRobot& r) const {
    if (!r.start_item) {
      return Item{&ctx, r.leader_item->node, r.path + ".start"};
    }
    for (const char* k : {"x", "y", "theta_deg"}) {
      const toml::node* n = r.start_item->node->as_table()->get(k);
      if (n != nullptr && n->source().path && n->source().path->rfind("--set ", 0) == 0) {
        return Item{&ctx, n, r.start_item->path + "." + k};
      }
    }
    return *r.start_item;
  }

  void check_robot_overlaps(const std::vector<RawRobot>& raw, double margin) const {
    // grid hashing so 1,000 robots stay cheap
    double rmax = 0;
    for (const RawRobot& r : raw) {
      rmax = std::max(rmax, r.spec.params.radius);
    }
    const double cell = std::max(2 * rmax + margin, 1e-3);
    std::map<std::pair<long, long>, std::vector<std::size_t>> grid;
    const auto key = [&](const Vec2d& p) {
      return std::make_pair(static_cast<long>(std::floor(p.x() / cell)),
                            static_cast<long>(std::floor(p.y() / cell)));
    };
    for (std::size_t i = 0; i < raw.size(); ++i) {
      const Vec2d p = raw[i].spec.start.position();
      const auto [cx, cy] = key(p);
      for (long dx = -1; dx <= 1; ++dx) {
        for (long dy = -1; dy <= 1; ++dy) {
          const auto g = grid.find({cx + dx, cy + dy});
          if (g == grid.end()) {
            continue;
          }
          for (std::size_t j : g->second) {
            const double d = (raw[j].spec.start.position() - p).norm();
            const double need = raw[i].spec.params.radius + raw[j].spec.params.radius + margin;
            if (d < need) {
              const RawRobot& r = raw[i];
              const Item at = start_blame(r);
              at.fail("robot '" + r.spec.name + "' starts " + "inside robot '" + raw[j].spec.name +
                      "' (centres " + fmt(d) + " m apart, radii sum " + fmt(need) + " m)");
            }
          }
        }
      }
      grid[{cx, cy}].push_back(i);
    }
  }

  void check_goals_clear(const Item& it, const Shape& shape, const std::string& what) const {
    for (const RobotSpec& r : sc.robots) {
      if (r.has_goal) {
        it.require(shape_distance(shape, r.goal) >= r.params.radius,
                   what + " covers the goal of robot '" + r.name + "'");
      }
    }
  }

  void read_events(Tab& top, std::set<std::string>& names) {
    struct Pending {
      WorldEvent e;
      Item item;               // the `obstacle` key
      std::optional<Item> to;  // move: the `to` key
    };

    std::vector<Pending> evs;
    each_table(top, "events", [&](std::size_t, Tab& t, const Item& e) {
      WorldEvent ev;
      const Item ti = t.need("time");
      ev.time_s = non_negative(ti);
      ti.require(ev.time_s <= sc.termination.t_max,
                 "event at " + fmt(ev.time_s) + " s is after termination.t_max (" +
                     fmt(sc.termination.t_max) + " s) and would never happen");
      const std::size_t k = t.need("kind").choice({"appear", "move", "disappear"});
      ev.kind = k == 0   ? WorldEvent::Kind::kAppear
                : k == 1 ? WorldEvent::Kind::kMove
                         : WorldEvent::Kind::kDisappear;
      const Item o = t.need("obstacle");
      ev.obstacle = o.name();
      std::optional<Item> to;
      if (ev.kind == WorldEvent::Kind::kAppear) {
        o.require(names.count(ev.obstacle) == 0,
                  "'" + ev.obstacle + "' already exists; an appearing obstacle needs a new name");
        (void)shape_name(o, names);
        ev.shape = read_shape(t);
        check_in_world(e, ev.shape);
        check_goals_clear(e, ev.shape, "the appearing obstacle");
      } else if (ev.kind == WorldEvent::Kind::kMove) {
        to = t.need("to");
        ev.to = to->vec2();
      }
      evs.push_back({std::move(ev), o, to});
    });
    std::stable_sort(evs.begin(), evs.end(), [](const Pending& a, const Pending& b) {
      return a.e.time_s < b.e.time_s;
    });
    // an obstacle exists from the start (static) or from its appear event until it disappears
    std::map<std::string, Shape> present;
    for (const Obstacle& o : sc.obstacles) {
      present.emplace(o.name, o.shape);
    }
    for (const Station& s : sc.stations) {
      present.emplace(s.name, s.shape);
    }
    for (Pending& p : evs) {
      if (p.e.kind == WorldEvent::Kind::kAppear) {
        present.emplace(p.e.obstacle, p.e.shape);
      } else {
        const auto it = present.find(p.e.obstacle);
        p.item.require(it != present.end(), "no obstacle or station named '" + p.e.obstacle +
                                                "' exists at t = " + fmt(p.e.time_s) + " s");
        if (p.e.kind == WorldEvent::Kind::kDisappear) {
          present.erase(it);
        } else {
          // the shape keeps its orientation; its centre (polygon, segment: the mean of the
          // points) goes to `to`
          it->second = scenario_geom::moved(it->second, p.e.to);
          check_in_world(*p.to, it->second);
          check_goals_clear(*p.to, it->second, "the moved obstacle");
        }
      }
      sc.events.push_back(std::move(p.e));
    }
  }

  void read_clutter(Tab& top) {
    auto it = top.get("clutter");
    if (!it) {
      return;
    }
    Tab t(ctx, it->table(), "clutter");
    ClutterSpec& c = sc.clutter;
    c.enabled = t.boolean("enabled", true);
    c.area_min = sc.world_min;
    c.area_max = sc.world_max;
    if (auto a = t.get("area_min")) {
      c.area_min = a->vec2();
    }
    std::optional<Item> amax = t.get("area_max");
    if (amax) {
      c.area_max = amax->vec2();
    }
    const Item blame = amax ? *amax : *it;
    blame.require(c.area_max.x() > c.area_min.x() && c.area_max.y() > c.area_min.y(),
                  "clutter area max must exceed min in x and y");
    blame.require(c.area_min.x() >= sc.world_min.x() && c.area_min.y() >= sc.world_min.y() &&
                      c.area_max.x() <= sc.world_max.x() && c.area_max.y() <= sc.world_max.y(),
                  "the clutter area must lie inside the world");
    if (auto d = t.get("density")) {
      c.density = non_negative(*d);
      d->require(c.density <= 0.5, "must be in [0, 0.5], got " + fmt(c.density));
    }
    if (auto d = t.get("box_half_min")) {
      c.box_half_min = positive(*d);
      // every clutter box must be one the world builds (shape_rules.hpp)
      d->require(c.box_half_min > kMinShapeSize, "must be > " + fmt(kMinShapeSize) +
                                                     " m (the smallest box half size the "
                                                     "world builds), got " +
                                                     fmt(c.box_half_min));
    }
    std::optional<Item> bmax = t.get("box_half_max");
    if (bmax) {
      c.box_half_max = positive(*bmax);
    }
    (bmax ? *bmax : *it)
        .require(c.box_half_min <= c.box_half_max, "box_half_min must not exceed box_half_max");
    if (auto d = t.get("pillar_radius_min")) {
      c.pillar_radius_min = positive(*d);
      d->require(c.pillar_radius_min > kMinShapeSize,
                 "must be > " + fmt(kMinShapeSize) +
                     " m (the smallest circle radius the world builds), got " +
                     fmt(c.pillar_radius_min));
    }
    std::optional<Item> pmax = t.get("pillar_radius_max");
    if (pmax) {
      c.pillar_radius_max = positive(*pmax);
    }
    (pmax ? *pmax : *it)
        .require(c.pillar_radius_min <= c.pillar_radius_max,
                 "pillar_radius_min must not exceed pillar_radius_max");
    if (auto d = t.get("keep_clear")) {
      c.keep_clear = non_negative(*d);
    }
    if (auto d = t.get("route_inflation")) {
      c.route_inflation = positive(*d);
    }
    if (auto d = t.get("max_attempts")) {
      const std::int64_t n = d->integer();
      d->require(
          n >= 1 && n <= kMaxClutterAttempts,
          "must be in 1.." + std::to_string(kMaxClutterAttempts) + ", got " + std::to_string(n));
      c.max_attempts = static_cast<int>(n);
    }
    t.finish();
    clutter_item = it;
    route_inflation_item = t.get("route_inflation");
  }

  std::optional<Item> clutter_item;
  std::optional<Item> route_inflation_item;

  /// With clutter: a route on the bare geometry at the nominal starts, else every draw fails.
  void check_clutter_route() const {
    if (!sc.clutter.enabled || !clutter_item) {
      return;
    }
    std::vector<Pose2d> starts;
    for (const RobotSpec& r : sc.robots) {
      starts.push_back(r.start);
    }
    if (!clutter_route_possible(sc, starts)) {
      (route_inflation_item ? *route_inflation_item : *clutter_item)
          .fail(
              "no route for a disc of radius route_inflation = " + fmt(sc.clutter.route_inflation) +
              " m joins every start to its goal even without clutter, so every clutter draw "
              "would fail its route check (smaller route_inflation, or wider gaps)");
    }
  }

  /// Sub-steps: v_max * T_c / substeps <= radius / 4 for every robot (issue #4).
  void choose_substeps() {
    int need = 1;
    std::string who;
    for (const RobotSpec& r : sc.robots) {
      const double n =
          std::ceil(r.params.v_max * sc.control_period / (r.params.radius / 4) - 1e-12);
      if (n > kMaxSubsteps) {  // read_robot() reports this at the robot's keys already
        throw ScenarioError(ctx.file + ":1:1: robots: robot '" + r.name + "' needs " + fmt(n) +
                            " sub-steps (v_max * control_period much larger than radius / 4)");
      }
      if (static_cast<int>(n) > need) {
        need = static_cast<int>(n);
        who = r.name;
      }
    }
    if (run_substeps_item) {
      run_substeps_item->require(
          sc.substeps >= need,
          std::to_string(sc.substeps) + " sub-steps let robot '" + who +
              "' move more than radius / 4 per sub-step; need >= " + std::to_string(need));
    } else {
      sc.substeps = std::max(kDefaultSubsteps, need);
    }
  }
};

// ---- files, bytes, overrides ----

/// Rejects bytes toml++ 3.3.0 mishandles (>= 0x80) and control characters, with line:col.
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

/// The key a syntax error at `line` is most likely in: the last `key =` at or before that line,
/// under the last [table] header (a heuristic: the parser itself does not name keys).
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

/// One step of an override path: a key or an array index.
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

// ---- lookup ----

std::vector<fs::path> scenario_dirs() {
  std::vector<fs::path> dirs;
  if (const char* env = std::getenv("VPF_SCENARIO_PATH")) {
    std::string s(env);
    std::size_t b = 0;
    while (b <= s.size()) {
      std::size_t e = s.find(':', b);
      if (e == std::string::npos) {
        e = s.size();
      }
      if (e > b) {
        dirs.emplace_back(s.substr(b, e - b));
      }
      b = e + 1;
    }
  }
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    dirs.push_back(exe.parent_path().parent_path() / "share" / "vpf" / "scenarios");
  }
#ifdef VPF_SCENARIO_DIR
  dirs.emplace_back(VPF_SCENARIO_DIR);
#endif
  return dirs;
}

bool valid_scenario_name(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_' || c == '-';
  });
}

fs::path resolve(const std::string& name_or_path) {
  if (!valid_scenario_name(name_or_path)) {
    return fs::path(name_or_path);
  }
  std::string searched;
  for (const fs::path& d : scenario_dirs()) {
    const fs::path p = d / (name_or_path + ".toml");
    std::error_code ec;
    if (fs::is_regular_file(p, ec)) {
      return p;
    }
    searched += (searched.empty() ? "" : ", ") + d.string();
  }
  throw ScenarioError(name_or_path + ": no scenario of that name (searched " + searched +
                      "; see vpfsim list)");
}

std::string read_file(const fs::path& p) {
  const std::string file = p.string();
  std::error_code ec;
  if (!fs::is_regular_file(p, ec)) {
    throw ScenarioError(file + ": cannot open scenario file (no such regular file)");
  }
  const auto size = fs::file_size(p, ec);
  if (ec || size > kMaxFileBytes) {
    throw ScenarioError(file + ":1:1: file too large (" + std::to_string(size) +
                        " bytes; at most 64 MiB)");
  }
  std::ifstream in(p, std::ios::binary);
  if (!in) {
    throw ScenarioError(file + ": cannot open scenario file");
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// ---- canonical rendering ----

class Emitter {
 public:
  void section(const std::string& header) { out_ << "\n" << header << "\n"; }

  void num(const char* k, double x) { out_ << k << " = " << toml_float(x) << "\n"; }

  void integer(const char* k, std::int64_t x) { out_ << k << " = " << x << "\n"; }

  void uinteger(const char* k, std::uint64_t x) { out_ << k << " = " << x << "\n"; }

  void boolean(const char* k, bool b) { out_ << k << " = " << (b ? "true" : "false") << "\n"; }

  void str(const char* k, const std::string& s) { out_ << k << " = " << quote(s) << "\n"; }

  void vec(const char* k, const Vec2d& v) { out_ << k << " = " << vec_text(v) << "\n"; }

  void points(const char* k, const std::vector<Vec2d>& pts) {
    out_ << k << " = [";
    for (std::size_t i = 0; i < pts.size(); ++i) {
      out_ << (i ? ", " : "") << vec_text(pts[i]);
    }
    out_ << "]\n";
  }

  void nums(const char* k, const std::vector<double>& xs) {
    out_ << k << " = [";
    for (std::size_t i = 0; i < xs.size(); ++i) {
      out_ << (i ? ", " : "") << toml_float(xs[i]);
    }
    out_ << "]\n";
  }

  void raw(const std::string& s) { out_ << s; }

  std::string text() const { return out_.str(); }

  static std::string toml_float(double x) {
    if (x == 0) {
      x = 0;  // no "-0.0"
    }
    std::string s = exact(x);
    if (s.find_first_of(".en") == std::string::npos) {
      s += ".0";
    }
    return s;
  }

 private:
  static std::string vec_text(const Vec2d& v) {
    return "[" + toml_float(v.x()) + ", " + toml_float(v.y()) + "]";
  }

  static std::string quote(const std::string& s) {
    std::string q = "\"";
    for (char c : s) {
      if (c == '"' || c == '\\') {
        q += '\\';
      }
      q += c;
    }
    return q + "\"";
  }

  std::ostringstream out_;
};

void emit_shape(Emitter& e, const Shape& s) {
  switch (s.kind) {
    case Shape::Kind::kBox:
      e.str("shape", "box");
      e.vec("center", s.center);
      e.vec("half_extents", s.half_extents);
      e.num("angle", s.angle);
      break;
    case Shape::Kind::kCircle:
      e.str("shape", "circle");
      e.vec("center", s.center);
      e.num("radius", s.radius);
      break;
    case Shape::Kind::kPolygon:
      e.str("shape", "polygon");
      e.points("points", s.points);
      break;
    case Shape::Kind::kSegment:
      e.str("shape", "segment");
      e.points("points", s.points);
      break;
  }
}

void emit_params(Emitter& e, const vpf::Params<double>& p) {
  e.str("method", p.method == vpf::Method::kApf ? "apf" : "vp");
  for (const ParamField& f : param_fields()) {
    std::string k = f.key;
    if (f.range == Range::kAngle) {
      k = k.substr(0, k.size() - 4);  // radians in the canonical form
    }
    e.num(k.c_str(), p.*(f.member));
  }
  e.num("control_period", p.control_period);
  e.boolean("gnron", p.gnron);
  e.boolean("gap_close", p.gap_close);
  e.boolean("escape", p.escape);
  e.str("obstacle_mode",
        p.obstacle_mode == vpf::ObstacleMode::kClosest ? "closest" : "all_clusters");
  e.str("vortex_sign", p.vortex_sign == vpf::VortexSign::kCounterClockwise ? "ccw"
                       : p.vortex_sign == vpf::VortexSign::kClockwise      ? "cw"
                                                                           : "goal");
  e.str("omega_mode", p.omega_mode == vpf::OmegaMode::kPaperSum ? "paper_sum" : "resultant");
  e.str("speed_mode", p.speed_mode == vpf::SpeedMode::kMagnitude ? "magnitude" : "projection");
}

std::string render(const Scenario& sc) {
  Emitter e;
  e.raw("# vpf canonical scenario, format 1: resolved values, SI units, angles in radians\n");
  e.str("name", sc.name);
  e.str("description", sc.description);
  e.section("[run]");
  e.num("control_period", sc.control_period);
  e.integer("substeps", sc.substeps);
  e.raw("seeds = [" + std::to_string(sc.seeds_first) + ", " + std::to_string(sc.seeds_last) +
        "]\n");
  e.section("[world]");
  e.vec("min", sc.world_min);
  e.vec("max", sc.world_max);
  e.boolean("boundary_walls", sc.boundary_walls);
  for (const Station& s : sc.stations) {
    e.section("[[stations]]");
    e.str("name", s.name);
    emit_shape(e, s.shape);
    e.points("delivery_points", s.delivery_points);
  }
  for (const Obstacle& o : sc.obstacles) {
    e.section("[[obstacles]]");
    e.str("name", o.name);
    emit_shape(e, o.shape);
  }
  for (const RobotSpec& r : sc.robots) {
    e.section("[[robots]]");
    e.str("name", r.name);
    e.str("role", to_string(r.role));
    e.str("controller", r.controller);
    e.raw("start = { x = " + Emitter::toml_float(r.start.x) +
          ", y = " + Emitter::toml_float(r.start.y) +
          ", theta = " + Emitter::toml_float(r.start.theta) + " }\n");
    e.boolean("has_goal", r.has_goal);
    e.vec("goal", r.goal);
    e.str("station", r.station);
    e.boolean("carries_pallet", r.carries_pallet);
    e.str("leader", r.leader);
    e.num("slot_range", r.slot_range);
    e.num("slot_bearing", r.slot_bearing);
    e.points("route", r.route);
    e.section("[robots.params]");
    emit_params(e, r.params);
    e.section("[robots.sensor]");
    const SensorSpec& s = r.sensor;
    e.str("kind", s.kind == SensorSpec::Kind::kSonar ? "sonar" : "laser");
    e.integer("rays", s.rays);
    e.num("fov", s.fov);
    e.num("range_min", s.range_min);
    e.num("range_max", s.range_max);
    e.raw("mount = { x = " + Emitter::toml_float(s.mount.x) +
          ", y = " + Emitter::toml_float(s.mount.y) +
          ", theta = " + Emitter::toml_float(s.mount.theta) + " }\n");
    e.nums("sonar_angles", s.sonar_angles);
    e.num("sonar_cone", s.sonar_cone);
    e.integer("sub_rays", s.sub_rays);
    e.num("noise_sigma", s.noise_sigma);
    e.num("noise_bias", s.noise_bias);
    e.num("dropout", s.dropout);
    e.num("angle_jitter", s.angle_jitter);
    if (r.role == RobotSpec::Role::kFollower) {
      e.section("[robots.leader_sensor]");
      const LeaderSensorSpec& l = r.leader_sensor;
      e.str("estimator", l.estimator == LeaderSensorSpec::Estimator::kOracle            ? "oracle"
                         : l.estimator == LeaderSensorSpec::Estimator::kRelativeHeading ? "relhead"
                                                                                        : "rb");
      e.num("range_sigma", l.range_sigma);
      e.num("bearing_sigma", l.bearing_sigma);
      e.num("heading_sigma", l.heading_sigma);
      e.num("max_range", l.max_range);
      e.boolean("line_of_sight", l.line_of_sight);
    }
  }
  for (const WorldEvent& ev : sc.events) {
    e.section("[[events]]");
    e.num("time", ev.time_s);
    e.str("kind", ev.kind == WorldEvent::Kind::kAppear ? "appear"
                  : ev.kind == WorldEvent::Kind::kMove ? "move"
                                                       : "disappear");
    e.str("obstacle", ev.obstacle);
    if (ev.kind == WorldEvent::Kind::kAppear) {
      emit_shape(e, ev.shape);
    } else if (ev.kind == WorldEvent::Kind::kMove) {
      e.vec("to", ev.to);
    }
  }
  const ClutterSpec& c = sc.clutter;
  e.section("[clutter]");
  e.boolean("enabled", c.enabled);
  e.vec("area_min", c.area_min);
  e.vec("area_max", c.area_max);
  e.num("density", c.density);
  e.num("box_half_min", c.box_half_min);
  e.num("box_half_max", c.box_half_max);
  e.num("pillar_radius_min", c.pillar_radius_min);
  e.num("pillar_radius_max", c.pillar_radius_max);
  e.num("keep_clear", c.keep_clear);
  e.num("route_inflation", c.route_inflation);
  e.integer("max_attempts", c.max_attempts);
  const Randomization& z = sc.randomization;
  e.section("[randomization]");
  e.num("start_xy", z.start_xy);
  e.num("start_theta", z.start_theta);
  e.boolean("start_y_range", z.start_y_range);
  e.num("y_lo", z.y_lo);
  e.num("y_hi", z.y_hi);
  const Termination& t = sc.termination;
  e.section("[termination]");
  e.str("mode", t.mode == Termination::Mode::kPaper ? "paper" : "all");
  e.num("t_max", t.t_max);
  e.num("stuck_time", t.stuck_time);
  e.num("stuck_distance", t.stuck_distance);
  e.num("park_time", t.park_time);
  return e.text();
}

}  // namespace

std::vector<std::string> controller_names() {
  return {"vpf", "vpf-reactive", "vpf-paper", "vpf-kt0", "apf", "agv"};
}

std::vector<ScenarioInfo> list_scenarios() {
  std::map<std::string, ScenarioInfo> found;
  for (const fs::path& d : scenario_dirs()) {
    std::error_code ec;
    if (!fs::is_directory(d, ec)) {
      continue;
    }
    std::vector<fs::path> files;
    for (const auto& entry : fs::directory_iterator(d, ec)) {
      if (entry.path().extension() == ".toml") {
        files.push_back(entry.path());
      }
    }
    for (const fs::path& f : files) {
      const std::string name = f.stem().string();
      if (found.count(name) != 0 || !valid_scenario_name(name)) {
        continue;  // an earlier directory wins
      }
      ScenarioInfo info{name, "", f.string()};
      try {
        const std::string text = read_file(f);
        screen_bytes(info.path, text);
        const toml::table t = parse_text(text, info.path);
        const toml::node* desc = t.get("description");
        info.description =
            desc != nullptr && desc->is_string() ? desc->as_string()->get() : "(no description)";
      } catch (const std::exception& e) {
        info.description = std::string("(invalid: ") + e.what() + ")";
      }
      found.emplace(name, std::move(info));
    }
  }
  std::vector<ScenarioInfo> out;
  for (auto& [name, info] : found) {
    out.push_back(std::move(info));
  }
  return out;
}

Scenario load_scenario(const std::string& name_or_path,
                       const std::vector<std::pair<std::string, std::string>>& overrides,
                       const std::string& controller) {
  const fs::path path = resolve(name_or_path);
  return load_scenario_text(read_file(path), path.string(), overrides, controller);
}

Scenario load_scenario_text(const std::string& text, const std::string& file,
                            const std::vector<std::pair<std::string, std::string>>& overrides,
                            const std::string& controller) {
  const fs::path path(file);
  const Ctx ctx{file};
  screen_bytes(ctx.file, text);
  toml::table root = parse_text(text, ctx.file);
  for (const auto& [key, value] : overrides) {
    apply_override(root, key, value);
  }
  Builder b(ctx, root, controller);
  b.sc.name = path.stem().string();
  b.sc.source_path = ctx.file;
  b.build();
  b.choose_substeps();
  b.sc.canonical = render(b.sc);
  return std::move(b.sc);
}

std::string canonical_text(const Scenario& scenario) {
  return scenario.canonical.empty() ? render(scenario) : scenario.canonical;
}

std::string scenario_name(const Scenario& scenario) {
  return scenario.name;
}

std::pair<std::uint64_t, std::uint64_t> default_seeds(const Scenario& scenario) {
  return {scenario.seeds_first, scenario.seeds_last};
}

}  // namespace vpf::sim
