// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
// A synthetic plant floor as a map_server image (issue #22 benchmarks): n x n cells at 0.05 m,
// outer walls, partition walls every 10 m with 3 m doors, and round pillars (r = 0.4 m, traced
// as staircases: many segments) on a 3 m grid offset from the walls. Deterministic.
#include <cstdint>
#include <string>
#include <vector>

namespace vpf::bench {

inline constexpr double kMapRes = 0.05;

/// Grey pixels (0 occupied, 254 free), top row first.
inline std::vector<std::uint8_t> synthetic_plant(int n) {
  const auto un = static_cast<std::size_t>(n);
  std::vector<std::uint8_t> px(un * un, 254);
  const auto set = [&](int i, int row) {
    if (i >= 0 && row >= 0 && i < n && row < n) {
      px[static_cast<std::size_t>(row) * un + static_cast<std::size_t>(i)] = 0;
    }
  };
  for (int row = 0; row < n; ++row) {
    const int j = n - 1 - row;  // from the bottom
    for (int i = 0; i < n; ++i) {
      const bool outer = i < 4 || j < 4 || i >= n - 4 || j >= n - 4;
      // partitions at every 200 cells (10 m), 6 cells thick, with a 60-cell door per bay
      const bool partition_x = i % 200 < 6 && i > 6 && !((j % 200) >= 70 && (j % 200) < 130);
      const bool partition_y = j % 200 < 6 && j > 6 && !((i % 200) >= 70 && (i % 200) < 130);
      if (outer || partition_x || partition_y) {
        set(i, row);
      }
    }
  }
  // pillars: r = 8 cells on a 60-cell grid, centred between the partitions
  for (int cy = 30; cy < n; cy += 60) {
    for (int cx = 30; cx < n; cx += 60) {
      if (cx % 200 < 20 || cx % 200 > 180 || cy % 200 < 20 || cy % 200 > 180) {
        continue;
      }
      for (int dy = -8; dy <= 8; ++dy) {
        for (int dx = -8; dx <= 8; ++dx) {
          if (dx * dx + dy * dy <= 64) {
            set(cx + dx, n - 1 - (cy + dy));
          }
        }
      }
    }
  }
  return px;
}

/// The image as a binary PGM file.
inline std::string synthetic_plant_pgm(int n) {
  const std::vector<std::uint8_t> px = synthetic_plant(n);
  std::string out = "P5\n" + std::to_string(n) + " " + std::to_string(n) + "\n255\n";
  out.append(px.begin(), px.end());
  return out;
}

}  // namespace vpf::bench
