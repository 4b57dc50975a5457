// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
/// @file
/// The paper's elementary flows (Figs 1-3): flow_names(), parse_flow(), flow_velocity() and
/// render_flow_svg().
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

#include <vpf/flows.hpp>
#include <vpf/sim/render.hpp>
#include <vpf/sim/run.hpp>
#include <vpf/sim/scenario.hpp>

#include "render/legend.hpp"
#include "render/streamlines.hpp"
#include "render/world_layer.hpp"

namespace vpf::sim {

// the picture helpers of src/render/*.hpp, used throughout this file
using namespace draw;  // NOLINT(google-build-using-namespace)

// ---- elementary flows -----------------------------------------------------------------------

std::vector<std::string> flow_names() {
  return {"source", "sink", "vortex", "spiral", "doublet", "uniform"};
}

namespace {

/// "a+b+c" split at '+' (empty terms kept, so that they are reported).
std::vector<std::string> split_terms(const std::string& flow) {
  std::vector<std::string> terms;
  std::size_t start = 0;
  while (true) {
    const std::size_t plus = flow.find('+', start);
    if (plus == std::string::npos) {
      terms.push_back(flow.substr(start));
      return terms;
    }
    terms.push_back(flow.substr(start, plus - start));
    start = plus + 1;
  }
}

void check_terms(const std::string& flow, const std::vector<std::string>& terms) {
  const auto names = flow_names();
  for (const auto& t : terms) {
    if (std::find(names.begin(), names.end(), t) != names.end()) {
      continue;
    }
    std::string list;
    for (const auto& n : names) {
      list += list.empty() ? "" : "|";
      list += n;
    }
    std::string m = "unknown flow '";
    m += flow;
    m += "' (term '";
    m += t;
    m += "'): expected terms ";
    m += list;
    m += " joined with '+', e.g. uniform+source";
    throw std::invalid_argument(m);
  }
}

}  // namespace

std::vector<FlowElement> parse_flow(const std::string& flow, const FlowOptions& o) {
  const std::vector<std::string> terms = split_terms(flow);
  check_terms(flow, terms);
  const bool pair = std::find(terms.begin(), terms.end(), "source") != terms.end() &&
                    std::find(terms.begin(), terms.end(), "sink") != terms.end();
  std::vector<FlowElement> out;
  using K = FlowElement::Kind;
  for (const auto& t : terms) {
    if (t == "uniform") {
      out.push_back({K::kUniform, {0, 0}, o.speed, 0});
    } else if (t == "source") {
      out.push_back({K::kSource, {pair ? -o.separation : 0.0, 0}, o.strength, 0});
    } else if (t == "sink") {
      out.push_back({K::kSource, {pair ? o.separation : 0.0, 0}, -o.strength, 0});
    } else if (t == "vortex") {
      out.push_back({K::kVortex, {0, 0}, o.circulation, 0});
    } else if (t == "spiral") {
      out.push_back({K::kSource, {0, 0}, o.strength, 0});
      out.push_back({K::kVortex, {0, 0}, o.circulation, 0});
    } else {
      // doublet, axis against the uniform flow: uniform+doublet is the flow past a cylinder
      out.push_back({K::kDoublet, {0, 0}, o.doublet, kPi});
    }
  }
  return out;
}

Vec2d flow_velocity(const std::vector<FlowElement>& elements, const Vec2d& p) {
  Vec2d u(0, 0);
  for (const auto& e : elements) {
    switch (e.kind) {
      case FlowElement::Kind::kUniform:
        u += vpf::flow::uniform(e.strength, e.direction);
        break;
      case FlowElement::Kind::kSource:
        u += vpf::flow::source(p, e.center, e.strength);
        break;
      case FlowElement::Kind::kVortex:
        u += vpf::flow::vortex(p, e.center, e.strength);
        break;
      case FlowElement::Kind::kDoublet:
        u += vpf::flow::doublet(p, e.center, e.strength, e.direction);
        break;
    }
  }
  return u;
}

namespace {

std::string element_text(const FlowElement& e) {
  const auto at = [](const Vec2d& c) {
    return " at (" + num(c.x(), 2) + ", " + num(c.y(), 2) + ") m";
  };
  switch (e.kind) {
    case FlowElement::Kind::kUniform:
      return "uniform U = " + num(e.strength, 2) + " m/s along +x";
    case FlowElement::Kind::kSource:
      return std::string(e.strength >= 0 ? "source" : "sink") + " q = " + num(e.strength, 2) +
             " m²/s" + at(e.center);
    case FlowElement::Kind::kVortex:
      return "vortex Γ = " + num(e.strength, 2) + " m²/s (CCW)" + at(e.center);
    case FlowElement::Kind::kDoublet:
      return "doublet κ = " + num(e.strength, 2) + " m³/s" + at(e.center);
  }
  return "";
}

void element_glyph(Writer& w, const View& v, const FlowElement& e) {
  const double x = v.px(e.center.x()), y = v.py(e.center.y());
  switch (e.kind) {
    case FlowElement::Kind::kUniform:
      return;
    case FlowElement::Kind::kSource: {
      w.leaf("circle", {{"cx", num(x)},
                        {"cy", num(y)},
                        {"r", "9"},
                        {"fill", "#ffffff"},
                        {"stroke", "#000000"},
                        {"stroke-width", "2"}});
      Path d(2);
      d.move(x - 5, y).line(x + 5, y);
      if (e.strength >= 0) {
        d.move(x, y - 5).line(x, y + 5);
      }
      w.leaf("path", {{"d", d.str()}, {"stroke", "#000000"}, {"stroke-width", "2.2"}});
      return;
    }
    case FlowElement::Kind::kVortex: {
      // a three-quarter ring with an arrowhead showing the sense of rotation
      const double r = 15;
      const bool ccw = e.strength >= 0;
      std::string d = "M" + num(x + r) + " " + num(y) + " A" + num(r) + " " + num(r) + " 0 1 " +
                      (ccw ? "0 " : "1 ") + num(x) + " " + num(ccw ? y + r : y - r);
      w.leaf("path", {{"d", d}, {"fill", "none"}, {"stroke", "#000000"}, {"stroke-width", "2"}});
      const double ty = ccw ? y + r : y - r;
      Path tip(2);
      tip.move(x - 7, ty).line(x + 1, ty - 5).line(x + 1, ty + 5).close();
      w.leaf("path", {{"d", tip.str()}, {"fill", "#000000"}});
      return;
    }
    case FlowElement::Kind::kDoublet: {
      w.leaf("circle", {{"cx", num(x)}, {"cy", num(y)}, {"r", "5"}, {"fill", "#000000"}});
      arrow(w, x, y, x + 22 * std::cos(e.direction), y - 22 * std::sin(e.direction), 8, "#000000",
            2);
      return;
    }
  }
}

void stagnation_marker(Writer& w, double x, double y) {
  w.leaf("circle", {{"cx", num(x)},
                    {"cy", num(y)},
                    {"r", "6"},
                    {"fill", "#e41a1c"},
                    {"stroke", "#000000"},
                    {"stroke-width", "1.5"}});
}

/// Elements with their parameters, and the symbols.
void flow_legend(Writer& w, double lx, double ly, const std::vector<FlowElement>& el,
                 std::size_t lines, double spacing) {
  text(w, lx, ly, "Elements", 16, "start", "bold", "#000000");
  ly += 6;
  for (const auto& e : el) {
    ly += 20;
    text(w, lx, ly, element_text(e), 13, "start", "normal", "#222222");
  }
  // a source and a vortex at one point make the spiral vortex of eq. 7
  bool spiral = false;
  for (const auto& a : el) {
    for (const auto& b : el) {
      spiral =
          spiral || (a.kind == FlowElement::Kind::kSource && b.kind == FlowElement::Kind::kVortex &&
                     (a.center - b.center).norm() < 1e-12);
    }
  }
  if (spiral) {
    ly += 20;
    text(w, lx, ly, "source + vortex at one point: spiral (eq. 7)", 13, "start", "normal",
         "#222222", false, "italic");
  }
  ly += 34;
  text(w, lx, ly, "Symbols", 16, "start", "bold", "#000000");
  ly += 26;
  stagnation_marker(w, lx + 10, ly - 5);
  text(w, lx + 28, ly, "stagnation point (u = 0)", 14, "start", "normal", "#222222");
  ly += 26;
  w.leaf("line", {{"x1", num(lx)},
                  {"y1", num(ly - 5)},
                  {"x2", num(lx + 20)},
                  {"y2", num(ly - 5)},
                  {"stroke", "#000000"},
                  {"stroke-width", "2.6"}});
  text(w, lx + 28, ly, "dividing streamline", 14, "start", "normal", "#222222");
  ly += 26;
  w.leaf("circle", {{"cx", num(lx + 10)},
                    {"cy", num(ly - 5)},
                    {"r", "8"},
                    {"fill", "#ffffff"},
                    {"stroke", "#000000"},
                    {"stroke-width", "2"}});
  Path d(2);
  d.move(lx + 5, ly - 5).line(lx + 15, ly - 5).move(lx + 10, ly - 10).line(lx + 10, ly);
  w.leaf("path", {{"d", d.str()}, {"stroke", "#000000"}, {"stroke-width", "2"}});
  text(w, lx + 28, ly, "source (+) / sink (−)", 14, "start", "normal", "#222222");
  ly += 26;
  text(w, lx, ly, std::to_string(lines) + " streamlines, spacing " + num(spacing, 2) + " m", 13,
       "start", "normal", "#555555");
}

}  // namespace

std::string render_flow_svg(const std::string& flow, const FlowOptions& o) {
  const std::vector<FlowElement> el = parse_flow(flow, o);
  const Vec2d lo = o.min, hi = o.max;
  if (!(hi.x() > lo.x()) || !(hi.y() > lo.y())) {
    throw std::invalid_argument("flow: the region needs max > min");
  }
  const double spacing = o.spacing > 0 ? o.spacing : 0.3;
  const View v = make_view(lo, hi, o.map_width_px, 1e9, kLeft, kTop);
  const double width = kLeft + v.width() + 450;
  const double height = std::max(v.top + v.height() + kBottom, 520.0);

  Streamlines sl(el, lo, hi, spacing);
  const std::vector<Vec2d> stag = stagnation_points(el, lo, hi, sl.speed_scale());
  const auto dividing = dividing_streamlines(el, stag, sl, spacing);
  const auto lines = even_streamlines(sl, lo, hi, spacing);
  const SpeedScale scale = speed_scale(el, lines);

  const std::string title = "Elementary flow: " + flow;
  Writer w;
  svg_begin(w, width, height, title);
  title_block(w, kLeft, title,
              "Streamlines of the superposed velocity potentials (paper eqs 1-9, Figs 1-3), "
              "integrated with RK4, evenly spaced;",
              "colour: speed |u|; arrowheads: flow direction; bold: dividing streamlines "
              "through the stagnation points.");
  w.leaf("rect", {{"x", num(v.left)},
                  {"y", num(v.top)},
                  {"width", num(v.width())},
                  {"height", num(v.height())},
                  {"fill", "#ffffff"},
                  {"stroke", "#333333"},
                  {"stroke-width", "1.5"}});
  draw_axes(w, v);
  draw_streamlines(w, v, el, lines, dividing, scale);
  w.open("g", {{"id", "arrows"}, {"fill", "#1a1a1a"}});
  for (const auto* set : {&lines, &dividing}) {
    for (const auto& l : *set) {
      arrowheads(w, v, el, l, 4 * spacing);
    }
  }
  w.close("g");
  for (const auto& e : el) {
    element_glyph(w, v, e);
  }
  for (const auto& s : stag) {
    stagnation_marker(w, v.px(s.x()), v.py(s.y()));
  }
  colour_bar(w, v.left + v.width() + 20, v.top, std::min(v.height(), 300.0), scale.lo, scale.hi,
             scale.log ? "speed |u| [m/s], log scale" : "speed |u| [m/s]", scale.log, kFlowTop);
  flow_legend(w, v.left + v.width() + 110, v.top + 6, el, lines.size() + dividing.size(), spacing);
  draw_scale_bar(w, v, v.top + v.height() + 62);
  w.close("svg");
  return w.str();
}

}  // namespace vpf::sim
