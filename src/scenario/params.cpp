// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
/// @file
/// The controller-parameter readers of params.hpp.

#include "scenario/params.hpp"

#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include <vpf/params.hpp>
#include <vpf/sim/run.hpp>
#include <vpf/sim/scenario.hpp>

namespace vpf::sim::loader {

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
      {"slide_clearance", &P::slide_clearance, Range::kNonNegative},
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
      {"traffic_exit_time", &P::traffic_exit_time, Range::kNonNegative},
      {"apf_d_star", &P::apf_d_star, Range::kPositive},
      {"apf_rho0", &P::apf_rho0, Range::kPositive},
      {"apf_eta", &P::apf_eta, Range::kNonNegative},
      {"dwa_horizon", &P::dwa_horizon, Range::kPositive},
      {"dwa_w_heading", &P::dwa_w_heading, Range::kNonNegative},
      {"dwa_w_clearance", &P::dwa_w_clearance, Range::kNonNegative},
      {"dwa_w_speed", &P::dwa_w_speed, Range::kNonNegative},
      {"dwa_clearance_cap", &P::dwa_clearance_cap, Range::kPositive},
      {"vfh_window", &P::vfh_window, Range::kPositive},
      {"vfh_tau_low", &P::vfh_tau_low, Range::kNonNegative},
      {"vfh_tau_high", &P::vfh_tau_high, Range::kNonNegative},
      {"vfh_h_m", &P::vfh_h_m, Range::kPositive},
      {"vfh_mu_goal", &P::vfh_mu_goal, Range::kNonNegative},
      {"vfh_mu_heading", &P::vfh_mu_heading, Range::kNonNegative},
      {"vfh_mu_previous", &P::vfh_mu_previous, Range::kNonNegative},
      {"orca_horizon", &P::orca_horizon, Range::kPositive},
      {"orca_horizon_static", &P::orca_horizon_static, Range::kPositive},
      {"orca_margin", &P::orca_margin, Range::kNonNegative},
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
  if (auto it = tab.get("safety_arc")) {
    p.safety_arc = it->boolean();
  }
  for (const auto& [key, member] :
       {std::pair{"memory_cell", &vpf::Params<double>::memory_cell},
        std::pair{"memory_lookahead", &vpf::Params<double>::memory_lookahead}}) {
    if (auto it = tab.get(key)) {
      const double x = it->number();
      it->require(std::isfinite(x) && x > 0, "must be > 0, got " + fmt(x));
      p.*member = x;
    }
  }
  if (auto it = tab.get("obstacle_mode")) {
    p.obstacle_mode = it->choice({"all_clusters", "closest"}) == 0 ? vpf::ObstacleMode::kAllClusters
                                                                   : vpf::ObstacleMode::kClosest;
  }
  if (auto it = tab.get("vortex_sign")) {
    constexpr std::array<vpf::VortexSign, 5> kSigns{
        vpf::VortexSign::kGoal, vpf::VortexSign::kCounterClockwise, vpf::VortexSign::kClockwise,
        vpf::VortexSign::kTraffic, vpf::VortexSign::kIsland};
    p.vortex_sign = kSigns[it->choice({"goal", "ccw", "cw", "traffic", "island"})];
  }
  if (auto it = tab.get("omega_mode")) {
    p.omega_mode = it->choice({"resultant", "paper_sum"}) == 0 ? vpf::OmegaMode::kResultant
                                                               : vpf::OmegaMode::kPaperSum;
    origins.insert_or_assign("omega_mode", *it);
  }
  if (auto it = tab.get("speed_mode")) {
    p.speed_mode = it->choice({"projection", "magnitude"}) == 0 ? vpf::SpeedMode::kProjection
                                                                : vpf::SpeedMode::kMagnitude;
  }
  if (auto it = tab.get("name")) {
    if (name == nullptr) {
      it->fail(name_forbidden_why);
    }
    const std::vector<std::string> names = controller_names();
    *name = names[it->choice(names)];
  }
  std::string by_name = "is set by the controller name (name = ";
  for (const std::string& n : controller_names()) {
    by_name += (n == "vpf" ? "\"" : " | \"") + n + "\"";
  }
  by_name += "), not directly";
  tab.finish({{"method", by_name},
              {"escape", by_name},
              {"memory", by_name},
              {"control_period", "is run.control_period (one period for every robot)"},
              {"safety_sector", "angles are given in degrees: use safety_sector_deg"},
              {"agv_safety_sector", "angles are given in degrees: use agv_safety_sector_deg"}});
}

void apply_controller_name(const std::string& name, vpf::Params<double>& p,
                           const std::set<std::string>& given) {
  const auto unless_given = [&given](const char* key) {
    return given.count(key) == 0;
  };
  p.method = vpf::Method::kVelocityPotential;
  // the paper's laws and the baselines: every robot keeps right (§3). vpf-memory is vpf with a
  // map, and keeps the standing-robot rule: without it, 39 of hall seed 1000's 176 robots
  // ended stuck (134 delivered, 175 with it)
  if (name != "vpf" && name != "vpf-memory" && unless_given("stationary_time")) {
    p.stationary_time = 0;
  }
  if (name == "vpf") {
    p.escape = true;
  } else if (name == "vpf-memory") {  // the memory mode (§2.9) over the escape
    p.escape = true;
    p.memory = true;
  } else if (name == "vpf-reactive") {
    p.escape = false;
  } else if (name == "vpf-paper") {
    if (unless_given("omega_mode")) {
      p.omega_mode = vpf::OmegaMode::kPaperSum;
    }
    p.escape = false;
  } else if (name == "vpf-kt0") {
    if (unless_given("k_t")) {
      p.k_t = 0;
    }
    p.escape = false;
  } else if (name == "apf") {
    p.method = vpf::Method::kApf;
    p.escape = false;
  } else if (name == "dwa" || name == "amr") {  // amr: the DWA on the map's path (run/amr.hpp)
    p.method = vpf::Method::kDwa;
    p.escape = false;
  } else if (name == "vfh") {
    p.method = vpf::Method::kVfh;
    p.escape = false;
  } else if (name == "orca") {
    p.method = vpf::Method::kOrca;
    p.escape = false;
  }
  // "agv": the route follower (vpf/agv.hpp) reads only its own fields; nothing to switch
}

}  // namespace vpf::sim::loader
