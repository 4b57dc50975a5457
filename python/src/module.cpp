// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
/// @file
/// vpf._vpf: the Python bindings (issue #25). The package vpf (python/vpf/) wraps these in the
/// documented API; this module is its compiled half: scenarios, the batch run of seeds (the rows
/// of summary.csv / robots.csv / trajectories written by the same code as vpfsim's), the stepped
/// Simulation with external commands, and the core controllers on user-given scans.
///
/// Host code: every bad input raises a Python exception (ValueError, vpf.ScenarioError), never
/// aborts; the firmware controllers keep their contract (a Status, no exceptions) and their
/// status is returned as its name.

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <exception>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <vpf/follower_controller.hpp>
#include <vpf/goal_controller.hpp>
#include <vpf/params.hpp>
#include <vpf/scan.hpp>
#include <vpf/sim/compress.hpp>
#include <vpf/sim/results_csv.hpp>
#include <vpf/sim/run.hpp>
#include <vpf/sim/scenario.hpp>
#include <vpf/sim/trajectory.hpp>

#include "run/mission.hpp"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

namespace py = pybind11;
using vpf::sim::kMaxRays;

namespace {

using Scan = vpf::RayScan<double, kMaxRays>;
using Overrides = std::vector<std::pair<std::string, std::string>>;

/// A loaded scenario and what it was loaded from (vpf.run(controller=...) loads it again with
/// the controller, as vpfsim --controller does).
struct PyScenario {
  std::shared_ptr<const vpf::sim::Scenario> scenario;
  std::string source;
  Overrides overrides;
  std::string controller;
};

PyScenario load(const std::string& name_or_path, const Overrides& overrides,
                const std::string& controller) {
  PyScenario s;
  s.scenario = std::make_shared<const vpf::sim::Scenario>(
      vpf::sim::load_scenario(name_or_path, overrides, controller));
  s.source = name_or_path;
  s.overrides = overrides;
  s.controller = controller;
  return s;
}

const char* labels_name(vpf::sim::SensorSpec::Labels l) {
  switch (l) {
    case vpf::sim::SensorSpec::Labels::kNone:
      return "none";
    case vpf::sim::SensorSpec::Labels::kNeighbours:
      return "neighbours";
    case vpf::sim::SensorSpec::Labels::kOracle:
      return "oracle";
  }
  return "oracle";
}

/// One seed as the tables have it: the summary row, the robots rows, the trajectory file.
struct SeedRows {
  std::uint64_t seed = 0;
  std::string summary;
  std::string robots;  ///< rows, each ending in '\n'
  std::optional<std::string> trajectory;
};

SeedRows rows_of(const vpf::sim::SeedResult& r, double control_period, bool trajectory) {
  SeedRows out;
  out.seed = r.seed;
  out.summary = vpf::sim::csv::summary_row(r, control_period);
  for (const auto& rb : r.robots) {
    out.robots.append(vpf::sim::csv::robot_row(r.seed, rb, control_period)).append("\n");
  }
  if (trajectory) {
    out.trajectory = vpf::sim::csv::trajectory_csv(r.trajectory, control_period);
  }
  return out;
}

/// Runs `seeds` on `jobs` threads without the GIL; results in the order of `seeds`. Ctrl-C (a
/// signal Python handles) stops it after the seeds in flight and raises KeyboardInterrupt.
std::vector<SeedRows> run_seeds(const PyScenario& s, const std::vector<std::uint64_t>& seeds,
                                int jobs, bool trajectories, int seed_threads) {
  if (jobs < 1) {
    throw py::value_error("jobs must be >= 1, got " + std::to_string(jobs));
  }
  std::vector<SeedRows> out(seeds.size());
  std::atomic<std::size_t> next{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  bool interrupted = false;
  const auto scenario = s.scenario;
  const auto worker = [&]() {
    while (true) {
      const std::size_t k = next.fetch_add(1);
      if (k >= seeds.size()) {
        return;
      }
      try {
        vpf::sim::RunOptions options;
        options.record_trajectory = trajectories;
        options.threads = seed_threads;
        const vpf::sim::SeedResult r = vpf::sim::run_seed(*scenario, seeds[k], options);
        out[k] = rows_of(r, scenario->control_period, trajectories);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) {
          error = std::current_exception();
        }
        next = seeds.size();
      }
    }
  };
  {
    py::gil_scoped_release release;
    const std::size_t n = std::min<std::size_t>(static_cast<std::size_t>(jobs), seeds.size());
    std::atomic<std::size_t> running{n};
    std::vector<std::thread> threads;
    for (std::size_t j = 0; j < n; ++j) {
      threads.emplace_back([&]() {
        worker();
        --running;
      });
    }
    // this thread watches for signals (Python runs its handlers only on its main thread)
    while (running.load() > 0) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      const py::gil_scoped_acquire acquire;
      if (PyErr_CheckSignals() != 0) {
        interrupted = true;
        next = seeds.size();
        break;
      }
    }
    for (auto& t : threads) {
      t.join();
    }
  }
  if (interrupted) {
    throw py::error_already_set();
  }
  if (error) {
    std::rethrow_exception(error);
  }
  return out;
}

// ---- arrays -------------------------------------------------------------------------------------

using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

template <class T, std::size_t N>
py::array_t<T> to_numpy(const std::array<T, N>& a, int count) {
  py::array_t<T> out(count);
  std::copy_n(a.begin(), count, out.mutable_data());
  return out;
}

