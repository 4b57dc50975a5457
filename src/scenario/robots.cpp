// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
/// @file
/// The [[robots]] of a scenario: each robot's keys, controller and sensors (read_robot), then
/// the references between robots (leaders, chains, slots), goals and starts (resolve_robots).

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <vpf/params.hpp>
#include <vpf/sim/run.hpp>
#include <vpf/sim/scenario.hpp>

#include "scenario/builder.hpp"
#include "scenario/clutter.hpp"
#include "scenario/params.hpp"
#include "world/shape_rules.hpp"

namespace vpf::sim::loader {

void Builder::read_robots(Tab& top) {
  def_controller = top.get("controller");
  def_follower_controller = top.get("follower_controller");
  def_sensor = top.get("sensor");
  def_leader_sensor = top.get("leader_sensor");
  def_localisation = top.get("localisation");
  def_actuators = top.get("actuators");
  def_amr = top.get("amr");
  for (auto* d : {&def_controller, &def_follower_controller, &def_sensor, &def_leader_sensor,
                  &def_localisation, &def_actuators, &def_amr}) {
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
    apply_params(ctx, def_follower_controller->table(), "follower_controller", scratch, o, nullptr,
                 "followers always use the follower law; no controller name here");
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
  // every robot, each with its own errors; their references only when all of them read
  bool all_ok = true;
  for (std::size_t i = 0; i < arr.size(); ++i) {
    const Item e = robots_it->at(i);
    all_ok = attempt([&] {
               raw.push_back(read_robot(e, i, default_name));
             }) &&
             all_ok;
    if (errors.size() >= kMaxErrors) {
      break;
    }
  }
  if (!all_ok) {
    throw Recorded{};  // read_robots fails as a whole; its errors are recorded
  }
  resolve_robots(raw);
}

RawRobot Builder::read_robot(const Item& e, std::size_t i,
                             const std::optional<std::string>& def_name) {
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
    apply_params(ctx, def_follower_controller->table(), "follower_controller", s.params, r.origins,
                 nullptr, "");
  }
  if (auto c = t.get("controller")) {
    apply_params(ctx, c->table(), c->path, s.params, r.origins, follower ? nullptr : &own_name,
                 "followers always use the follower law; a controller name applies only to "
                 "single robots and leaders");
  }
  s.params.control_period = sc.control_period;
  s.controller =
      controller_arg.empty() ? own_name.value_or(def_name.value_or("vpf")) : controller_arg;
  // followers too: a follower's slot seeking runs with the switches of its formation's name
  // (resolve_params), and the canonical text must say what ran
  for (const auto& [key, item] : r.origins) {
    s.params_given.insert(key);
  }
  apply_controller_name(s.controller, s.params, s.params_given);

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
  // what the robot knows of its own pose, and how its drive follows a command (issue #19)
  if (def_localisation) {
    read_localisation(ctx, def_localisation->table(), "localisation", s.localisation);
  }
  if (auto it = t.get("localisation")) {
    read_localisation(ctx, it->table(), it->path, s.localisation);
  }
  s.actuators.latency = sc.control_period;  // the default: one control period
  if (def_actuators) {
    read_actuators(ctx, def_actuators->table(), "actuators", sc.control_period, s.actuators);
  }
  if (auto it = t.get("actuators")) {
    read_actuators(ctx, it->table(), it->path, sc.control_period, s.actuators);
  }
  if (def_amr) {
    read_amr(ctx, def_amr->table(), "amr", s.amr);
  }
  if (auto it = t.get("amr")) {
    read_amr(ctx, it->table(), it->path, s.amr);
  }

  // pose, goal, formation slot
  r.start_item = t.get("start");
  if (r.start_item) {
    Tab st(ctx, r.start_item->table(), r.start_item->path);
    if (auto f = st.get("free")) {
      // placed in resolve_robots, once every explicit start is known
      r.free_start = non_negative(*f);
      f->require(r.free_start <= 100, "must be <= 100 m");
      st.forbid("x", "a free start is drawn; give either free or x and y");
      st.forbid("y", "a free start is drawn; give either free or x and y");
    } else {
      s.start.x = st.need("x").number();
      s.start.y = st.need("y").number();
    }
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
    it->require(n >= 2 && n <= 10000, "a route needs 2 to 10000 points, got " + std::to_string(n));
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
  blame("v_min").require(p.v_min <= p.v_max, "v_min (" + fmt(p.v_min) +
                                                 ") must not exceed v_max (" + fmt(p.v_max) + ")");
  blame("trap_window")
      .require(p.trap_window > sc.control_period, "trap_window must exceed the control period");
  // the controller's own test (GoalController::set_params), on its own control_period
  blame("trap_window")
      .require(p.trap_window / p.control_period <= double(kMaxTrapHistory),
               "trap_window / control_period = " + fmt(p.trap_window / p.control_period) +
                   " control periods, must be <= " + std::to_string(kMaxTrapHistory) +
                   " (the trap history a robot keeps)");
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

void Builder::resolve_robots(std::vector<RawRobot>& raw) {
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
    li.require(it->second < i,
               "leader '" + r.spec.leader + "' must be listed before its followers (robots[" +
                   std::to_string(it->second) + "] comes after robots[" + std::to_string(i) + "])");
  }
  // free starts (issue #22): drawn in free space, clear of every other start
  {
    std::vector<std::pair<Vec2d, double>> taken;
    for (const RawRobot& r : raw) {
      if (r.start_item && r.free_start < 0) {
        taken.emplace_back(r.spec.start.position(), r.spec.params.radius);
      }
    }
    const Randomization& rz = sc.randomization;
    const double jitter = std::hypot(rz.start_xy, rz.start_xy);
    for (RawRobot& r : raw) {
      if (r.free_start >= 0) {
        const Vec2d p = free_point(*r.start_item, r.spec.name, 0, r.spec.params.radius,
                                   r.free_start + jitter, taken);
        r.spec.start.x = p.x();
        r.spec.start.y = p.y();
        taken.emplace_back(p, r.spec.params.radius);
      }
    }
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
  std::vector<std::pair<Vec2d, double>> goals_taken;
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
        r.delivery_item->require(k >= 0 && k < static_cast<std::int64_t>(st.delivery_points.size()),
                                 "station '" + name + "' has delivery points 0.." +
                                     std::to_string(st.delivery_points.size() - 1) + ", got " +
                                     std::to_string(k));
      }
      r.spec.station = name;
      r.spec.goal = st.delivery_points[static_cast<std::size_t>(k)];
    } else if (g.node->is_array()) {
      if (r.delivery_item) {
        r.delivery_item->fail("only a station goal has delivery points");
      }
      r.spec.goal = g.vec2();
    } else if (g.node->is_table()) {
      // goal = { free = c } (issue #22): a random free point, clear of the other free goals
      Tab gt(ctx, g.table(), g.path);
      const Item f = gt.need("free");
      const double c = non_negative(f);
      f.require(c <= 100, "must be <= 100 m");
      gt.finish();
      if (r.delivery_item) {
        r.delivery_item->fail("only a station goal has delivery points");
      }
      r.spec.goal = free_point(f, r.spec.name, 1, r.spec.params.radius, c, goals_taken);
      goals_taken.emplace_back(r.spec.goal, r.spec.params.radius);
    } else {
      g.wrong_type("a station name, [x, y] or { free = clearance }");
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

Item Builder::start_blame(const RawRobot& r) const {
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

}  // namespace vpf::sim::loader
