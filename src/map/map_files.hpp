// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// Reading floor plans (issue #22; private to src/): PGM (P2/P5) and PNG images (libpng), the
/// flat key: value YAML of ROS map_server, and SHA-256 of file bytes. Every failure throws
/// MapError with the file (and line and key where there is one) in its message; the scenario
/// loader puts the scenario's key in front.

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace vpf::sim::map {

/// A problem with a map file; what() names the file (and line and key where there is one).
class MapError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Largest image side and cell count accepted (a 20,000 x 20,000 map at 0.05 m is 1 km^2).
inline constexpr int kMaxSide = 20000;
inline constexpr std::uint64_t kMaxCells = 100'000'000;

/// Smallest resolution [m per cell]: traced vertices must lie more than Box2D's linear slop
/// (5 mm) apart.
inline constexpr double kMinResolution = 0.006;

/// A grey image, top row first (as stored), 8 bits per pixel (0 black .. 255 white; RGB is
/// averaged as map_server does, 16-bit samples are scaled to 8 bits).
struct GrayImage {
  int width = 0, height = 0;
  std::vector<std::uint8_t> pixels;  ///< width * height, row 0 is the top
  std::vector<std::uint8_t> alpha;   ///< empty, or width * height (PNG with alpha)
};

/// The whole file, at most `max_bytes` (MapError naming `file` otherwise or when unreadable).
std::string read_bytes(const std::string& file, std::uint64_t max_bytes);

/// Hex SHA-256 of `bytes`.
std::string sha256_hex(const std::string& bytes);

/// Decodes a PGM (P2 or P5, maxval 1..65535) or PNG; `file` is for messages only.
GrayImage decode_image(const std::string& bytes, const std::string& file);

/// The keys of a map_server YAML file.
struct MapYaml {
  std::string image;
  std::optional<double> resolution;
  std::optional<std::vector<double>> origin;  ///< [x, y, yaw]
  int negate = 0;
  double occupied_thresh = 0.65;
  double free_thresh = 0.196;
  std::string mode = "trinary";
  bool has_image = false, has_occupied = false, has_free = false;
};

/// Parses the flat YAML of map_server (`key: value` lines, `#` comments, flow sequences);
/// unknown or repeated keys, and values of the wrong type, are errors "file:line: key: ...".
MapYaml parse_map_yaml(const std::string& text, const std::string& file);

}  // namespace vpf::sim::map
