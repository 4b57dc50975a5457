// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
/// @file
/// `vpfsim list`: the built-in scenarios.

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <vpf/sim/run.hpp>
#include <vpf/sim/scenario.hpp>

#include "commands.hpp"

namespace vpfsim::cli {

int list_command() {
  const auto list = vpf::sim::list_scenarios();
  if (list.empty()) {
    std::cerr << "vpfsim: no built-in scenarios found\n";
    return kExitOther;
  }
  std::size_t w = 0;
  for (const auto& s : list) {
    w = std::max(w, s.name.size());
  }
  for (const auto& s : list) {
    std::cout << s.name << std::string(w + 2 - s.name.size(), ' ') << s.description << "\n";
  }
  return kExitOk;
}

}  // namespace vpfsim::cli
