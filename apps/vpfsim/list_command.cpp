// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
/// @file
/// `vpfsim list` and `vpfsim show NAME`: the built-in scenarios.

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
#include <vpf/sim/suggest.hpp>

#include "commands.hpp"

#include <unistd.h>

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

int show_command(const std::string& name) {
  const auto list = vpf::sim::list_scenarios();
  std::vector<std::string> names;
  for (const auto& s : list) {
    if (s.name != name) {
      names.push_back(s.name);
      continue;
    }
    const auto text = vpfsim::read_file(s.path);
    if (!text) {
      throw vpfsim::IoError("show: cannot read " + s.path);
    }
    std::cout.write(text->data(), static_cast<std::streamsize>(text->size()));
    std::cout.flush();
    if (!std::cout) {
      throw vpfsim::IoError("show: cannot write the scenario to stdout");
    }
    if (::isatty(STDOUT_FILENO) == 0) {
      std::cerr << "vpfsim: note: " << s.path << "; save it as " << name
                << ".toml to keep its name (and its hash: a scenario's name is its file name)\n";
    }
    return kExitOk;
  }
  throw vpfsim::UsageError("show: no built-in scenario '" + name + "' (see vpfsim list)" +
                           vpf::sim::did_you_mean(name, names));
}

}  // namespace vpfsim::cli