py::array_t<std::int8_t> hits_numpy(const Scan& s) {
  py::array_t<std::int8_t> out(s.count);
  for (int k = 0; k < s.count; ++k) {
    out.mutable_data()[k] = static_cast<std::int8_t>(s.hit[static_cast<std::size_t>(k)]);
  }
  return out;
}

/// A 1-D array of `what`, or a ValueError naming it and its shape.
DoubleArray vector_of(const py::object& h, const char* what) {
  DoubleArray a = DoubleArray::ensure(h);
  if (!a) {
    throw py::value_error(std::string(what) + ": expected an array of numbers");
  }
  if (a.ndim() != 1) {
    throw py::value_error(std::string(what) + ": expected a 1-D array, got " +
                          std::to_string(a.ndim()) + " dimensions");
  }
  return a;
}

/// A fixed-size tuple of numbers (pose, goal, command), or a ValueError.
std::vector<double> numbers(const py::object& h, std::size_t n, const char* what) {
  DoubleArray a = DoubleArray::ensure(h);
  if (!a || a.ndim() != 1 || static_cast<std::size_t>(a.size()) != n) {
    throw py::value_error(std::string(what) + ": expected " + std::to_string(n) + " numbers, got " +
                          std::string(py::str(h)));
  }
  return {a.data(), a.data() + n};
}

/// A scan for the controllers from user arrays (robot frame, sorted angles, REP-117 ranges).
Scan make_scan(const py::object& ranges, const py::object& angles, const py::object& hits,
               const py::object& robot_ids, double range_max, bool full_circle) {
  const DoubleArray r = vector_of(ranges, "ranges");
  const DoubleArray a = vector_of(angles, "angles");
  if (r.size() != a.size()) {
    throw py::value_error("ranges and angles differ in length: " + std::to_string(r.size()) +
                          " and " + std::to_string(a.size()));
  }
  if (r.size() > kMaxRays) {
    throw py::value_error("a scan has at most " + std::to_string(kMaxRays) + " rays, got " +
                          std::to_string(r.size()));
  }
  if (!(std::isfinite(range_max) && range_max > 0)) {
    throw py::value_error("range_max must be finite and > 0");
  }
  const auto n = static_cast<std::size_t>(r.size());
  std::vector<int> h(n, static_cast<int>(vpf::HitClass::kStatic));
  std::vector<int> id(n, -1);
  if (!hits.is_none()) {
    const auto ha = py::array_t<int, py::array::c_style | py::array::forcecast>::ensure(hits);
    if (!ha || ha.ndim() != 1 || static_cast<std::size_t>(ha.size()) != n) {
      throw py::value_error("hit: expected a 1-D integer array as long as ranges");
    }
    for (std::size_t k = 0; k < n; ++k) {
      const int c = ha.data()[k];
      if (c < 0 || c > 2) {
        throw py::value_error("hit[" + std::to_string(k) + "] = " + std::to_string(c) +
                              ": expected 0 (none), 1 (static) or 2 (robot)");
      }
      h[k] = c;
    }
  } else {
    for (std::size_t k = 0; k < n; ++k) {
      if (!std::isfinite(r.data()[k]) || r.data()[k] > range_max) {
        h[k] = static_cast<int>(vpf::HitClass::kNone);
      }
    }
  }
  if (!robot_ids.is_none()) {
    const auto ia =
        py::array_t<std::int32_t, py::array::c_style | py::array::forcecast>::ensure(robot_ids);
    if (!ia || ia.ndim() != 1 || static_cast<std::size_t>(ia.size()) != n) {
      throw py::value_error("robot_id: expected a 1-D integer array as long as ranges");
    }
    std::copy_n(ia.data(), n, id.begin());
  }
  Scan s;
  s.clear();
  s.range_max = range_max;
  s.full_circle = full_circle;
  for (std::size_t k = 0; k < n; ++k) {
    (void)s.push_back(a.data()[k], r.data()[k], static_cast<vpf::HitClass>(h[k]), id[k]);
  }
  return s;
}

vpf::Pose2<double> pose_of(const py::object& h) {
  const auto p = numbers(h, 3, "pose (x, y, theta)");
  return {p[0], p[1], p[2]};
}

py::dict info_dict(const vpf::StepInfo<double>& i) {
  py::dict d;
  d["status"] = vpf::to_string(i.status);
  d["mode"] = vpf::to_string(i.mode);
  d["clearance_static"] = i.clearance_static;
  d["clearance_robot"] = i.clearance_robot;
  d["clusters"] = i.clusters;
  d["circulation_episodes"] = i.circulation_episodes;
  d["circulation_failed"] = i.circulation_failed;
  d["engaged"] = i.engaged;
  d["formation_error_l"] = i.formation_error_l;
  d["formation_error_psi"] = i.formation_error_psi;
  d["leader_visible"] = i.leader_visible;
  return d;
}

// ---- the stepped simulation ---------------------------------------------------------------------

/// What one robot's controller gets in one tick (a copy: it stays valid after step()).
struct PyObservation {
  vpf::sim::Observation o;
  std::string name, role, labels;
  bool has_goal = false;
  vpf::sim::Vec2d goal{0, 0};
};

