// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
/// @file
/// The robot helpers of robots.hpp.
#include "render/robots.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <map>
#include <string>
#include <vector>

namespace vpf::sim::draw {

int robot_index(const Scenario& sc, const std::string& name) {
  for (std::size_t j = 0; j < sc.robots.size(); ++j) {
    if (sc.robots[j].name == name) {
      return static_cast<int>(j);
    }
  }
  return -1;
}

std::vector<std::vector<const TrajectorySample*>> by_robot(
    const Scenario& sc, const std::vector<TrajectorySample>& samples) {
  std::vector<std::vector<const TrajectorySample*>> out(sc.robots.size());
  for (const auto& s : samples) {
    if (s.robot >= 0 && static_cast<std::size_t>(s.robot) < out.size() && std::isfinite(s.x_m) &&
        std::isfinite(s.y_m) && std::isfinite(s.time_s)) {
      out[static_cast<std::size_t>(s.robot)].push_back(&s);
    }
  }
  for (auto& v : out) {
    std::stable_sort(v.begin(), v.end(), [](const TrajectorySample* a, const TrajectorySample* b) {
      return a->time_s < b->time_s;
    });
  }
  return out;
}

const TrajectorySample* at_time(const std::vector<const TrajectorySample*>& v, double t) {
  if (v.empty()) {
    return nullptr;
  }
  auto it = std::upper_bound(v.begin(), v.end(), t + 1e-9, [](double x, const TrajectorySample* s) {
    return x < s->time_s;
  });
  return it == v.begin() ? v.front() : *(it - 1);
}

const RobotResult* result_of(const std::vector<RobotResult>& robots, int i) {
  for (const auto& r : robots) {
    if (r.robot == i) {
      return &r;
    }
  }
  return nullptr;
}

double end_time(const std::vector<std::vector<const TrajectorySample*>>& by) {
  double t = 0;
  for (const auto& v : by) {
    if (!v.empty()) {
      t = std::max(t, v.back()->time_s);
    }
  }
  return t;
}

std::string robot_colour(std::size_t i) {
  return svg::palette(static_cast<int>(i));
}

void footprint(Writer& w, const View& v, double x, double y, double theta, double r,
               const std::string& colour, double fill_opacity, double stroke_width) {
  const double cx = v.px(x), cy = v.py(y), rp = r * v.s;
  w.leaf("circle", {{"cx", num(cx)},
                    {"cy", num(cy)},
                    {"r", num(rp)},
                    {"fill", colour},
                    {"fill-opacity", num(fill_opacity)},
                    {"stroke", colour},
                    {"stroke-width", num(stroke_width)}});
  w.leaf("line", {{"x1", num(cx)},
                  {"y1", num(cy)},
                  {"x2", num(cx + rp * std::cos(theta))},
                  {"y2", num(cy - rp * std::sin(theta))},
                  {"stroke", colour},
                  {"stroke-width", num(stroke_width + 0.4)},
                  {"stroke-linecap", "round"}});
}

void pallet(Writer& w, const View& v, double x, double y, double side_m, double stroke) {
  const double a = std::max(side_m * v.s, 4.0);
  w.leaf("rect", {{"x", num(v.px(x) - a / 2)},
                  {"y", num(v.py(y) - a / 2)},
                  {"width", num(a)},
                  {"height", num(a)},
                  {"fill", "#a0522d"},
                  {"stroke", "#4a2208"},
                  {"stroke-width", num(stroke)}});
}

void goal_marker(Writer& w, double x, double y, const std::string& colour) {
  Path d(2);
  d.move(x - 7, y - 7).line(x + 7, y + 7).move(x - 7, y + 7).line(x + 7, y - 7);
  w.leaf("path", {{"d", d.str()},
                  {"stroke", "#ffffff"},
                  {"stroke-width", "6"},
                  {"stroke-linecap", "round"},
                  {"fill", "none"}});
  w.leaf("path", {{"d", d.str()},
                  {"stroke", colour},
                  {"stroke-width", "3"},
                  {"stroke-linecap", "round"},
                  {"fill", "none"}});
}

void collision_marker(Writer& w, double x, double y, double size) {
  Path d(2);
  for (int k = 0; k < 16; ++k) {
    const double a = kPi * static_cast<double>(k) / 8.0;
    const double r = (k % 2 == 0) ? size : 0.45 * size;
    const double px = x + r * std::cos(a), py = y + r * std::sin(a);
    if (k == 0) {
      d.move(px, py);
    } else {
      d.line(px, py);
    }
  }
  d.close();
  w.leaf("path", {{"d", d.str()},
                  {"fill", "#e41a1c"},
                  {"stroke", "#000000"},
                  {"stroke-width", "1.2"},
                  {"stroke-linejoin", "round"}});
}

Path polyline(const View& v, const std::vector<const TrajectorySample*>& s, std::size_t a,
              std::size_t b, double min_px) {
  Path d(2);
  double lx = 0, ly = 0;
  for (std::size_t k = a; k < b; ++k) {
    const double x = v.px(s[k]->x_m), y = v.py(s[k]->y_m);
    if (k == a) {
      d.move(x, y);
    } else if (k + 1 == b || std::hypot(x - lx, y - ly) >= min_px) {
      d.line(x, y);
    } else {
      continue;
    }
    lx = x;
    ly = y;
  }
  return d;
}

std::string seed_outcome(const RenderOptions& o, const std::vector<RobotResult>& robots) {
  if (!o.outcome.empty()) {
    return o.outcome;
  }
  if (robots.empty()) {
    return "";
  }
  std::map<std::string, int> count;
  for (const auto& r : robots) {
    ++count[r.outcome];
  }
  if (count.size() == 1 && count.begin()->first == "success") {
    return "success";
  }
  std::string s;
  for (const auto& [k, n] : count) {
    if (k != "success") {
      s += (s.empty() ? "" : ", ") + std::to_string(n) + " " + k;
    }
  }
  return "failure (" + s + ")";
}

std::string robot_task(const Scenario& sc, std::size_t i) {
  const RobotSpec& r = sc.robots[i];
  if (r.role == RobotSpec::Role::kFollower) {
    return "follows " + r.leader;
  }
  if (!r.has_goal) {
    return "no goal";
  }
  return r.station.empty() ? "to (" + num(r.goal.x(), 2) + ", " + num(r.goal.y(), 2) + ")"
                           : "to " + r.station;
}

}  // namespace vpf::sim::draw
