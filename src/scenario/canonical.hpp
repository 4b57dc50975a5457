// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// The canonical text of a scenario (private to src/scenario/).

#include <string>

#include <vpf/sim/scenario.hpp>

namespace vpf::sim::loader {

/// The canonical rendering: every resolved value, SI units, angles in radians (format 1).
std::string render(const Scenario& sc);

}  // namespace vpf::sim::loader
