// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// A tap on one robot's controller (issue #24, firmware in the loop): it sees what the
/// controller is given and returns each tick, and may supply the command itself (the robot's
/// own controller is then not stepped). vpfsim records a robot's controller with it
/// (--record-controller) and drives a robot from the Cortex-M4F image under QEMU (--firmware).
/// Set RunOptions::controller_tap and controller_tap_robot; one tap per seed.

#include <vpf/follower_controller.hpp>
#include <vpf/leader_estimator.hpp>
#include <vpf/params.hpp>
#include <vpf/scan.hpp>
#include <vpf/sim/scenario.hpp>
#include <vpf/step_info.hpp>
#include <vpf/types.hpp>

namespace vpf::sim {

/// What the robot's controller is given in one tick, exactly as it is given it (double).
struct ControllerInput {
  long long tick = 0;
  double time_s = 0;
  double dt_s = 0;        ///< the control period passed to step()
  bool follower = false;  ///< FollowerController::step (else GoalController::step)
  const vpf::Params<double>* params = nullptr;           ///< the controller's parameters
  vpf::Pose2<double> pose{};                             ///< localised pose
  vpf::Vec2<double> goal{0, 0};                          ///< goal seekers: the goal
  vpf::LeaderObservation<double> leader{};               ///< followers: the measurement
  vpf::FormationSlot<double> slot{};                     ///< followers: the slot held this tick
  const vpf::RayScan<double, kMaxRays>* scan = nullptr;  ///< labelled scan (robot frame)
};

/// What came out of step() (or what the tap supplied).
struct ControllerOutput {
  vpf::Command<double> cmd{};
  vpf::Status status = vpf::Status::kOk;
  vpf::Mode mode = vpf::Mode::kStopped;
  bool circulation_failed = false;
  int circulation_episodes = 0;
};

class ControllerTap {
 public:
  virtual ~ControllerTap() = default;

  /// True if this tap supplies the commands (replace()); only for a goal seeker's controller
  /// ("vpf" family; not followers, not "agv"): run_seed throws std::invalid_argument otherwise.
  virtual bool replaces() const { return false; }

  /// Before the controller, when replaces(): the command and what step() would report.
  virtual void replace(const ControllerInput& in, ControllerOutput& out) {
    (void)in;
    (void)out;
  }

  /// After the controller (or replace()), every tick the robot is controlled.
  virtual void record(const ControllerInput& in, const ControllerOutput& out) {
    (void)in;
    (void)out;
  }
};

}  // namespace vpf::sim
