// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#include "deps.hpp"

#include <string>

#include <Eigen/Core>
#include <box2d/b2_common.h>
#include <fcl/config.h>

#include <CLI/Version.hpp>
#include <toml++/impl/version.h>

namespace vpfsim {

namespace {

std::string num3(int a, int b, int c) {
  return std::to_string(a) + "." + std::to_string(b) + "." + std::to_string(c);
}

}  // namespace

Json dependency_versions() {
  Json d = Json::object();
  // b2_version is the linked library's own (Box2D has no version macro)
  d["box2d"] = Json(num3(b2_version.major, b2_version.minor, b2_version.revision));
  d["fcl"] = Json(FCL_VERSION);
  d["tomlplusplus"] = Json(num3(TOML_LIB_MAJOR, TOML_LIB_MINOR, TOML_LIB_PATCH));
  d["eigen"] = Json(num3(EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION, EIGEN_MINOR_VERSION));
  d["cli11"] = Json(CLI11_VERSION);
#if defined(__clang__)
  d["compiler"] = Json(std::string("clang ") + __clang_version__);
#elif defined(__GNUC__)
  d["compiler"] = Json(num3(__GNUC__, __GNUC_MINOR__, __GNUC_PATCHLEVEL__).insert(0, "gcc "));
#endif
  return d;
}

std::string dependency_line() {
  const Json d = dependency_versions();
  std::string out;
  for (const auto& [name, version] : d.items()) {
    out += (out.empty() ? "" : ", ") + name + " " + json_text(version);
  }
  return out;
}

}  // namespace vpfsim
