// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
/// @file
/// Scenario lookup: the search path (VPF_SCENARIO_PATH, the install tree, the source tree),
/// names and paths, reading a file, and list_scenarios().

#include "scenario/lookup.hpp"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include <vpf/params.hpp>
#include <vpf/sim/run.hpp>
#include <vpf/sim/scenario.hpp>
#include <vpf/sim/suggest.hpp>

#include "scenario/parse.hpp"

namespace vpf::sim {
namespace loader {
namespace {

// ---- lookup ----

std::vector<fs::path> scenario_dirs() {
  std::vector<fs::path> dirs;
  if (const char* env = std::getenv("VPF_SCENARIO_PATH")) {
    std::string s(env);
    std::size_t b = 0;
    while (b <= s.size()) {
      std::size_t e = s.find(':', b);
      if (e == std::string::npos) {
        e = s.size();
      }
      if (e > b) {
        dirs.emplace_back(s.substr(b, e - b));
      }
      b = e + 1;
    }
  }
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    dirs.push_back(exe.parent_path().parent_path() / "share" / "vpf" / "scenarios");
  }
#ifdef VPF_SCENARIO_DIR
  dirs.emplace_back(VPF_SCENARIO_DIR);
#endif
  return dirs;
}

bool valid_scenario_name(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_' || c == '-';
  });
}

/// The names of the scenarios in the search path (file stems; nothing is parsed).
std::vector<std::string> scenario_names() {
  std::vector<std::string> names;
  for (const fs::path& d : scenario_dirs()) {
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator(d, ec)) {
      const std::string stem = entry.path().stem().string();
      if (entry.path().extension() == ".toml" && valid_scenario_name(stem)) {
        names.push_back(stem);
      }
    }
  }
  std::sort(names.begin(), names.end());
  names.erase(std::unique(names.begin(), names.end()), names.end());
  return names;
}

}  // namespace

fs::path resolve(const std::string& name_or_path) {
  if (!valid_scenario_name(name_or_path)) {
    return fs::path(name_or_path);
  }
  std::string searched;
  for (const fs::path& d : scenario_dirs()) {
    const fs::path p = d / (name_or_path + ".toml");
    std::error_code ec;
    if (fs::is_regular_file(p, ec)) {
      return p;
    }
    searched += (searched.empty() ? "" : ", ") + d.string();
  }
  throw ScenarioError(name_or_path + ": no scenario of that name (searched " + searched +
                      "; see vpfsim list)" + did_you_mean(name_or_path, scenario_names()));
}

std::string read_file(const fs::path& p) {
  const std::string file = p.string();
  std::error_code ec;
  if (!fs::is_regular_file(p, ec)) {
    throw ScenarioError(file + ": cannot open scenario file (no such regular file)");
  }
  const auto size = fs::file_size(p, ec);
  if (ec || size > kMaxFileBytes) {
    throw ScenarioError(file + ":1:1: file too large (" + std::to_string(size) +
                        " bytes; at most 64 MiB)");
  }
  std::ifstream in(p, std::ios::binary);
  if (!in) {
    throw ScenarioError(file + ": cannot open scenario file");
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace loader

// the loader's pieces (src/scenario/*.hpp), used throughout this file
using namespace loader;  // NOLINT(google-build-using-namespace)

std::vector<ScenarioInfo> list_scenarios() {
  std::map<std::string, ScenarioInfo> found;
  for (const fs::path& d : scenario_dirs()) {
    std::error_code ec;
    if (!fs::is_directory(d, ec)) {
      continue;
    }
    std::vector<fs::path> files;
    for (const auto& entry : fs::directory_iterator(d, ec)) {
      if (entry.path().extension() == ".toml") {
        files.push_back(entry.path());
      }
    }
    for (const fs::path& f : files) {
      const std::string name = f.stem().string();
      if (found.count(name) != 0 || !valid_scenario_name(name)) {
        continue;  // an earlier directory wins
      }
      ScenarioInfo info{name, "", f.string()};
      try {
        const std::string text = read_file(f);
        screen_bytes(info.path, text);
        const toml::table t = parse_text(text, info.path);
        const toml::node* desc = t.get("description");
        info.description =
            desc != nullptr && desc->is_string() ? desc->as_string()->get() : "(no description)";
      } catch (const std::exception& e) {
        info.description = std::string("(invalid: ") + e.what() + ")";
      }
      found.emplace(name, std::move(info));
    }
  }
  std::vector<ScenarioInfo> out;
  for (auto& [name, info] : found) {
    out.push_back(std::move(info));
  }
  return out;
}

}  // namespace vpf::sim
