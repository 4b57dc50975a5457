// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
// The scenario loader: shipped files, fields, controller names, overrides, canonical text,
// lookup, and error messages with file:line:col and the key.

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include <vpf/sim/run.hpp>
#include <vpf/sim/scenario.hpp>

#include "run/mission.hpp"
#include "scenario/geometry.hpp"

#include <unistd.h>

namespace vpf {
namespace {

namespace fs = std::filesystem;
using sim::Scenario;
using sim::ScenarioError;
using Overrides = std::vector<std::pair<std::string, std::string>>;

constexpr double kPi = 3.141592653589793;
constexpr double kDeg = kPi / 180;

const std::vector<std::string> kShipped = {
    "clutter",    "dish",       "dynamic_obstacle", "narrow_passage", "transfer_1",
    "transfer_2", "transfer_3", "u_trap",           "wall",           "warehouse_1000"};

/// A scratch directory removed at the end of the test.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = fs::temp_directory_path() /
            ("vpf_scenario_test_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(path_);
    fs::create_directories(path_);
  }

  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }

  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  std::string write(const std::string& name, const std::string& text) const {
    const fs::path p = path_ / name;
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
  }

  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

const char* kMinimal = R"(description = "minimal"

[world]
min = [0, 0]
max = [10, 10]

[[robots]]
name = "R0"
start = { x = 1, y = 1, theta_deg = 90 }
goal = [8, 8]

)";

