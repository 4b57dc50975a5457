// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// Umbrella header of the vpf core.

#include <vpf/agv.hpp>
#include <vpf/config.hpp>
#include <vpf/controller.hpp>
#include <vpf/follower_controller.hpp>
#include <vpf/formation.hpp>
#include <vpf/goal_controller.hpp>
#include <vpf/kinematics.hpp>
#include <vpf/leader_estimator.hpp>
#include <vpf/neighbours.hpp>
#include <vpf/params.hpp>
#include <vpf/scan.hpp>
#include <vpf/status.hpp>
#include <vpf/step_info.hpp>
#include <vpf/types.hpp>
#include <vpf/workspace.hpp>
