// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#include "render/svg.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstddef>

#include <vpf/sim/render.hpp>

namespace vpf::sim::svg {

std::string num(double x, int decimals) {
  if (!std::isfinite(x)) {
    return "0";
  }
  decimals = std::clamp(decimals, 0, 9);
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, x, std::chars_format::fixed, decimals);
  std::string s(buf, r.ptr);
  // trim trailing zeros (and a bare decimal point)
  if (s.find('.') != std::string::npos) {
    while (!s.empty() && s.back() == '0') {
      s.pop_back();
    }
    if (!s.empty() && s.back() == '.') {
      s.pop_back();
    }
  }
  if (s == "-0" || s.empty()) {
    s = "0";
  }
  return s;
}

std::string escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        if (static_cast<unsigned char>(c) >= 0x20 || c == '\t' || c == '\n') {
          out += c;
        }
    }
  }
  return out;
}

void Writer::attrs(std::initializer_list<Attr> a) {
  for (const auto& at : a) {
    out_ += ' ';
    out_.append(at.name);
    out_ += "=\"";
    out_ += escape(at.value);
    out_ += '"';
  }
}

void Writer::open(std::string_view tag, std::initializer_list<Attr> a) {
  out_ += '<';
  out_.append(tag);
  attrs(a);
  out_ += ">\n";
}

void Writer::leaf(std::string_view tag, std::initializer_list<Attr> a) {
  out_ += '<';
  out_.append(tag);
  attrs(a);
  out_ += "/>\n";
}

void Writer::close(std::string_view tag) {
  out_ += "</";
  out_.append(tag);
  out_ += ">\n";
}

void Writer::text(std::string_view tag, std::initializer_list<Attr> a, std::string_view content) {
  out_ += '<';
  out_.append(tag);
  attrs(a);
  out_ += '>';
  out_ += escape(content);
  out_ += "</";
  out_.append(tag);
  out_ += ">\n";
}

Path& Path::move(double x, double y) {
  if (!d_.empty()) {
    d_ += ' ';
  }
  d_ += 'M';
  d_ += num(x, decimals_);
  d_ += ' ';
  d_ += num(y, decimals_);
  return *this;
}

Path& Path::line(double x, double y) {
  d_ += " L";
  d_ += num(x, decimals_);
  d_ += ' ';
  d_ += num(y, decimals_);
  return *this;
}

Path& Path::close() {
  d_ += " Z";
  return *this;
}

std::string hex(const Rgb& c) {
  static const char* digits = "0123456789abcdef";
  std::string s = "#";
  for (const double ch : {c.r, c.g, c.b}) {
    const int v = static_cast<int>(std::lround(std::clamp(ch, 0.0, 1.0) * 255.0));
    s += digits[(v >> 4) & 15];
    s += digits[v & 15];
  }
  return s;
}

Rgb viridis(double t) {
  // matplotlib's viridis at 9 evenly spaced stops, linearly interpolated
  static constexpr std::array<std::array<double, 3>, 9> kStops = {{
      {0.267004, 0.004874, 0.329415},
      {0.278826, 0.175490, 0.483397},
      {0.229739, 0.322361, 0.545706},
      {0.172719, 0.448791, 0.557885},
      {0.127568, 0.566949, 0.550556},
      {0.157851, 0.683765, 0.501686},
      {0.369214, 0.788888, 0.382914},
      {0.678489, 0.863742, 0.189503},
      {0.993248, 0.906157, 0.143936},
  }};
  if (!std::isfinite(t)) {
    t = 0;
  }
  const double u = std::clamp(t, 0.0, 1.0) * static_cast<double>(kStops.size() - 1);
  const auto k = std::min(static_cast<std::size_t>(u), kStops.size() - 2);
  const double f = u - static_cast<double>(k);
  const auto& a = kStops[k];
  const auto& b = kStops[k + 1];
  return {a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1]), a[2] + f * (b[2] - a[2])};
}

std::string palette(int k) {
  // Okabe & Ito (2008): blue, vermillion, bluish green, reddish purple, orange, sky blue, black
  static constexpr std::array<const char*, 7> kColours = {
      "#0072b2", "#d55e00", "#009e73", "#cc79a7", "#e69f00", "#56b4e9", "#000000"};
  const int n = static_cast<int>(kColours.size());
  return kColours[static_cast<std::size_t>(((k % n) + n) % n)];
}

}  // namespace vpf::sim::svg

namespace vpf::sim {

std::string xml_escape(std::string_view text) {
  return svg::escape(text);
}

}  // namespace vpf::sim