/// The message of the ScenarioError that loading `text` raises ("" if it loads).
std::string error_of(const TempDir& dir, const std::string& text, const Overrides& ov = {},
                     const std::string& controller = "") {
  const std::string path = dir.write("bad.toml", text);
  try {
    (void)sim::load_scenario(path, ov, controller);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

::testing::AssertionResult mentions(const std::string& what, const std::string& needle) {
  if (what.find(needle) != std::string::npos) {
    return ::testing::AssertionSuccess();
  }
  return ::testing::AssertionFailure() << "message '" << what << "' lacks '" << needle << "'";
}

// ---- shipped scenarios ----

TEST(ScenarioTest, ListsEveryShippedScenarioSortedWithDescriptions) {
  const auto list = sim::list_scenarios();
  std::vector<std::string> names;
  for (const auto& s : list) {
    names.push_back(s.name);
    EXPECT_FALSE(s.description.empty()) << s.name;
    EXPECT_EQ(s.description.find("(invalid"), std::string::npos) << s.description;
    EXPECT_TRUE(fs::exists(s.path)) << s.path;
  }
  EXPECT_TRUE(std::is_sorted(names.begin(), names.end()));
  for (const auto& n : kShipped) {
    EXPECT_NE(std::find(names.begin(), names.end(), n), names.end()) << n;
  }
}

TEST(ScenarioTest, EveryShippedScenarioLoadsAndKeepsTheInvariants) {
  for (const auto& name : kShipped) {
    SCOPED_TRACE(name);
    const Scenario s = sim::load_scenario(name);
    EXPECT_EQ(sim::scenario_name(s), name);
    EXPECT_FALSE(s.description.empty());
    EXPECT_FALSE(s.robots.empty());
    EXPECT_EQ(s.canonical, sim::canonical_text(s));
    EXPECT_GE(s.substeps, 1);
    std::set<std::string> names;
    for (std::size_t i = 0; i < s.robots.size(); ++i) {
      const auto& r = s.robots[i];
      EXPECT_TRUE(names.insert(r.name).second);
      EXPECT_EQ(validate(r.params), Status::kOk);
      EXPECT_LT(r.params.v_max * s.control_period, 2.0);
      EXPECT_LE(r.params.v_max * s.control_period / s.substeps, r.params.radius / 4 + 1e-12);
      EXPECT_DOUBLE_EQ(r.params.control_period, s.control_period);
      // "stuck" means the escape mode had its chance: waiting behind a robot that stopped for
      // good, the escape starts after stationary_time + traffic_patience + trap_window at worst
      if (r.params.escape) {
        EXPECT_LT(r.params.stationary_time + r.params.traffic_patience + r.params.trap_window,
                  s.termination.stuck_time)
            << r.name;
      }
      EXPECT_GE(r.sensor.rays, 1);
      EXPECT_LE(r.sensor.rays, sim::kMaxRays);
      // the noise of issue #5 on every scenario
      EXPECT_DOUBLE_EQ(r.sensor.noise_sigma, 0.02);
      if (r.role == sim::RobotSpec::Role::kFollower) {
        EXPECT_DOUBLE_EQ(r.leader_sensor.range_sigma, 0.02);
        EXPECT_NEAR(r.leader_sensor.bearing_sigma, 0.5 * kDeg, 1e-15);
        // leaders come before their followers
        bool seen = false;
        for (std::size_t j = 0; j < i; ++j) {
          seen = seen || s.robots[j].name == r.leader;
        }
        EXPECT_TRUE(seen) << r.name;
        EXPECT_FALSE(r.has_goal);
      } else {
        EXPECT_TRUE(r.has_goal);
      }
      // starts and goals clear of static geometry
      for (const auto& st : s.stations) {
        EXPECT_GE(sim::scenario_geom::shape_distance(st.shape, r.start.position()),
                  r.params.radius);
      }
      for (const auto& o : s.obstacles) {
        EXPECT_GE(sim::scenario_geom::shape_distance(o.shape, r.start.position()), r.params.radius);
        if (r.has_goal) {
          EXPECT_GE(sim::scenario_geom::shape_distance(o.shape, r.goal), r.params.radius);
        }
      }
    }
    EXPECT_DOUBLE_EQ(s.randomization.start_xy, 0.1);
    EXPECT_NEAR(s.randomization.start_theta, 5 * kDeg, 1e-15);
    EXPECT_TRUE(std::is_sorted(s.events.begin(), s.events.end(), [](const auto& a, const auto& b) {
      return a.time_s < b.time_s;
    }));
  }
}

TEST(ScenarioTest, NarrowPassageIsTheLabOfMethodSection52) {
  const Scenario s = sim::load_scenario("narrow_passage");
  EXPECT_EQ(sim::default_seeds(s), std::make_pair(std::uint64_t{0}, std::uint64_t{100}));
  EXPECT_DOUBLE_EQ(s.termination.t_max, 200);
  EXPECT_EQ(s.termination.mode, sim::Termination::Mode::kAll);
  EXPECT_DOUBLE_EQ(s.world_max.x(), 8);
  EXPECT_DOUBLE_EQ(s.world_max.y(), 5);
  EXPECT_TRUE(s.boundary_walls);
  ASSERT_EQ(s.stations.size(), 4u);
  const auto& e1 = s.stations[0].shape;
  const auto& e2 = s.stations[1].shape;
  EXPECT_EQ(s.stations[0].name, "E1");
  EXPECT_EQ(e1.kind, sim::Shape::Kind::kBox);
  // the gap between E1 and E2 is 1.0 m wide at y in [2, 3]
  EXPECT_NEAR(e1.center.y() + e1.half_extents.y(), 2.0, 1e-12);
  EXPECT_NEAR(e2.center.y() - e2.half_extents.y(), 3.0, 1e-12);
  EXPECT_NEAR(e1.center.x() - e1.half_extents.x(), 3.5, 1e-12);
  ASSERT_EQ(s.robots.size(), 3u);
  const auto& l = s.robots[0];
  EXPECT_EQ(l.role, sim::RobotSpec::Role::kLeader);
  EXPECT_DOUBLE_EQ(l.start.x, 1.8);
  EXPECT_DOUBLE_EQ(l.goal.x(), 6.8);
  EXPECT_DOUBLE_EQ(l.goal.y(), 2.5);
  EXPECT_EQ(l.controller, "vpf");
  EXPECT_TRUE(l.params.escape);
  EXPECT_DOUBLE_EQ(l.params.v_max, 0.4);
  for (int k : {1, 2}) {
    const auto& f = s.robots[static_cast<std::size_t>(k)];
    EXPECT_EQ(f.role, sim::RobotSpec::Role::kFollower);
    EXPECT_EQ(f.leader, "L");
    EXPECT_DOUBLE_EQ(f.slot_range, 1.2);
    EXPECT_NEAR(std::fabs(f.slot_bearing), 145 * kDeg, 1e-12);
    EXPECT_NEAR(std::fabs(f.slot_bearing), 2.53, 0.001);
    EXPECT_DOUBLE_EQ(f.params.v_max, 0.5);  // followers 25 % faster (method.md §1)
    EXPECT_DOUBLE_EQ(f.start.x, 0.62);
    EXPECT_EQ(f.sensor.kind, sim::SensorSpec::Kind::kLaser);
    EXPECT_EQ(f.sensor.rays, 360);
    EXPECT_EQ(f.leader_sensor.estimator, sim::LeaderSensorSpec::Estimator::kRelativeHeading);
    EXPECT_NEAR(f.leader_sensor.heading_sigma, 2 * kPi / 180, 1e-12);
  }
  EXPECT_GT(s.robots[1].slot_bearing, 0);
  EXPECT_DOUBLE_EQ(s.robots[1].start.y, 3.19);
  EXPECT_LT(s.robots[2].slot_bearing, 0);
  EXPECT_DOUBLE_EQ(s.robots[2].start.y, 1.81);
}

TEST(ScenarioTest, TransferScenariosFollowTheHallOfSection51) {
  const Scenario s1 = sim::load_scenario("transfer_1");
  ASSERT_EQ(s1.robots.size(), 3u);
  EXPECT_EQ(s1.robots[0].station, "A_LL");
  EXPECT_DOUBLE_EQ(s1.robots[0].goal.x(), 1.8);
  EXPECT_DOUBLE_EQ(s1.robots[0].goal.y(), 2.2);
  EXPECT_NEAR(s1.robots[0].start.theta, kPi, 1e-12);
  EXPECT_NEAR(s1.robots[1].slot_bearing, kPi, 1e-12);
  EXPECT_EQ(s1.robots[2].role, sim::RobotSpec::Role::kSingle);
  EXPECT_EQ(s1.robots[2].station, "A_TR");
  EXPECT_NEAR(s1.robots[2].start.theta, 0.5, 1e-12);
  EXPECT_EQ(s1.stations.size(), 6u);

  // sim #3: the followers start on their slots, p_F = p_L + l_d e(th + psi_d) - d e(th)
  const Scenario s3 = sim::load_scenario("transfer_3");
  ASSERT_EQ(s3.robots.size(), 3u);
  EXPECT_NEAR(s3.robots[1].start.x, 5.82, 0.005);
  EXPECT_NEAR(s3.robots[1].start.y, 5.19, 0.005);
  EXPECT_NEAR(s3.robots[2].start.x, 5.82, 0.005);
  EXPECT_NEAR(s3.robots[2].start.y, 3.81, 0.005);
  EXPECT_DOUBLE_EQ(s3.robots[1].start.theta, 0);
  EXPECT_EQ(s3.robots[0].station, "A_TR");
}

TEST(ScenarioTest, TrapScenariosUseTheArenaOfSection62) {
  const Scenario u = sim::load_scenario("u_trap");
  EXPECT_DOUBLE_EQ(u.termination.t_max, 240);
  EXPECT_DOUBLE_EQ(u.world_min.x(), -1);
  EXPECT_DOUBLE_EQ(u.world_max.x(), 11);
  EXPECT_TRUE(u.randomization.start_y_range);
  EXPECT_DOUBLE_EQ(u.randomization.y_lo, 0);
  EXPECT_DOUBLE_EQ(u.randomization.y_hi, 0.1);
  ASSERT_EQ(u.robots.size(), 1u);
  EXPECT_DOUBLE_EQ(u.robots[0].goal.x(), 9);
  ASSERT_EQ(u.obstacles.size(), 3u);
  // walls of 5 cm, not segments: a laser looking along a segment misses its end
  double arm_len = 0;
  double back_len = 0;
  for (const auto& o : u.obstacles) {
    EXPECT_EQ(o.shape.kind, sim::Shape::Kind::kBox);
    EXPECT_NEAR(2 * std::min(o.shape.half_extents.x(), o.shape.half_extents.y()), 0.05, 1e-12);
    arm_len = std::max(arm_len, 2 * o.shape.half_extents.x());
    back_len = std::max(back_len, 2 * o.shape.half_extents.y());
  }
  EXPECT_NEAR(arm_len, 3.0, 1e-12);    // U3: 3 m deep,
  EXPECT_NEAR(back_len, 3.05, 1e-12);  // 3 m wide between the arms' centre lines
  EXPECT_EQ(sim::load_scenario("wall").obstacles.size(), 1u);
  EXPECT_EQ(sim::load_scenario("dish").obstacles.size(), 3u);
}

TEST(ScenarioTest, ClutterAndDynamicObstacleAndWarehouse) {
  const Scenario c = sim::load_scenario("clutter");
  EXPECT_TRUE(c.clutter.enabled);
  EXPECT_DOUBLE_EQ(c.clutter.density, 0.12);
  EXPECT_DOUBLE_EQ(c.clutter.box_half_min, 0.2);
  EXPECT_DOUBLE_EQ(c.clutter.box_half_max, 0.5);
  EXPECT_DOUBLE_EQ(c.clutter.pillar_radius_min, 0.15);
  EXPECT_DOUBLE_EQ(c.clutter.pillar_radius_max, 0.4);
  EXPECT_DOUBLE_EQ(c.clutter.route_inflation, 0.3);
  EXPECT_FALSE(sim::load_scenario("u_trap").clutter.enabled);

  const Scenario d = sim::load_scenario("dynamic_obstacle");
  ASSERT_GE(d.events.size(), 1u);
  EXPECT_EQ(d.events[0].kind, sim::WorldEvent::Kind::kAppear);
  EXPECT_DOUBLE_EQ(d.events[0].time_s, 5.0);
  EXPECT_EQ(d.events[0].shape.kind, sim::Shape::Kind::kBox);

  const Scenario w = sim::load_scenario("warehouse_1000");
  ASSERT_EQ(w.robots.size(), 1000u);
  std::set<std::pair<double, double>> goals;
  for (const auto& r : w.robots) {
    EXPECT_EQ(r.role, sim::RobotSpec::Role::kSingle);
    EXPECT_TRUE(goals.insert({r.goal.x(), r.goal.y()}).second) << "goal shared: " << r.name;
  }
  EXPECT_GE(w.stations.size(), 100u);
  EXPECT_EQ(sim::default_seeds(w).second - sim::default_seeds(w).first, 10u);
}

// ---- controllers ----

TEST(ScenarioTest, ControllerNamesMapOntoEveryRobotsRecordedParams) {
  EXPECT_EQ(sim::controller_names(),
            (std::vector<std::string>{"vpf", "vpf-reactive", "vpf-paper", "vpf-kt0", "apf", "agv",
                                      "dwa", "vfh", "amr", "orca", "vpf-memory"}));
  for (const auto& name : sim::controller_names()) {
    if (name == "agv") {
      continue;  // AgvControllerAppliesToFollowersToo
    }
    SCOPED_TRACE(name);
    const Scenario s = sim::load_scenario("narrow_passage", {}, name);
    const auto& p = s.robots[0].params;
    EXPECT_EQ(s.robots[0].controller, name);
    EXPECT_EQ(p.escape, name == "vpf" || name == "vpf-memory");
    EXPECT_EQ(p.memory, name == "vpf-memory");
    EXPECT_EQ(p.method == Method::kApf, name == "apf");
    EXPECT_EQ(p.method == Method::kDwa, name == "dwa" || name == "amr");
    EXPECT_EQ(p.method == Method::kVfh, name == "vfh");
    EXPECT_EQ(p.method == Method::kOrca, name == "orca");
    EXPECT_EQ(p.omega_mode == OmegaMode::kPaperSum, name == "vpf-paper");
    EXPECT_EQ(p.k_t == 0.0, name == "vpf-kt0");
    // a follower's slot seeking runs with the name's switches too, and its recorded parameters
    // (the canonical text) say so: they are what runs, as resolve_params gives them
    const sim::RobotSpec& follower = s.robots[1];
    ASSERT_EQ(follower.role, sim::RobotSpec::Role::kFollower);
    const auto& f = follower.params;
    EXPECT_EQ(f.escape, p.escape);
    EXPECT_EQ(f.memory, p.memory);
    EXPECT_EQ(f.method, p.method);
    EXPECT_EQ(f.omega_mode, p.omega_mode);
    EXPECT_EQ(f.stationary_time > 0.0, name == "vpf" || name == "vpf-memory");
    EXPECT_EQ(f.k_t == 0.0, name == "vpf-kt0");
    const vpf::Params<double> ran = sim::resolve_params(follower, s.control_period);
    EXPECT_EQ(ran.escape, f.escape);
    EXPECT_EQ(ran.method, f.method);
    EXPECT_EQ(ran.omega_mode, f.omega_mode);
    EXPECT_EQ(ran.stationary_time, f.stationary_time);
    EXPECT_EQ(ran.k_t, f.k_t);
  }
  TempDir dir;
  const std::string msg = error_of(dir, kMinimal, {}, "rrt");
  EXPECT_TRUE(mentions(msg, "--controller"));
  EXPECT_TRUE(mentions(msg, "rrt"));
}

TEST(ScenarioTest, AgvControllerAppliesToFollowersToo) {
  // --controller agv: every robot, followers included, is an AGV with the single-robot
  // parameters (same cruise speed); the transfer scenarios give every robot a floor trace
  for (const char* name : {"transfer_1", "transfer_2", "transfer_3", "dynamic_obstacle"}) {
    SCOPED_TRACE(name);
    const Scenario s = sim::load_scenario(name, {}, "agv");
    for (const auto& r : s.robots) {
      SCOPED_TRACE(r.name);
      EXPECT_EQ(r.controller, "agv");
      EXPECT_GE(r.route.size(), 2u);
      EXPECT_DOUBLE_EQ(r.params.v_max, 0.4);
    }
  }
  const Scenario t3 = sim::load_scenario("transfer_3", {}, "agv");
  ASSERT_EQ(t3.robots[1].role, sim::RobotSpec::Role::kFollower);
  EXPECT_TRUE(t3.robots[1].route.back().isApprox(sim::Vec2d(8.4, 7.9)));
  // without agv the follower keeps the follower law, its parameters and (unused) route
  const Scenario vp = sim::load_scenario("transfer_3");
  EXPECT_EQ(vp.robots[1].controller, "vpf");
  EXPECT_DOUBLE_EQ(vp.robots[1].params.v_max, 0.5);
  EXPECT_TRUE(vp.robots[1].route == t3.robots[1].route);
  // a route on a follower loads with any controller; "name" accepts agv
  TempDir dir;
  const std::string with_route = R"(description = "agv follower"
[world]
min = [0, 0]
max = [10, 10]

[controller]
name = "agv"

[[robots]]
name = "R0"
role = "leader"
start = { x = 1, y = 5, theta_deg = 90 }
goal = [8, 8]

[[robots]]
name = "F"
leader = "R0"
route = [[1, 3], [4, 3]]
)";
  EXPECT_EQ(error_of(dir, with_route), "");
  const Scenario f = sim::load_scenario(dir.write("f.toml", with_route));
  EXPECT_EQ(f.robots[1].controller, "agv");
  EXPECT_EQ(f.robots[1].route.size(), 2u);
  EXPECT_EQ(error_of(dir, with_route, {}, "vpf"), "");
}

TEST(ScenarioTest, EveryParamsFieldIsKnownToTheLoader) {
  // a new field of vpf::Params needs a key in src/scenario/params.cpp (param_fields) and a line in
  // data/scenarios/README.md; then update this size. a_brake, turn_accel and command_latency
  // are the robot's drive: they come from [actuators] (resolve_params), not from keys of their own
  EXPECT_EQ(sizeof(Params<double>), 648u) << "vpf::Params changed: map the new field";
  const std::string canon = sim::canonical_text(sim::load_scenario("narrow_passage"));
  for (const char* k : {"radius",
                        "v_max",
                        "k_t",
                        "safety_sector",
                        "est_window",
                        "slot_seek_time",
                        "slot_seek_near",
                        "dead_reckon_time",
                        "agv_lookahead",
                        "agv_safety_sector",
                        "traffic_patience",
                        "escape",
                        "omega_mode",
                        "vortex_sign",
                        "control_period",
                        "dwa_horizon",
                        "dwa_w_speed",
                        "vfh_window",
                        "vfh_mu_previous",
                        "orca_horizon",
                        "orca_margin",
                        "slide_clearance",
                        "safety_arc",
                        "traffic_exit_time"}) {
    EXPECT_NE(canon.find(std::string("\n") + k + " = "), std::string::npos) << k;
  }
  // the memory mode's keys are written only where it is on: every other run's text stands
  EXPECT_EQ(canon.find("memory"), std::string::npos);
  const std::string mem = sim::canonical_text(
      sim::load_scenario("narrow_passage", {{"controller.memory_cell", "0.2"}}, "vpf-memory"));
  for (const char* k : {"memory = true", "memory_cell = 0.2", "memory_lookahead = 3.0"}) {
    EXPECT_NE(mem.find(std::string("\n") + k + "\n"), std::string::npos) << k;
  }
  // the slide, the arc and the traffic exit are on by default (docs/method-extensions.md §4.6,
  // §5.4, §6), and each can be switched off
  EXPECT_NE(canon.find("\nsafety_arc = true\n"), std::string::npos);
  EXPECT_NE(canon.find("\nslide_clearance = 0.1\n"), std::string::npos);
  EXPECT_NE(canon.find("\ntraffic_exit_time = 8.0\n"), std::string::npos);
  const Scenario off =
      sim::load_scenario("narrow_passage", {{"controller.safety_arc", "false"},
                                            {"controller.slide_clearance", "0"},
                                            {"controller.traffic_exit_time", "0"}});
  EXPECT_FALSE(off.robots.at(0).params.safety_arc);
  EXPECT_EQ(off.robots.at(0).params.slide_clearance, 0.0);
  EXPECT_EQ(off.robots.at(0).params.traffic_exit_time, 0.0);
  const std::string off_text = sim::canonical_text(off);
  EXPECT_NE(off_text.find("\nsafety_arc = false\n"), std::string::npos);
  EXPECT_NE(off_text.find("\ntraffic_exit_time = 0.0\n"), std::string::npos);
}

TEST(ScenarioTest, ScanLabelsAndCommsAreReadPerRobotAndCanonical) {
  // the default is the robot's own classifier (issue #19), written out like every resolved key
  const Scenario np = sim::load_scenario("narrow_passage");
  for (const auto& r : np.robots) {
    EXPECT_EQ(r.sensor.labels, sim::SensorSpec::Labels::kNeighbours) << r.name;
  }
  const std::string canon = sim::canonical_text(np);
  EXPECT_NE(canon.find("\nlabels = \"neighbours\"\nlabel_margin = 0.1\nlabel_depth = 1.0\n"),
            std::string::npos);
  EXPECT_NE(canon.find("\n[comms]\nrate_hz = 10.0\nlatency_s = 0.1\nloss = 0.05\n"),
            std::string::npos);
  TempDir dir;
  const std::string path = dir.write("labels.toml", std::string(R"(description = "labels"
[world]
min = [0, 0]
max = [10, 10]
[sensor]
labels = "neighbours"
[comms]
rate_hz = 5
latency_s = 0.2
loss = 0.1
position_sigma_m = 0.02
heading_sigma_deg = 2
range_m = 8
stale_s = 0.5
[[robots]]
name = "A"
start = { x = 1, y = 1 }
goal = [8, 8]
[[robots]]
name = "B"
start = { x = 8, y = 1 }
goal = [1, 8]
[robots.sensor]
labels = "none"
label_margin = 0.2
label_depth = 0.05
)"));
  const Scenario s = sim::load_scenario(path);
  EXPECT_EQ(s.robots[0].sensor.labels, sim::SensorSpec::Labels::kNeighbours);
  EXPECT_EQ(s.robots[1].sensor.labels, sim::SensorSpec::Labels::kNone);
  EXPECT_DOUBLE_EQ(s.robots[1].sensor.label_margin, 0.2);
  EXPECT_DOUBLE_EQ(s.robots[1].sensor.label_depth, 0.05);
  EXPECT_DOUBLE_EQ(s.robots[0].sensor.label_depth, 1.0);
  EXPECT_DOUBLE_EQ(s.comms.rate_hz, 5);
  EXPECT_DOUBLE_EQ(s.comms.latency_s, 0.2);
  EXPECT_DOUBLE_EQ(s.comms.loss, 0.1);
  EXPECT_DOUBLE_EQ(s.comms.position_sigma, 0.02);
  EXPECT_NEAR(s.comms.heading_sigma, 2 * kDeg, 1e-15);
  EXPECT_DOUBLE_EQ(s.comms.range, 8);
  EXPECT_DOUBLE_EQ(s.comms.stale_s, 0.5);
  // an override changes the labels of every robot that does not set its own, and the hash
  const Scenario o = sim::load_scenario("narrow_passage", {{"sensor.labels", "\"none\""}});
  EXPECT_EQ(o.robots[0].sensor.labels, sim::SensorSpec::Labels::kNone);
  EXPECT_NE(sim::canonical_text(o), canon);
}

TEST(ScenarioTest, VortexSignIsTheWarehouseTrafficRuleAndGoalElsewhere) {
  const Scenario wh = sim::load_scenario("warehouse_1000");
  ASSERT_FALSE(wh.robots.empty());
  for (const auto& r : wh.robots) {
    ASSERT_EQ(r.params.vortex_sign, VortexSign::kCounterClockwise) << r.name;
  }
  EXPECT_NE(sim::canonical_text(wh).find("\nvortex_sign = \"ccw\"\n"), std::string::npos);
  const Scenario np = sim::load_scenario("narrow_passage");
  for (const auto& r : np.robots) {
    EXPECT_EQ(r.params.vortex_sign, VortexSign::kGoal) << r.name;
  }
  TempDir dir;
  const std::string path =
      dir.write("cw.toml", std::string(kMinimal) + "[robots.controller]\nvortex_sign = \"cw\"\n");
  const Scenario cw = sim::load_scenario(path);
  EXPECT_EQ(cw.robots[0].params.vortex_sign, VortexSign::kClockwise);
  EXPECT_NE(sim::canonical_text(cw).find("\nvortex_sign = \"cw\"\n"), std::string::npos);
  const Scenario traffic = sim::load_scenario(dir.write(
      "traffic.toml", std::string(kMinimal) + "[robots.controller]\nvortex_sign = \"traffic\"\n"));
  EXPECT_EQ(traffic.robots[0].params.vortex_sign, VortexSign::kTraffic);
  EXPECT_NE(sim::canonical_text(traffic).find("\nvortex_sign = \"traffic\"\n"), std::string::npos);
  const Scenario island = sim::load_scenario(dir.write(
      "island.toml", std::string(kMinimal) + "[robots.controller]\nvortex_sign = \"island\"\n"));
  EXPECT_EQ(island.robots[0].params.vortex_sign, VortexSign::kIsland);
  EXPECT_NE(sim::canonical_text(island).find("\nvortex_sign = \"island\"\n"), std::string::npos);
}

TEST(ScenarioTest, ControllerTablesLayerAndFileControllerNameApplies) {
  TempDir dir;
  const std::string path = dir.write("layers.toml", R"(description = "layers"

[world]
min = [0, 0]
max = [10, 10]

[controller]
k_t = 0.3
name = "vpf-reactive"

[follower_controller]
v_max = 0.6

[[robots]]
name = "L"
role = "leader"
start = { x = 1, y = 3, theta_deg = 90 }
goal = [8, 8]

[robots.controller]
k_n = 0.15
safety_sector_deg = 45

[[robots]]
name = "S"
start = { x = 5, y = 1, theta_deg = 0 }
goal = [8, 2]

[robots.controller]
name = "apf"

[[robots]]
name = "F"
leader = "L"
)");
  const Scenario s = sim::load_scenario(path);
  ASSERT_EQ(s.robots.size(), 3u);
  EXPECT_EQ(s.robots[0].controller, "vpf-reactive");
  EXPECT_FALSE(s.robots[0].params.escape);
  EXPECT_DOUBLE_EQ(s.robots[0].params.k_t, 0.3);
  EXPECT_DOUBLE_EQ(s.robots[0].params.k_n, 0.15);
  EXPECT_NEAR(s.robots[0].params.safety_sector, 45 * kDeg, 1e-15);
  EXPECT_DOUBLE_EQ(s.robots[0].params.v_max, 0.4);
  EXPECT_EQ(s.robots[1].controller, "apf");
  EXPECT_EQ(s.robots[1].params.method, Method::kApf);
  EXPECT_DOUBLE_EQ(s.robots[2].params.v_max, 0.6);  // follower_controller
  EXPECT_DOUBLE_EQ(s.robots[2].params.k_t, 0.3);    // controller applies to followers too
  // the follower sits on its default slot (l_d = 1, psi_d = pi) behind the leader heading +y
  EXPECT_NEAR(s.robots[2].start.x, 1.0, 1e-12);
  EXPECT_NEAR(s.robots[2].start.y, 3.0 - 1.0 - 0.2, 1e-12);
  EXPECT_NEAR(s.robots[2].start.theta, kPi / 2, 1e-12);
  // --controller wins over the file for every goal-seeking robot
  const Scenario o = sim::load_scenario(path, {}, "vpf");
  EXPECT_EQ(o.robots[0].controller, "vpf");
  EXPECT_EQ(o.robots[1].controller, "vpf");
  EXPECT_EQ(o.robots[1].params.method, Method::kVelocityPotential);
  EXPECT_TRUE(o.robots[1].params.escape);
}

TEST(ScenarioTest, FollowerChainsStartOnTheirSlots) {
  TempDir dir;
  const std::string path = dir.write("chain.toml", R"(description = "a column of three"

[world]
min = [0, 0]
max = [10, 10]

[[robots]]
name = "A"
role = "leader"
start = { x = 6, y = 5, theta_deg = 0 }
goal = [9, 5]

[[robots]]
name = "B"
leader = "A"

[[robots]]
name = "C"
leader = "B"
slot_range = 1.5
)");
  const Scenario s = sim::load_scenario(path);
  ASSERT_EQ(s.robots.size(), 3u);
  EXPECT_EQ(s.robots[2].leader, "B");
  EXPECT_NEAR(s.robots[1].start.x, 6 - 1.0 - 0.2, 1e-12);
  EXPECT_NEAR(s.robots[2].start.x, 6 - 1.0 - 0.2 - 1.5 - 0.2, 1e-12);
  EXPECT_NEAR(s.robots[2].start.y, 5, 1e-12);
  // a cycle through a chain is named
  const std::string msg = error_of(dir, R"(description = "cycle"
[world]
min = [0, 0]
max = [10, 10]
[[robots]]
name = "A"
leader = "C"
start = { x = 1, y = 1 }
[[robots]]
name = "B"
leader = "A"
start = { x = 3, y = 1 }
[[robots]]
name = "C"
leader = "B"
start = { x = 5, y = 1 }
)");
  EXPECT_TRUE(mentions(msg, "bad.toml:7:10: robots[0].leader: leader cycle A -> C -> B -> A"));
}

// ---- overrides ----

TEST(ScenarioTest, OverridesChangeValuesAndAreValidatedLikeTheFile) {
  const Scenario s = sim::load_scenario("narrow_passage",
                                        {{"termination.t_max", "300"},
                                         {"robots[0].start.x", "1.5"},
                                         {"controller.k_t", "0.25"},
                                         {"termination.mode", "paper"},  // a bare word is a string
                                         {"robots[1].sensor.rays", "180"},
                                         {"run.seeds", "[5, 15]"},
                                         {"clutter.enabled", "false"}});
  EXPECT_DOUBLE_EQ(s.termination.t_max, 300);
  EXPECT_DOUBLE_EQ(s.robots[0].start.x, 1.5);
  for (const auto& r : s.robots) {
    EXPECT_DOUBLE_EQ(r.params.k_t, 0.25);  // a new [controller] table, for every robot
  }
  EXPECT_EQ(s.termination.mode, sim::Termination::Mode::kPaper);
  EXPECT_EQ(s.robots[1].sensor.rays, 180);
  EXPECT_EQ(s.robots[2].sensor.rays, 360);
  EXPECT_EQ(sim::default_seeds(s), std::make_pair(std::uint64_t{5}, std::uint64_t{15}));
  EXPECT_FALSE(s.clutter.enabled);

  // an element of an array
  const Scenario p =
      sim::load_scenario("transfer_1", {{"stations[0].delivery_points[0]", "[1.8, 2.4]"}});
  EXPECT_DOUBLE_EQ(p.robots[0].goal.y(), 2.4);
}

TEST(ScenarioTest, BadOverridesNameTheSetKey) {
  const auto err = [](const Overrides& ov) {
    try {
      (void)sim::load_scenario("narrow_passage", ov);
    } catch (const ScenarioError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_TRUE(mentions(err({{"termination.t_max", "-1"}}), "--set termination.t_max: must be > 0"));
  EXPECT_TRUE(mentions(err({{"termination.t_max", "\"x\""}}),
                       "--set termination.t_max: expected a number"));
  EXPECT_TRUE(mentions(err({{"robots[0].sensor.rays", "5000"}}),
                       "--set robots[0].sensor.rays: must be in 1..1024"));
  EXPECT_TRUE(mentions(err({{"robots[0].colour", "1"}}), "--set robots[0].colour: unknown key"));
  EXPECT_TRUE(mentions(err({{"wrold.max", "[1, 1]"}}), "--set wrold.max: wrold: unknown key"));
  EXPECT_TRUE(mentions(err({{"robots[7].start.x", "1"}}),
                       "--set robots[7].start.x: index 7 is out of range"));
  EXPECT_TRUE(mentions(err({{"robots[0].start.x", "nan"}}),
                       "--set robots[0].start.x: must be a finite number"));
  EXPECT_TRUE(mentions(err({{"robots[0].start.x", "4.0"}, {"robots[0].start.y", "1.0"}}),
                       "--set robots[0].start.x: start (4, 1) is inside station 'E1'"));
  EXPECT_TRUE(mentions(err({{"robots..x", "1"}}), "--set robots..x: bad key path"));
  EXPECT_TRUE(mentions(err({{"robots[a].x", "1"}}), "--set robots[a].x: bad key path"));
  EXPECT_TRUE(mentions(err({{"world.min.x", "1"}}), "--set world.min.x: 'world.min' is an array"));
  EXPECT_TRUE(mentions(err({{"world.max", "[1, 2"}}),
                       "--set world.max: the value '[1, 2' is not a TOML value"));
  // UTF-8 is allowed in string values, also in --set (keys stay ASCII)
  EXPECT_EQ(sim::load_scenario("transfer_2", {{"description", "\"caf\xc3\xa9\""}}).description,
            "caf\xc3\xa9");
  EXPECT_TRUE(mentions(err({{"description", "caf\xc3\xa9"}}), "--set description:1:"));
  // an override error never points into the file
  EXPECT_EQ(err({{"termination.t_max", "-1"}}).find(".toml:"), std::string::npos);
}

// ---- canonical text ----

TEST(ScenarioTest, CanonicalTextIsStableAndReflectsOverridesButNotThePath) {
  const Scenario a = sim::load_scenario("transfer_2");
  const Scenario b = sim::load_scenario("transfer_2");
  EXPECT_EQ(sim::canonical_text(a), sim::canonical_text(b));
  EXPECT_NE(sim::canonical_text(a).find("name = \"transfer_2\""), std::string::npos);
  EXPECT_EQ(sim::canonical_text(a).find(a.source_path), std::string::npos);
  // rendering again from the struct gives the same text
  Scenario c = a;
  c.canonical.clear();
  EXPECT_EQ(sim::canonical_text(c), sim::canonical_text(a));
  // an override that changes a value changes the text; one that restates a default does not
  const Scenario d = sim::load_scenario("transfer_2", {{"termination.t_max", "201"}});
  EXPECT_NE(sim::canonical_text(d), sim::canonical_text(a));
  EXPECT_NE(sim::canonical_text(d).find("t_max = 201.0"), std::string::npos);
  const Scenario e = sim::load_scenario("transfer_2", {{"controller.k_n", "0.1"}});
  EXPECT_EQ(sim::canonical_text(e), sim::canonical_text(a));
  // the same content under the same name elsewhere renders identically; comments do not matter
  TempDir dir;
  std::ifstream in(a.source_path);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string copy = dir.write("transfer_2.toml", "# a comment\n" + text);
  EXPECT_EQ(sim::canonical_text(sim::load_scenario(copy)), sim::canonical_text(a));
  // every number reads back exactly (shortest round-trip form)
  EXPECT_NE(sim::canonical_text(a).find("theta = 0.5"), std::string::npos);
}

// ---- lookup ----

TEST(ScenarioTest, ScenarioPathIsSearchedFirstAndPathsWork) {
  TempDir dir;
  dir.write("zz_custom.toml", kMinimal);
  dir.write("wall.toml", std::string(kMinimal) + "\n# shadows the built-in wall\n");
  ASSERT_EQ(::setenv("VPF_SCENARIO_PATH", ("/nonexistent:" + dir.path().string()).c_str(), 1), 0);
  const Scenario s = sim::load_scenario("zz_custom");
  EXPECT_EQ(s.name, "zz_custom");
  EXPECT_EQ(sim::load_scenario("wall").description, "minimal");
  dir.write("zz_broken.toml", "description = [\n");
  bool listed = false;
  bool broken_listed = false;
  for (const auto& info : sim::list_scenarios()) {
    listed = listed || (info.name == "zz_custom" && info.description == "minimal");
    broken_listed =
        broken_listed || (info.name == "zz_broken" && info.description.rfind("(invalid: ", 0) == 0);
    if (info.name == "wall") {
      EXPECT_EQ(fs::path(info.path).parent_path(), dir.path());
    }
  }
  EXPECT_TRUE(listed);
  EXPECT_TRUE(broken_listed);
  ::unsetenv("VPF_SCENARIO_PATH");
  EXPECT_NE(sim::load_scenario("wall").description, "minimal");
  EXPECT_THROW((void)sim::load_scenario("zz_custom"), ScenarioError);
  // a path loads directly, its name is the stem
  const Scenario p = sim::load_scenario((dir.path() / "zz_custom.toml").string());
  EXPECT_EQ(p.name, "zz_custom");
  try {
    (void)sim::load_scenario("no_such_scenario");
    FAIL();
  } catch (const ScenarioError& e) {
    EXPECT_TRUE(mentions(e.what(), "no_such_scenario: no scenario of that name"));
  }
  EXPECT_THROW((void)sim::load_scenario((dir.path() / "missing.toml").string()), ScenarioError);
}

// ---- validation ----

TEST(ScenarioTest, SubstepsAreChosenAndCheckedAgainstRadiusOverFour) {
  TempDir dir;
  const std::string fast =
      std::string(kMinimal) + "\n[robots.controller]\nradius = 0.05\nv_max = 1.0\n";
  // 1.0 * 0.1 / n <= 0.0125  ->  n >= 8
  const std::string path = dir.write("fast.toml", fast);
  EXPECT_EQ(sim::load_scenario(path).substeps, 8);
  EXPECT_EQ(sim::load_scenario(path, {{"run.substeps", "8"}}).substeps, 8);
  EXPECT_TRUE(mentions(error_of(dir, fast, {{"run.substeps", "7"}}),
                       "--set run.substeps: 7 sub-steps let robot 'R0' move more than radius / 4"));
  // slow robots keep the default of method.md §1 (T_c / 5)
  EXPECT_EQ(sim::load_scenario(dir.write("slow.toml", kMinimal)).substeps, 5);
  EXPECT_EQ(sim::load_scenario(dir.write("slow.toml", kMinimal), {{"run.substeps", "1"}}).substeps,
            1);
}

TEST(ScenarioTest, ShapesSensorsAndEventsAreRead) {
  TempDir dir;
  const std::string path = dir.write("shapes.toml", std::string(kMinimal) + R"(
[robots.sensor]
kind = "sonar"
sonar_cone_deg = 30
range_max = 5

[[obstacles]]
name = "tri"
shape = "polygon"
points = [[4, 4], [5, 4], [4.5, 5]]

[[obstacles]]
name = "rot"
center = [7, 3]
half_extents = [0.5, 0.2]
angle_deg = 30

[[obstacles]]
shape = "circle"
center = [2, 7]
radius = 0.4

[[events]]
time = 20
kind = "move"
obstacle = "rot"
to = [6, 3]

[[events]]
time = 10
kind = "appear"
obstacle = "late"
shape = "circle"
center = [5, 8]
radius = 0.3

[[events]]
time = 30
kind = "disappear"
obstacle = "late"
)");
  const Scenario s = sim::load_scenario(path);
  ASSERT_EQ(s.obstacles.size(), 3u);
  EXPECT_EQ(s.obstacles[0].shape.kind, sim::Shape::Kind::kPolygon);
  EXPECT_NEAR(s.obstacles[1].shape.angle, 30 * kDeg, 1e-15);
  EXPECT_EQ(s.obstacles[2].name, "obstacle2");
  EXPECT_DOUBLE_EQ(s.obstacles[2].shape.radius, 0.4);
  const auto& sonar = s.robots[0].sensor;
  EXPECT_EQ(sonar.kind, sim::SensorSpec::Kind::kSonar);
  EXPECT_EQ(sonar.sonar_angles.size(), 8u);  // the Pioneer front ring
  EXPECT_NEAR(sonar.sonar_cone, 30 * kDeg, 1e-15);
  ASSERT_EQ(s.events.size(), 3u);
  EXPECT_DOUBLE_EQ(s.events[0].time_s, 10);  // sorted by time
  EXPECT_EQ(s.events[1].kind, sim::WorldEvent::Kind::kMove);
  EXPECT_DOUBLE_EQ(s.events[1].to.x(), 6);
  EXPECT_EQ(s.events[2].kind, sim::WorldEvent::Kind::kDisappear);
}

struct BadCase {
  const char* what;
  std::string text;
  const char* location;  // ":line:col: " expected right after the file name
  const char* message;
};

TEST(ScenarioTest, ErrorsNameFileLineColAndKey) {
  const std::string m = kMinimal;
  const std::vector<BadCase> cases = {
      {"unknown top-level key", m + "colour = 1\n", ":12:1: ", "colour: unknown key"},
      {"typo in a robot", m + "stat = 1\n", ":12:1: ", "robots[0].stat: unknown key"},
      {"wrong type", m + "\n[termination]\nt_max = true\n",
       ":14:9: ", "termination.t_max: expected a number, got a boolean"},
      {"integer expected", m + "\n[robots.sensor]\nrays = 360.0\n",
       ":14:8: ", "robots[0].sensor.rays: expected an integer, got a float"},
      {"negative noise", m + "\n[robots.sensor]\nnoise_sigma = -0.1\n",
       ":14:15: ", "robots[0].sensor.noise_sigma: must be >= 0"},
      {"range_min >= range_max", m + "\n[robots.sensor]\nrange_min = 6\n",
       ":14:13: ", "robots[0].sensor.range_min: range_min (6) must be < range_max (5)"},
      {"mount outside the body", m + "\n[robots.sensor]\nmount = { x = 0.3 }\n",
       ":14:9: ", "robots[0].sensor.mount: the sensor mount must lie inside the robot body"},
      {"fov over 360", m + "\n[robots.sensor]\nfov_deg = 400\n",
       ":14:11: ", "robots[0].sensor.fov_deg: must be in (0, 360]"},
      {"dropout 1", m + "\n[robots.sensor]\ndropout = 1.0\n",
       ":14:11: ", "robots[0].sensor.dropout: must be in [0, 1)"},
      {"v_min above v_max", m + "\n[robots.controller]\nv_min = 0.5\n",
       ":14:9: ", "robots[0].controller.v_min: v_min (0.5) must not exceed v_max (0.4)"},
      {"trap_progress 1", m + "\n[robots.controller]\ntrap_progress = 1\n",
       ":14:17: ", "robots[0].controller.trap_progress: must be in (0, 1)"},
      {"escape set directly", m + "\n[robots.controller]\nescape = false\n",
       ":14:1: ", "robots[0].controller.escape: is set by the controller name"},
      {"control_period per robot", m + "\n[robots.controller]\ncontrol_period = 0.2\n",
       ":14:1: ", "robots[0].controller.control_period: is run.control_period"},
      {"radians key", m + "\n[robots.controller]\nsafety_sector = 1.0\n",
       ":14:1: ", "robots[0].controller.safety_sector: angles are given in degrees"},
      {"bad enum", m + "\n[robots.controller]\nomega_mode = \"paper\"\n",
       ":14:14: ", "robots[0].controller.omega_mode: unknown value \"paper\""},
      {"bad vortex sign", m + "\n[robots.controller]\nvortex_sign = \"right\"\n", ":14:15: ",
       "robots[0].controller.vortex_sign: unknown value \"right\" (expected one of \"goal\", "
       "\"ccw\", \"cw\", \"traffic\", \"island\")"},
      {"bad labels", m + "\n[robots.sensor]\nlabels = \"truth\"\n", ":14:10: ",
       "robots[0].sensor.labels: unknown value \"truth\" (expected one of \"none\", "
       "\"neighbours\", \"oracle\")"},
      {"label margin", m + "\n[sensor]\nlabel_margin = 2\n",
       ":14:16: ", "sensor.label_margin: must be <= 1 m"},
      {"slide clearance", m + "\n[robots.controller]\nslide_clearance = -0.1\n",
       ":14:19: ", "robots[0].controller.slide_clearance: must be >= 0"},
      {"traffic exit time", m + "\n[controller]\ntraffic_exit_time = -8\n",
       ":14:21: ", "controller.traffic_exit_time: must be >= 0"},
      {"label depth", m + "\n[sensor]\nlabel_depth = -0.1\n",
       ":14:15: ", "sensor.label_depth: must be >= 0"},
      {"comms loss over 1", m + "\n[comms]\nloss = 1.5\n",
       ":14:8: ", "comms.loss: must be in [0, 1]"},
      {"comms rate 0", m + "\n[comms]\nrate_hz = 0\n", ":14:11: ", "comms.rate_hz: must be > 0"},
      {"comms latency", m + "\n[comms]\nlatency_s = -1\n",
       ":14:13: ", "comms.latency_s: must be >= 0"},
      {"comms unknown key", m + "\n[comms]\nbandwidth = 1\n",
       ":14:1: ", "comms.bandwidth: unknown key"},
      {"comms radians", m + "\n[comms]\nheading_sigma = 1\n",
       ":14:1: ", "comms.heading_sigma: angles are given in degrees"},
      {"world inverted", "description = \"x\"\n[world]\nmin = [0, 0]\nmax = [0, 10]\n",
       ":4:7: ", "world.max: world max must exceed min"},
      {"world min not a pair", "description = \"x\"\n[world]\nmin = [0]\nmax = [1, 1]\n",
       ":3:7: ", "world.min: expected [x, y], got an array of 1"},
      {"no robots", "description = \"x\"\n[world]\nmin = [0, 0]\nmax = [1, 1]\n",
       ":1:1: ", "robots: at least one"},
      {"no description", "[world]\nmin = [0, 0]\nmax = [1, 1]\n", ":1:1: ", "description: missing"},
      {"multi-line description", "description = \"a\\nb\"\n",
       ":1:15: ", "description: must be one line"},
      {"scenario name key", "name = \"x\"\n" + m,
       ":1:8: ", "name: the scenario's name is its file"},
      {"bad seeds", m + "\n[run]\nseeds = [10, 5]\n",
       ":14:9: ", "run.seeds: needs 0 <= first < last"},
      {"control period too long", m + "\n[run]\ncontrol_period = 2\n",
       ":14:18: ", "run.control_period: must be <= 1 s"},
      {"duplicate robot",
       m + "\n[[robots]]\nname = \"R0\"\nstart = { x = 5, y = 5 }\ngoal = [2, 8]\n",
       ":13:1: ", "robots[1].name: duplicate robot name 'R0'"},
      {"bad robot name",
       m + "\n[[robots]]\nname = \"R 1\"\nstart = { x = 5, y = 5 }\ngoal = [2, 8]\n",
       ":14:8: ", "robots[1].name: 'R 1' is not a valid name"},
      {"missing start",
       "description = \"x\"\n[world]\nmin = [0, 0]\nmax = [9, 9]\n[[robots]]\ngoal = [1, 1]\n",
       ":5:1: ", "robots[0]: start: missing"},
      {"missing start.y",
       "description = \"x\"\n[world]\nmin = [0, 0]\nmax = [9, 9]\n[[robots]]\n"
       "start = { x = 1 }\ngoal = [5, 5]\n",
       ":6:9: ", "robots[0].start.y: missing"},
      {"single robot as leader",
       m + "\n[[robots]]\nname = \"F\"\nleader = \"R0\"\nstart = { x = 5, y = 5 }\n",
       ":15:10: ", "robots[1].leader: 'R0' is a single robot"},
      {"leader without a start", m + "\n[[robots]]\nname = \"F\"\nrole = \"leader\"\n",
       ":13:1: ", "robots[1]: start: missing"},
      {"follower before leader",
       "description = \"x\"\n[world]\nmin = [0, 0]\nmax = [9, 9]\n"
       "[[robots]]\nname = \"F\"\nleader = \"L\"\nstart = { x = 5, y = 5 }\n"
       "[[robots]]\nname = \"L\"\nrole = \"leader\"\nstart = { x = 1, y = 1 }\ngoal = [8, 8]\n",
       ":7:10: ", "robots[0].leader: leader 'L' must be listed before its followers"},
      {"follows itself",
       "description = \"x\"\n[world]\nmin = [0, 0]\nmax = [9, 9]\n"
       "[[robots]]\nname = \"F\"\nleader = \"F\"\nstart = { x = 5, y = 5 }\n",
       ":7:10: ", "robots[0].leader: a robot cannot follow itself"},
      {"slot on a single", m + "slot_range = 1.0\n",
       ":12:14: ", "robots[0].slot_range: only followers"},
      {"delivery point out of range",
       "description = \"x\"\n[world]\nmin = [0, 0]\nmax = [9, 9]\n[[stations]]\nname = \"S\"\n"
       "min = [4, 4]\nmax = [5, 5]\ndelivery_points = [[4.5, 5.6]]\n[[robots]]\n"
       "start = { x = 1, y = 1 }\ngoal = \"S\"\ndelivery_point = 1\n",
       ":13:18: ", "robots[0].delivery_point: station 'S' has delivery points 0..0, got 1"},
      {"station without delivery points",
       "description = \"x\"\n[world]\nmin = [0, 0]\nmax = [9, 9]\n[[stations]]\nname = \"S\"\n"
       "min = [4, 4]\nmax = [5, 5]\n[[robots]]\nstart = { x = 1, y = 1 }\ngoal = \"S\"\n",
       ":11:8: ", "robots[0].goal: station 'S' has no delivery_points"},
      {"goal outside the world",
       m + "\n[[robots]]\nname = \"R1\"\nstart = { x = 5, y = 5 }\ngoal = [10, 5]\n",
       ":16:8: ", "robots[1].goal: goal (10, 5) with radius 0.25 is not inside the world"},
      {"goal next to a wall segment",
       m + "\n[[obstacles]]\nshape = \"segment\"\npoints = [[8.1, 7], [8.1, 9]]\n",
       ":10:8: ", "robots[0].goal: goal (8, 8) overlaps obstacle 'obstacle0' (clearance -0.15 m)"},
      {"zero-length segment",
       m + "\n[[obstacles]]\nshape = \"segment\"\npoints = [[5, 5], [5, 5]]\n",
       ":15:10: ", "obstacles[0].points: segment length 0 m"},
      {"radius on a box",
       m + "\n[[obstacles]]\ncenter = [5, 5]\nhalf_extents = [1, 1]\nradius = 1\n",
       ":16:10: ", "obstacles[0].radius: only circles have a radius"},
      {"box both ways", m + "\n[[obstacles]]\nmin = [4, 4]\nmax = [5, 5]\ncenter = [5, 5]\n",
       ":16:10: ", "obstacles[0].center: give either min/max or center/half_extents"},
      {"shape outside the world", m + "\n[[obstacles]]\nmin = [9, 4]\nmax = [11, 5]\n",
       ":13:1: ", "obstacles[0]: shape reaches outside the world"},
      {"duplicate obstacle name",
       m + "\n[[obstacles]]\nname = \"a\"\nmin = [4, 4]\nmax = [5, 5]\n[[obstacles]]\nname = "
           "\"a\"\n"
           "min = [6, 4]\nmax = [7, 5]\n",
       ":18:8: ", "obstacles[1].name: duplicate name 'a'"},
      {"event after t_max",
       m + "\n[[events]]\ntime = 500\nkind = \"disappear\"\nobstacle = \"x\"\n",
       ":14:8: ", "events[0].time: event at 500 s is after termination.t_max"},
      {"appear on a goal",
       m + "\n[[events]]\ntime = 5\nkind = \"appear\"\nobstacle = \"x\"\nmin = [7.5, 7.5]\nmax = "
           "[9, 9]\n",
       ":13:1: ", "events[0]: the appearing obstacle covers the goal of robot 'R0'"},
      {"move onto a goal",
       m + "\n[[obstacles]]\nname = \"b\"\nmin = [4, 4]\nmax = [5, 5]\n"
           "[[events]]\ntime = 5\nkind = \"move\"\nobstacle = \"b\"\nto = [8, 8.5]\n",
       ":21:6: ", "events[0].to: the moved obstacle covers the goal of robot 'R0'"},
      {"move out of the world",
       m + "\n[[obstacles]]\nname = \"b\"\nmin = [4, 4]\nmax = [5, 5]\n"
           "[[events]]\ntime = 5\nkind = \"move\"\nobstacle = \"b\"\nto = [9.8, 1]\n",
       ":21:6: ", "events[0].to: shape reaches outside the world"},
      {"reserved name", m + "\n[[obstacles]]\nname = \"__wall0\"\nmin = [4, 4]\nmax = [5, 5]\n",
       ":14:8: ",
       "obstacles[0].name: names starting with \"__\", \"clutter_\" or \"layout_\" are reserved"},
      {"move without to",
       m + "\n[[obstacles]]\nname = \"b\"\nmin = [4, 4]\nmax = [5, 5]\n"
           "[[events]]\ntime = 5\nkind = \"move\"\nobstacle = \"b\"\n",
       ":17:1: ", "events[0].to: missing"},
      {"clutter density", m + "\n[clutter]\ndensity = 0.9\n",
       ":14:11: ", "clutter.density: must be in [0, 0.5]"},
      {"clutter sizes inverted", m + "\n[clutter]\nbox_half_min = 0.6\n",
       ":13:1: ", "clutter: box_half_min must not exceed box_half_max"},
      {"clutter attempts", m + "\n[clutter]\nmax_attempts = 0\n",
       ":14:16: ", "clutter.max_attempts: must be in 1..1000,"},
      {"y range inverted", m + "\n[randomization]\nstart_y_range = [0.5, 0.1]\n",
       ":14:17: ", "randomization.start_y_range: expected [y_lo, y_hi] with y_lo <= y_hi"},
      {"jitter pushes into a wall", m + "\n[[obstacles]]\nmin = [1.3, 0]\nmax = [2, 2]\n",
       ":9:9: ", "robots[0].start: start (1, 1) overlaps obstacle 'obstacle0'"},
      {"leader sensor on a single", m + "\n[robots.leader_sensor]\nrange_sigma = 0.1\n",
       ":13:1: ", "robots[0].leader_sensor: only followers measure a leader"},
      {"tab in a value is fine but a CR alone is not", m + "x = 1\r", ":12:6: ", "byte 0x0D"},
      {"delivery point inside an obstacle",
       m + "\n[[stations]]\nname = \"S\"\nmin = [4, 4]\nmax = [5, 5]\n"
           "delivery_points = [[4.5, 5.6], [6.5, 6.5]]\n[[obstacles]]\nmin = [6, 6]\nmax = [7, "
           "7]\n",
       ":17:32: ", "stations[0].delivery_points[1]: delivery point (6.5, 6.5) is inside obstacle"},
      {"delivery point on its station",
       m + "\n[[stations]]\nname = \"S\"\nmin = [4, 4]\nmax = [5, 5]\n"
           "delivery_points = [[4.5, 4.5]]\n",
       ":17:20: ",
       "stations[0].delivery_points[0]: delivery point (4.5, 4.5) is inside station 'S'"},
      {"route of one point", m + "route = [[1, 1]]\n",
       ":12:9: ", "robots[0].route: a route needs 2 to 10000 points, got 1"},
      {"route leaves the world", m + "route = [[1, 1], [12, 1]]\n",
       ":12:18: ", "robots[0].route[1]: route point outside the world"},
      {"table as a value", m + "\n[robots.start]\nx = 1\n",
       ":13:1: ", "syntax error: Error while parsing table header: cannot redefine existing table"},
  };
  TempDir dir;
  for (const BadCase& c : cases) {
    SCOPED_TRACE(c.what);
    const std::string path = (dir.path() / "bad.toml").string();
    const std::string msg = error_of(dir, c.text);
    ASSERT_FALSE(msg.empty()) << "accepted";
    EXPECT_TRUE(mentions(msg, path + c.location));
    EXPECT_TRUE(mentions(msg, c.message));
  }
}

TEST(ScenarioTest, GeometryHelpersAreExact) {
  sim::Shape box;
  box.kind = sim::Shape::Kind::kBox;
  box.center = sim::Vec2d(1, 1);
  box.half_extents = sim::Vec2d(1, 0.5);
  box.angle = kPi / 2;  // now 1 wide in x, 2 tall in y
  EXPECT_NEAR(sim::scenario_geom::shape_distance(box, sim::Vec2d(2.5, 1)), 1.0, 1e-12);
  EXPECT_NEAR(sim::scenario_geom::shape_distance(box, sim::Vec2d(1, 3)), 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(sim::scenario_geom::shape_distance(box, sim::Vec2d(1.2, 1.8)), 0);
  const auto [lo, hi] = sim::scenario_geom::shape_bounds(box);
  EXPECT_NEAR(lo.x(), 0.5, 1e-12);
  EXPECT_NEAR(hi.y(), 2.0, 1e-12);
  sim::Shape tri;
  tri.kind = sim::Shape::Kind::kPolygon;
  tri.points = {sim::Vec2d(0, 0), sim::Vec2d(2, 0), sim::Vec2d(0, 2)};
  EXPECT_EQ(sim::scenario_geom::polygon_problem(tri.points), "");
  EXPECT_DOUBLE_EQ(sim::scenario_geom::shape_distance(tri, sim::Vec2d(0.5, 0.5)), 0);
  EXPECT_NEAR(sim::scenario_geom::shape_distance(tri, sim::Vec2d(2, 2)), std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(sim::scenario_geom::shape_distance(tri, sim::Vec2d(-1, -1)), std::sqrt(2.0), 1e-12);
  // a pentagram has only left turns but winds twice
  std::vector<sim::Vec2d> star;
  for (int k = 0; k < 5; ++k) {
    const double a = kPi / 2 + 2 * (2 * kPi / 5) * k;
    star.emplace_back(std::cos(a), std::sin(a));
  }
  EXPECT_NE(sim::scenario_geom::polygon_problem(star).find("self-intersecting"), std::string::npos);
  // the regular octagon is fine, clockwise it is not
  std::vector<sim::Vec2d> oct;
  for (int k = 0; k < 8; ++k) {
    oct.emplace_back(std::cos(k * kPi / 4), std::sin(k * kPi / 4));
  }
  EXPECT_EQ(sim::scenario_geom::polygon_problem(oct), "");
  std::reverse(oct.begin(), oct.end());
  EXPECT_NE(sim::scenario_geom::polygon_problem(oct).find("clockwise"), std::string::npos);
}

}  // namespace
}  // namespace vpf
