// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// A tiny, deterministic SVG/XML writer for the renderer: escaped text and attributes,
/// locale-independent fixed-precision numbers, path data and a few colour helpers.
/// Not a general XML library: it writes what the pictures of src/render/ need and nothing else.

#include <initializer_list>
#include <string>
#include <string_view>

namespace vpf::sim::svg {

/// `x` in fixed notation with at most `decimals` decimals, trailing zeros trimmed, never "-0";
/// independent of the C locale. Non-finite values give "0" (SVG has no inf/nan).
std::string num(double x, int decimals = 2);

/// Text escaped for XML content and attribute values (& < > " '); bytes < 0x20 other than
/// tab and newline are dropped (XML 1.0 forbids them), everything else is kept (UTF-8).
std::string escape(std::string_view text);

/// One attribute: name and (unescaped) value.
struct Attr {
  std::string_view name;
  std::string value;
};

/// Appends elements to a string. Tags and attribute names are trusted (literals); attribute
/// values and text are escaped.
class Writer {
 public:
  /// `<tag a="v" ...>`
  void open(std::string_view tag, std::initializer_list<Attr> attrs = {});
  /// `<tag a="v" .../>`
  void leaf(std::string_view tag, std::initializer_list<Attr> attrs = {});
  /// `</tag>`
  void close(std::string_view tag);
  /// `<tag ...>escaped text</tag>`
  void text(std::string_view tag, std::initializer_list<Attr> attrs, std::string_view content);

  /// Appends verbatim (already well-formed markup).
  void raw(std::string_view markup) { out_.append(markup); }

  /// What was written so far.
  [[nodiscard]] const std::string& str() const noexcept { return out_; }

  std::string& str() noexcept { return out_; }

 private:
  void attrs(std::initializer_list<Attr> a);
  std::string out_;
};

/// SVG path data ("M x y L x y ... Z") with numbers at a fixed precision.
class Path {
 public:
  explicit Path(int decimals = 2) : decimals_(decimals) {}

  Path& move(double x, double y);
  Path& line(double x, double y);
  Path& close();

  [[nodiscard]] bool empty() const noexcept { return d_.empty(); }

  [[nodiscard]] const std::string& str() const noexcept { return d_; }

 private:
  int decimals_;
  std::string d_;
};

/// An sRGB colour with channels in [0, 1].
struct Rgb {
  double r = 0, g = 0, b = 0;
};

/// "#rrggbb".
std::string hex(const Rgb& c);

/// Perceptually uniform, colour-blind-safe sequential map (viridis), t in [0, 1] (clamped).
Rgb viridis(double t);

/// Colour-blind-safe qualitative colour k (Okabe-Ito, without yellow; cycles after 7).
std::string palette(int k);

}  // namespace vpf::sim::svg