class PySimulation {
 public:
  PySimulation(const PyScenario& s, std::uint64_t seed, bool record_trajectory, int threads)
      : scenario_(s.scenario), record_(record_trajectory) {
    vpf::sim::RunOptions options;
    options.record_trajectory = record_trajectory;
    options.threads = threads;
    sim_ = std::make_unique<vpf::sim::Simulation>(*scenario_, seed, options);
    seed_ = seed;
  }

  std::vector<PyObservation> observe() {
    const auto& obs = sim_->observe();
    std::vector<PyObservation> out;
    out.reserve(obs.size());
    for (const auto& o : obs) {
      const auto& spec = scenario_->robots[static_cast<std::size_t>(o.robot)];
      PyObservation p;
      p.o = o;
      p.name = spec.name;
      p.role = vpf::sim::to_string(spec.role);
      p.labels = labels_name(spec.sensor.labels);
      p.has_goal = spec.has_goal;
      p.goal = spec.goal;
      out.push_back(std::move(p));
    }
    return out;
  }

  bool step(const py::object& commands) {
    const std::size_t n = sim_->robot_count();
    std::vector<std::optional<vpf::Command<double>>> ext(n);
    if (!commands.is_none()) {
      if (py::isinstance<py::str>(commands) || !py::isinstance<py::sequence>(commands)) {
        if (!py::isinstance<py::array>(commands)) {
          throw py::type_error("step: expected one (v, omega) or None per robot, got " +
                               std::string(py::str(commands.get_type())));
        }
      }
      const py::sequence seq = py::isinstance<py::array>(commands)
                                   ? py::sequence(commands.attr("tolist")())
                                   : py::reinterpret_borrow<py::sequence>(commands);
      if (seq.size() != n) {
        throw py::value_error("step: " + std::to_string(seq.size()) + " commands for " +
                              std::to_string(n) + " robots (one (v, omega) or None each)");
      }
      for (std::size_t i = 0; i < n; ++i) {
        const py::object c = seq[i];
        if (c.is_none()) {
          continue;
        }
        const std::string what = "step: command of robot " + std::to_string(i) + " (" +
                                 scenario_->robots[i].name + ") (v, omega)";
        const auto vw = numbers(c, 2, what.c_str());
        if (!std::isfinite(vw[0]) || !std::isfinite(vw[1])) {
          throw py::value_error(what + " is not finite: " + std::string(py::str(c)));
        }
        ext[i] = vpf::Command<double>{vw[0], vw[1]};
      }
    }
    return sim_->step(ext);
  }

  bool done() const { return sim_->finished(); }

  double time() const { return sim_->time(); }

  std::uint64_t seed() const { return seed_; }

  std::size_t robots() const { return sim_->robot_count(); }

  std::vector<std::string> outcomes() const { return sim_->outcomes(); }

  SeedRows result() const { return rows_of(sim_->result(), scenario_->control_period, record_); }

  vpf::Params<double> params(std::size_t i) const {
    if (i >= sim_->robot_count()) {
      throw py::index_error("robot " + std::to_string(i) + " of " +
                            std::to_string(sim_->robot_count()));
    }
    return sim_->params(i);
  }

 private:
  std::shared_ptr<const vpf::sim::Scenario> scenario_;
  std::unique_ptr<vpf::sim::Simulation> sim_;
  std::uint64_t seed_ = 0;
  bool record_ = true;
};

// ---- controllers --------------------------------------------------------------------------------

using GoalCtl = vpf::GoalController<double, kMaxRays>;
using FollowCtl = vpf::FollowerController<double, kMaxRays>;

vpf::LeaderObservation<double> leader_of(const py::object& h) {
  vpf::LeaderObservation<double> z;
  if (h.is_none()) {
    return z;  // not visible
  }
  if (!py::isinstance<py::dict>(h)) {
    throw py::type_error(
        "leader: expected a dict (visible, range, bearing[, relative_heading, "
        "robot_id]) or None");
  }
  const auto d = py::reinterpret_borrow<py::dict>(h);
  for (const auto& kv : d) {
    const std::string k = py::str(kv.first);
    if (k != "visible" && k != "range" && k != "bearing" && k != "relative_heading" &&
        k != "robot_id" && k != "has_heading") {
      throw py::value_error("leader: unknown key '" + k +
                            "' (visible, range, bearing, has_heading, relative_heading, robot_id)");
    }
  }
  z.visible = d.contains("visible") ? d["visible"].cast<bool>() : true;
  z.range = d.contains("range") ? d["range"].cast<double>() : 0.0;
  z.bearing = d.contains("bearing") ? d["bearing"].cast<double>() : 0.0;
  if (d.contains("relative_heading") && !d["relative_heading"].is_none()) {
    z.has_heading = true;
    z.relative_heading = d["relative_heading"].cast<double>();
  }
  z.robot_id = d.contains("robot_id") ? d["robot_id"].cast<std::int32_t>() : 0;
  return z;
}

py::object leader_dict(const vpf::LeaderObservation<double>& z, int target) {
  if (target < 0) {
    return py::none();
  }
  py::dict d;
  d["visible"] = z.visible;
  d["range"] = z.range;
  d["bearing"] = z.bearing;
  d["has_heading"] = z.has_heading;
  d["relative_heading"] = z.has_heading ? py::object(py::float_(z.relative_heading)) : py::none();
  d["robot_id"] = z.robot_id;
  return d;
}

