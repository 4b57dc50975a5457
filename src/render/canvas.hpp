// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// The drawing primitives every picture shares (private to src/render/): the world box mapped
/// to pixels, text, the SVG prologue, scenario shapes, a colour bar and an arrow.
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include <vpf/sim/scenario.hpp>

#include "render/svg.hpp"

namespace vpf::sim::draw {

using svg::num;
using svg::Path;
using svg::Writer;

inline constexpr double kPi = 3.141592653589793;
inline constexpr double kInf = std::numeric_limits<double>::infinity();
inline constexpr const char* kFont = "DejaVu Sans, Helvetica, Arial, sans-serif";

// ---- layout -------------------------------------------------------------------------------

/// World box mapped to pixels (y up in the world, down in SVG).
struct View {
  double x0 = 0, y0 = 0, x1 = 1, y1 = 1;  ///< world box [m]
  double s = 1;                           ///< px per m
  double left = 0, top = 0;               ///< px position of the world box's top-left corner

  [[nodiscard]] double px(double x) const { return left + (x - x0) * s; }

  [[nodiscard]] double py(double y) const { return top + (y1 - y) * s; }

  [[nodiscard]] double width() const { return (x1 - x0) * s; }

  [[nodiscard]] double height() const { return (y1 - y0) * s; }
};

View make_view(const Vec2d& lo, const Vec2d& hi, double width_px, double max_height_px, double left,
               double top);

/// 1, 2 or 5 times a power of ten, close to range/count.
double nice_step(double range, double count);

/// Angle wrapped to (-pi, pi].
double wrap_angle(double a);

/// Text with optional white halo (paint-order keeps the glyphs crisp on top of lines).
void text(Writer& w, double x, double y, std::string_view s, double size,
          const char* anchor = "start", const char* weight = "normal",
          const std::string& fill = "#222222", bool halo = false, const char* style = "normal");

void svg_begin(Writer& w, double width, double height, std::string_view title);

// ---- shapes -------------------------------------------------------------------------------

Vec2d shape_center(const Shape& s);

/// Axis-aligned size of a shape [m] (for fitting its label).
Vec2d shape_size(const Shape& s);

struct Style {
  const char* fill = "#bdbdbd";
  const char* stroke = "#555555";
  double stroke_width = 1.2;
  const char* dash = "none";
  double opacity = 1;
};

void draw_shape(Writer& w, const View& v, const Shape& s, const Style& st);

/// A name inside its shape when it fits (font between 9 and `max_font` px), else nothing.
void shape_label(Writer& w, const View& v, const Shape& s, const std::string& name, double max_font,
                 const char* weight, const std::string& fill, const char* style = "normal");

void colour_bar(Writer& w, double x, double y, double h, double lo, double hi,
                const std::string& label, bool log_scale, double t_top);

/// An arrow from `a` to `b` [px] with a head of size `head`.
void arrow(Writer& w, double ax, double ay, double bx, double by, double head,
           const std::string& colour, double width);

}  // namespace vpf::sim::draw
