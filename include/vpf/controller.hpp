// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// Goal-seeking controller (velocity potential, method.md §2-§3, or the APF baseline, §6.1)
/// and the leader-follower controller (§4). Both turn a range scan and a pose into (v, omega).
///
/// Firmware contract: no heap, no exceptions, no I/O; all state is inline and explicit
/// (reset() forgets it); every input, however bad, yields a finite command with
/// |v| <= v_max and |omega| <= omega_max, or a stop with a Status saying why.
///
/// This header gathers the controllers; each part can be read alone:
/// - step_info.hpp: Mode and StepInfo, what a step did;
/// - goal_controller.hpp: GoalController (VP goal law §2, APF baseline §6.1);
/// - leader_estimator.hpp: LeaderObservation, LeaderEstimate, LeaderEstimator (§4.3);
/// - follower_controller.hpp: FormationSlot, FollowerController (§4);
/// - detail/heading.hpp: the heading laws (§2.6); detail/escape.hpp: trap escape (§2.7);
///   detail/safety.hpp: the safety layer (§2.6); detail/apf.hpp: the APF law (§6.1);
///   detail/obstacles.hpp: obstacle clusters and vortices (§2.2-§2.4); detail/robots.hpp: the
///   robot term (§3); detail/rays.hpp: reading a scan.

#include <vpf/follower_controller.hpp>
#include <vpf/goal_controller.hpp>
#include <vpf/leader_estimator.hpp>
#include <vpf/step_info.hpp>