double dt_or_period(const py::object& dt, const vpf::Params<double>& p) {
  return dt.is_none() ? p.control_period : dt.cast<double>();
}

// neighbours=[(id, x, y, vx, vy, radius), ...] -> the states Method.ORCA reads (None: none)
std::vector<vpf::NeighbourState<double>> neighbour_states(const py::object& o) {
  std::vector<vpf::NeighbourState<double>> out;
  if (o.is_none()) {
    return out;
  }
  for (const py::handle& item : o) {
    const auto n = numbers(py::reinterpret_borrow<py::object>(item), 6,
                           "neighbour (id, x, y, vx, vy, radius)");
    if (!(n[0] >= -1 && n[0] <= 2147483647.0) || n[0] != std::floor(n[0])) {
      throw py::value_error("neighbour id must be a whole number in [-1, 2^31), got " +
                            std::to_string(n[0]));
    }
    vpf::NeighbourState<double> s;
    s.id = static_cast<std::int32_t>(n[0]);
    s.position = vpf::Vec2<double>(n[1], n[2]);
    s.velocity = vpf::Vec2<double>(n[3], n[4]);
    s.radius = n[5];
    out.push_back(s);
  }
  return out;
}

vpf::Neighbours<double> view_of(const std::vector<vpf::NeighbourState<double>>& v) {
  return {v.data(), static_cast<int>(v.size())};
}

}  // namespace

PYBIND11_MODULE(_vpf, m) {
  m.doc() = "vpf's compiled core (see the package vpf for the documented API)";

  // a bad scenario file or override: file:line:col: message (a ValueError)
  py::register_exception<vpf::sim::ScenarioError>(m, "ScenarioError", PyExc_ValueError);

  // ---- enums and parameters
  py::enum_<vpf::Method>(m, "Method", "Which law drives a goal-seeking robot")
      .value("VELOCITY_POTENTIAL", vpf::Method::kVelocityPotential)
      .value("APF", vpf::Method::kApf)
      .value("DWA", vpf::Method::kDwa)
      .value("VFH", vpf::Method::kVfh)
      .value("ORCA", vpf::Method::kOrca);
  py::enum_<vpf::ObstacleMode>(m, "ObstacleMode", "Which obstacle clusters contribute")
      .value("ALL_CLUSTERS", vpf::ObstacleMode::kAllClusters)
      .value("CLOSEST", vpf::ObstacleMode::kClosest);
  py::enum_<vpf::VortexSign>(m, "VortexSign", "Sense of a vortex around a new cluster")
      .value("GOAL", vpf::VortexSign::kGoal)
      .value("COUNTER_CLOCKWISE", vpf::VortexSign::kCounterClockwise)
      .value("CLOCKWISE", vpf::VortexSign::kClockwise)
      .value("TRAFFIC", vpf::VortexSign::kTraffic)
      .value("ISLAND", vpf::VortexSign::kIsland);
  py::enum_<vpf::OmegaMode>(m, "OmegaMode", "How omega is computed from the field")
      .value("RESULTANT", vpf::OmegaMode::kResultant)
      .value("PAPER_SUM", vpf::OmegaMode::kPaperSum);
  py::enum_<vpf::SpeedMode>(m, "SpeedMode", "How v is computed from the field")
      .value("PROJECTION", vpf::SpeedMode::kProjection)
      .value("MAGNITUDE", vpf::SpeedMode::kMagnitude);

  using P = vpf::Params<double>;
  py::class_<P>(m, "Params",
                "Every gain and threshold of the core (SI units, radians). Start from "
                "Params() (goal seeker defaults) or Params.follower(), edit, and validate().")
      .def(py::init([]() {
        return vpf::default_params<double>();
      }))
      .def_static(
          "follower",
          []() {
            return vpf::default_follower_params<double>();
          },
          "The follower defaults (v_max 0.5 m/s)")
      .def(
          "validate",
          [](const P& p) {
            return std::string(vpf::to_string(vpf::validate(p)));
          },
          "'ok', or the name of the status a controller would stop with (invalid_params)")
      .def("copy",
           [](const P& p) {
             return P(p);
           })
      .def_readwrite("method", &P::method, "goal-seeking law")
      .def_readwrite("radius", &P::radius, "body radius r [m], > 0")
      .def_readwrite("v_max", &P::v_max, "forward speed limit [m/s], > 0")
      .def_readwrite("v_min", &P::v_min, "lowest forward speed [m/s], 0 = no reversing, <= v_max")
      .def_readwrite("omega_max", &P::omega_max, "turn-rate limit [rad/s], > 0")
      .def_readwrite("control_period", &P::control_period,
                     "T_c [s], > 0; the rate step() is called at")
      .def_readwrite("k_a", &P::k_a, "attraction gain (eq. 21 forces 1)")
      .def_readwrite("rho_gr", &P::rho_gr, "goal slow-down length scale rho_GR [m], > 0")
      .def_readwrite("eps_goal", &P::eps_goal, "goal tolerance eps_G [m], > 0")
      .def_readwrite("gnron", &P::gnron, "attenuate obstacle terms near the goal (§2.5)")
      .def_readwrite("rho_or", &P::rho_or, "safety window on clearance rho_OR [m], > 0")
      .def_readwrite("k_n", &P::k_n, "normal (source) gain [m^2/s], >= 0")
      .def_readwrite("k_t", &P::k_t, "tangential (vortex) gain [m^2/s], >= 0")
      .def_readwrite("rho_floor", &P::rho_floor, "floor on rho in 1/rho [m], > 0")
      .def_readwrite("d_link", &P::d_link, "hit points closer than this join one cluster [m], > 0")
      .def_readwrite("d_assoc", &P::d_assoc, "association radius across ticks [m], >= 0")
      .def_readwrite("tau_tie", &P::tau_tie, "|tangent . goal| below this is a tie, in [0, 1)")
      .def_readwrite("gap_close", &P::gap_close,
                     "merge clusters across see-through sub-robot gaps (§2.2 2b)")
      .def_readwrite("obstacle_mode", &P::obstacle_mode, "cluster combination")
      .def_readwrite(
          "vortex_sign", &P::vortex_sign,
          "the vortex's sense around a new cluster: a fixed one is a traffic rule for crowds")
      .def_readwrite("release_factor", &P::release_factor,
                     "engagement drops beyond release_factor*rho_OR ...")
      .def_readwrite("release_time", &P::release_time, "... for this long [s]")
      .def_readwrite("omega_mode", &P::omega_mode, "omega law")
      .def_readwrite("speed_mode", &P::speed_mode, "v law")
      .def_readwrite("k_h", &P::k_h, "heading gain (the paper's k_a of eq. 23)")
      .def_readwrite("tau_h", &P::tau_h, "heading time constant [s], > 0")
      .def_readwrite("k_o", &P::k_o, "obstacle heading gain of paper_sum")
      .def_readwrite("c_stop", &P::c_stop, "front clearance below which v = 0 [m], >= 0")
      .def_readwrite("c_slow", &P::c_slow, "slow-down band above c_stop [m], >= 0 (0 = off)")
      .def_readwrite("safety_sector", &P::safety_sector,
                     "half-angle of the front sector [rad], (0, pi]")
      .def_readwrite("slide_clearance", &P::slide_clearance,
                     "a return closer than this: the VP velocity loses its part into it, up to "
                     "two such returns (slide along contact; in an escape robot returns only) [m], "
                     ">= 0 (0 = off)")
      .def_readwrite("safety_arc", &P::safety_arc,
                     "the swept corridor also follows the arc of the command's turn")
      .def_readwrite("a_brake", &P::a_brake,
                     "deceleration the drive is sure to give [m/s^2], >= 0 (0 = stops at once)")
      .def_readwrite("command_latency", &P::command_latency,
                     "from the scan to the wheels taking a command [s], >= 0")
      .def_readwrite("rho_rr", &P::rho_rr, "inter-robot window on clearance [m], > 0")
      .def_readwrite("k_nr", &P::k_nr, "inter-robot normal gain [m^2/s], >= 0")
      .def_readwrite("k_tr", &P::k_tr, "inter-robot \"keep right\" tangential gain [m^2/s], >= 0")
      .def_readwrite("stationary_time", &P::stationary_time,
                     "goal-seeking robots: a robot return whose implied centre moved less than "
                     "est_v_threshold * this over this long is treated as static geometry [s], >= "
                     "0 (0 = off: all robots keep right)")
      .def_readwrite("escape", &P::escape, "enable the circulation mode")
      .def_readwrite("trap_window", &P::trap_window, "T_p [s], > control_period")
      .def_readwrite("trap_progress", &P::trap_progress, "kappa in (0, 1)")
      .def_readwrite("leave_margin", &P::leave_margin, "delta [m], >= 0")
      .def_readwrite("c_ref", &P::c_ref,
                     "boundary-following clearance [m], > 0 (0.4 in method.md: in clutter it keeps "
                     "the robot off the gaps that lead out of a pocket)")
      .def_readwrite("k_c", &P::k_c, "boundary-following gain, >= 0")
      .def_readwrite("circulation_timeout", &P::circulation_timeout, "T_circ [s], > 0")
      .def_readwrite("loop_radius", &P::loop_radius,
                     "back on the episode's own path within this: a loop, the episode ends and the "
                     "next takes the other hand [m]; >= 0 (0 = off)")
      .def_readwrite(
          "traffic_clearance", &P::traffic_clearance,
          "a robot ahead (|alpha| < 90 deg) closer than this is traffic: the tick does not count "
          "toward trap detection [m], >= 0 (0 = off, the method's §2.7 as written)")
      .def_readwrite("traffic_patience", &P::traffic_patience,
                     "a robot standing within traffic_clearance ahead (one seen as static "
                     "geometry, stationary_time) is traffic too, for this long; then waiting for "
                     "it counts toward trap detection (it may be parked for good) [s], >= 0 (0 = "
                     "never traffic). stationary_time + this + trap_window (18 s) is how long the "
                     "escape can take to start: keep it under the simulator's stuck_time (20 s)")
      .def_readwrite("traffic_exit_time", &P::traffic_exit_time,
                     "an escape episode that traffic (traffic_clearance, traffic_patience) holds "
                     "this long without a break ends, not failed: a crowd holds the robot, not a "
                     "trap [s], >= 0 (0 = off)")
      .def_readwrite(
          "stall_time", &P::stall_time,
          "circulating without moving c_ref for this long: stalled (a gap it cannot pass); the "
          "episode takes the other hand, the second time it ends [s]; >= 0 (0 = off)")
      .def_readwrite("apf_d_star", &P::apf_d_star, "conic/quadratic switch distance [m], > 0")
      .def_readwrite("apf_rho0", &P::apf_rho0, "repulsion range [m], > 0")
      .def_readwrite("apf_eta", &P::apf_eta, "repulsion gain [m^3/s], >= 0")
      .def_readwrite("turn_accel", &P::turn_accel,
                     "angular acceleration the drive gives [rad/s^2], >= 0 (0 = at once)")
      .def_readwrite("dwa_horizon", &P::dwa_horizon,
                     "DWA: arcs are followed, and must be free, this long [s], > 0")
      .def_readwrite("dwa_w_heading", &P::dwa_w_heading, "DWA: weight of the goal heading, >= 0")
      .def_readwrite("dwa_w_clearance", &P::dwa_w_clearance,
                     "DWA: weight of the free arc length, >= 0")
      .def_readwrite("dwa_w_speed", &P::dwa_w_speed, "DWA: weight of the speed, >= 0")
      .def_readwrite("dwa_clearance_cap", &P::dwa_clearance_cap,
                     "DWA: free arc length that scores full clearance [m], > 0")
      .def_readwrite("vfh_window", &P::vfh_window, "VFH+: returns closer than this count [m], > 0")
      .def_readwrite("vfh_tau_low", &P::vfh_tau_low, "VFH+: density that frees a sector, >= 0")
      .def_readwrite("vfh_tau_high", &P::vfh_tau_high,
                     "VFH+: density that blocks a sector, >= vfh_tau_low")
      .def_readwrite("vfh_h_m", &P::vfh_h_m, "VFH+: density that stops the robot, > 0")
      .def_readwrite("vfh_mu_goal", &P::vfh_mu_goal, "VFH+: cost weight of the goal angle, >= 0")
      .def_readwrite("vfh_mu_heading", &P::vfh_mu_heading,
                     "VFH+: cost weight of the heading angle, >= 0")
      .def_readwrite("vfh_mu_previous", &P::vfh_mu_previous,
                     "VFH+: cost weight of the angle to the last direction, >= 0")
      .def_readwrite("orca_horizon", &P::orca_horizon,
                     "ORCA: neighbours' velocity obstacles are truncated here [s], > 0")
      .def_readwrite("orca_horizon_static", &P::orca_horizon_static,
                     "ORCA: the scan's point obstacles' are truncated here [s], > 0")
      .def_readwrite("orca_margin", &P::orca_margin,
                     "ORCA: added to each radius, the drive's tracking error [m], >= 0")
      .def_readwrite("offset_d", &P::offset_d, "controlled point ahead of the axle d [m], > 0")
      .def_readwrite("a1", &P::a1, "separation gain [1/s], > 0")
      .def_readwrite("a2", &P::a2, "bearing gain [1/s], > 0")
      .def_readwrite("est_alpha", &P::est_alpha, "leader velocity filter weight in (0, 1]")
      .def_readwrite("est_v_threshold", &P::est_v_threshold,
                     "below this the rb estimator holds the heading [m/s]")
      .def_readwrite("slot_seek_time", &P::slot_seek_time,
                     "leader still this long: seek the slot with the VP goal controller and escape "
                     "[s]; 0 = never (paper-faithful)")
      .def_readwrite("slot_seek_near", &P::slot_seek_near,
                     "within this of the slot the l-psi law takes over [m], > 0")
      .def_readwrite("est_window", &P::est_window,
                     "leader velocity: least-squares fit over this window [s], > 0")
      .def_readwrite("dead_reckon_time", &P::dead_reckon_time,
                     "dead-reckon an occluded leader this long, then hold [s]")
      .def_readwrite("agv_lookahead", &P::agv_lookahead,
                     "pure-pursuit look-ahead along the route [m], > 0")
      .def_readwrite("agv_safety_distance", &P::agv_safety_distance,
                     "stop while a return is closer than this ahead [m], > 0")
      .def_readwrite("agv_safety_sector", &P::agv_safety_sector,
                     "half-angle of \"ahead\" [rad], (0, pi]");

  // ---- scenarios
  py::class_<PyScenario>(m, "Scenario", "A loaded scenario (vpf.load_scenario)")
      .def_property_readonly("name",
                             [](const PyScenario& s) {
                               return vpf::sim::scenario_name(*s.scenario);
                             })
      .def_property_readonly("source",
                             [](const PyScenario& s) {
                               return s.source;
                             })
      .def_property_readonly("overrides",
                             [](const PyScenario& s) {
                               return s.overrides;
                             })
      .def_property_readonly("controller",
                             [](const PyScenario& s) {
                               return s.controller;
                             })
      .def_property_readonly(
          "canonical_text",
          [](const PyScenario& s) {
            return vpf::sim::canonical_text(*s.scenario);
          },
          "str: the scenario as canonical TOML after overrides (manifest.json's)")
      .def_property_readonly("control_period",
                             [](const PyScenario& s) {
                               return s.scenario->control_period;
                             })
      .def_property_readonly(
          "default_seeds",
          [](const PyScenario& s) {
            return vpf::sim::default_seeds(*s.scenario);
          },
          "Tuple[int, int]: the scenario's own seed range [first, last)")
      .def_property_readonly(
          "robots",
          [](const PyScenario& s) {
            py::list out;
            for (const auto& r : s.scenario->robots) {
              py::dict d;
              d["name"] = r.name;
              d["role"] = vpf::sim::to_string(r.role);
              d["controller"] = r.controller;
              d["labels"] = labels_name(r.sensor.labels);
              d["goal"] =
                  r.has_goal ? py::object(py::make_tuple(r.goal.x(), r.goal.y())) : py::none();
              d["leader"] = r.leader.empty() ? py::none() : py::object(py::str(r.leader));
              d["params"] = r.params;
              out.append(d);
            }
            return out;
          },
          "List[dict]: one dict per robot in scenario order (name, role, controller, labels, "
          "goal, leader, params)")
      .def("__repr__", [](const PyScenario& s) {
        return "<vpf.Scenario " + vpf::sim::scenario_name(*s.scenario) + " (" +
               std::to_string(s.scenario->robots.size()) + " robots)>";
      });

  m.def("_load_scenario", &load, py::arg("name_or_path"), py::arg("overrides"),
        py::arg("controller"));
  m.def("controller_names", &vpf::sim::controller_names, "Names run(controller=...) accepts");
  m.def(
      "list_scenarios",
      []() {
        std::vector<std::pair<std::string, std::string>> out;
        for (const auto& s : vpf::sim::list_scenarios()) {
          out.emplace_back(s.name, s.description);
        }
        return out;
      },
      "The built-in scenarios as (name, description)");

  m.def("_read_text", &vpf::sim::read_maybe_compressed, py::arg("path"),
        "The file's text, decompressed when it is a zstd frame (trajectories/*.csv.zst)");

  m.attr("SUMMARY_CSV_HEADER") = std::string(vpf::sim::csv::kSummaryCsvHeader);
  m.attr("ROBOTS_CSV_HEADER") = std::string(vpf::sim::kRobotsCsvHeader);
  m.attr("TRAJECTORY_CSV_HEADER") = std::string(vpf::sim::kTrajectoryCsvHeader);
  m.attr("MAX_RAYS") = kMaxRays;

  py::class_<SeedRows>(m, "_SeedRows")
      .def_readonly("seed", &SeedRows::seed)
      .def_readonly("summary", &SeedRows::summary)
      .def_readonly("robots", &SeedRows::robots)
      .def_readonly("trajectory", &SeedRows::trajectory);
  m.def("_run_seeds", &run_seeds, py::arg("scenario"), py::arg("seeds"), py::arg("jobs"),
        py::arg("trajectories"), py::arg("threads") = 1);

  // ---- step API
  py::class_<PyObservation>(m, "Observation",
                            "What one robot's controller gets this tick: its pose as its "
                            "localisation gives it, its scan labelled as the scenario's "
                            "sensor.labels says, its goal, and (followers) the leader measurement")
      .def_property_readonly("robot",
                             [](const PyObservation& p) {
                               return p.o.robot;
                             })
      .def_property_readonly("name",
                             [](const PyObservation& p) {
                               return p.name;
                             })
      .def_property_readonly("role",
                             [](const PyObservation& p) {
                               return p.role;
                             })
      .def_property_readonly(
          "done",
          [](const PyObservation& p) {
            return p.o.done;
          },
          "bool: done robots are not sensed (their scan is empty)")
      .def_property_readonly(
          "pose",
          [](const PyObservation& p) {
            return py::make_tuple(p.o.pose.x, p.o.pose.y, p.o.pose.theta);
          },
          "Tuple[float, float, float]: (x, y, theta) as localisation gives it [m, m, rad]")
      .def_property_readonly(
          "goal",
          [](const PyObservation& p) -> py::object {
            return p.has_goal ? py::object(py::make_tuple(p.goal.x(), p.goal.y())) : py::none();
          },
          "Optional[Tuple[float, float]]: (x, y) [m], None without a goal")
      .def_property_readonly(
          "ranges",
          [](const PyObservation& p) {
            return p.o.done ? py::array_t<double>(0) : to_numpy(p.o.scan.range, p.o.scan.count);
          },
          "numpy.ndarray: ranges [m] (REP-117, inf no return, nan invalid)")
      .def_property_readonly(
          "angles",
          [](const PyObservation& p) {
            return p.o.done ? py::array_t<double>(0) : to_numpy(p.o.scan.angle, p.o.scan.count);
          },
          "numpy.ndarray: ray angles in the robot frame, sorted [rad]")
      .def_property_readonly(
          "hit",
          [](const PyObservation& p) {
            return p.o.done ? py::array_t<std::int8_t>(0) : hits_numpy(p.o.scan);
          },
          "numpy.ndarray: class of each return as labelled (int8, 0 none, 1 static, 2 robot)")
      .def_property_readonly(
          "robot_id",
          [](const PyObservation& p) {
            return p.o.done ? py::array_t<std::int32_t>(0)
                            : to_numpy(p.o.scan.robot_id, p.o.scan.count);
          },
          "numpy.ndarray: the robot hit where hit == 2, else -1 (int32)")
      .def_property_readonly("range_max",
                             [](const PyObservation& p) {
                               return p.o.scan.range_max;
                             })
      .def_property_readonly("full_circle",
                             [](const PyObservation& p) {
                               return p.o.scan.full_circle;
                             })
      .def_property_readonly(
          "labels",
          [](const PyObservation& p) {
            return p.labels;
          },
          "str: the scenario's sensor.labels (oracle, none or neighbours)")
      .def_property_readonly(
          "leader",
          [](const PyObservation& p) {
            return leader_dict(p.o.leader, p.o.target);
          },
          "Optional[dict]: followers, dict(visible, range, bearing, has_heading, "
          "relative_heading, robot_id) of the robot followed this tick; None for other robots")
      .def("__repr__", [](const PyObservation& p) {
        return "<vpf.Observation robot " + std::to_string(p.o.robot) + " " + p.name +
               (p.o.done ? " done" : "") + ">";
      });

  py::class_<PySimulation>(m, "_Simulation")
      .def(py::init<const PyScenario&, std::uint64_t, bool, int>(), py::arg("scenario"),
           py::arg("seed"), py::arg("record_trajectory") = true, py::arg("threads") = 1)
      .def("observe", &PySimulation::observe)
      .def("step", &PySimulation::step, py::arg("commands") = py::none())
      .def_property_readonly("done", &PySimulation::done)
      .def_property_readonly("time", &PySimulation::time)
      .def_property_readonly("seed", &PySimulation::seed)
      .def_property_readonly("robots", &PySimulation::robots)
      .def_property_readonly("outcomes", &PySimulation::outcomes)
      .def("_rows", &PySimulation::result)
      .def("params", &PySimulation::params, py::arg("robot"));

  // ---- controllers
  py::class_<GoalCtl>(m, "GoalController",
                      "The firmware goal seeker (vpf/goal_controller.hpp) on given scans")
      .def(py::init<const P&>(), py::arg("params") = vpf::default_params<double>())
      .def("reset", &GoalCtl::reset, "Forget every episode and the latched delivery")
      .def_property("params", &GoalCtl::params, &GoalCtl::set_params)
      .def_property_readonly(
          "info",
          [](const GoalCtl& c) {
            return info_dict(c.info());
          },
          "dict: what the last step did (mode, clearances, clusters, ...)")
      .def(
          "step",
          [](GoalCtl& c, const py::object& pose, const py::object& goal, const py::object& ranges,
             const py::object& angles, const py::object& hit, const py::object& robot_id,
             double range_max, bool full_circle, const py::object& dt,
             const py::object& neighbours) {
            const auto p = pose_of(pose);
            const auto g = numbers(goal, 2, "goal (x, y)");
            const Scan s = make_scan(ranges, angles, hit, robot_id, range_max, full_circle);
            const auto near = neighbour_states(neighbours);
            vpf::Command<double> out;
            const vpf::Status st = c.step(p, vpf::Vec2<double>(g[0], g[1]), s, view_of(near),
                                          dt_or_period(dt, c.params()), out);
            return py::make_tuple(out.v, out.omega, vpf::to_string(st));
          },
          py::arg("pose"), py::arg("goal"), py::arg("ranges"), py::arg("angles"),
          py::arg("hit") = py::none(), py::arg("robot_id") = py::none(), py::arg("range_max") = 5.0,
          py::arg("full_circle") = true, py::arg("dt") = py::none(),
          py::arg("neighbours") = py::none(),
          "One control step: returns (v, omega, status). hit defaults to static for finite "
          "ranges within range_max, none otherwise; dt defaults to params.control_period; "
          "neighbours: [(id, x, y, vx, vy, radius), ...] in the frame of pose (Method.ORCA "
          "reads them).");

  py::class_<FollowCtl>(m, "FollowerController",
                        "The firmware follower (vpf/follower_controller.hpp) on given scans")
      .def(py::init<const P&>(), py::arg("params") = vpf::default_follower_params<double>())
      .def("reset", &FollowCtl::reset)
      .def_property("params", &FollowCtl::params, &FollowCtl::set_params)
      .def_property_readonly("info",
                             [](const FollowCtl& c) {
                               return info_dict(c.info());
                             })
      .def(
          "step",
          [](FollowCtl& c, const py::object& pose, const py::object& leader, const py::object& slot,
             const py::object& ranges, const py::object& angles, const py::object& hit,
             const py::object& robot_id, double range_max, bool full_circle, const py::object& dt,
             const py::object& neighbours) {
            const auto p = pose_of(pose);
            const auto z = leader_of(leader);
            const auto sl = numbers(slot, 2, "slot (range, bearing)");
            vpf::FormationSlot<double> fs;
            fs.range = sl[0];
            fs.bearing = sl[1];
            const Scan s = make_scan(ranges, angles, hit, robot_id, range_max, full_circle);
            vpf::Command<double> out;
            const auto near = neighbour_states(neighbours);
            const vpf::Status st =
                c.step(p, z, fs, s, view_of(near), dt_or_period(dt, c.params()), out);
            return py::make_tuple(out.v, out.omega, vpf::to_string(st));
          },
          py::arg("pose"), py::arg("leader"), py::arg("slot"), py::arg("ranges"), py::arg("angles"),
          py::arg("hit") = py::none(), py::arg("robot_id") = py::none(), py::arg("range_max") = 5.0,
          py::arg("full_circle") = true, py::arg("dt") = py::none(),
          py::arg("neighbours") = py::none(),
          "One control step: returns (v, omega, status). leader: dict(visible, range, bearing"
          "[, relative_heading, robot_id]) or None (not seen); slot: (l_d, psi_d).");
}
