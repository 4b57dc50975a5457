// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
/// @file
/// render_animation_html(): one self-contained HTML file with the figure, the trajectory data
/// and a small JavaScript player (play/pause, time slider, speed, per-robot modes).
#include <algorithm>
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include <vpf/sim/render.hpp>
#include <vpf/sim/run.hpp>
#include <vpf/sim/scenario.hpp>

#include "render/frames.hpp"
#include "render/legend.hpp"
#include "render/world_layer.hpp"

namespace vpf::sim {

// the picture helpers of src/render/*.hpp, used throughout this file
using namespace draw;  // NOLINT(google-build-using-namespace)

namespace {

std::string json_string(std::string_view s) {
  std::string out = "\"";
  for (const char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (u < 0x20 || c == '<' || c == '>' || c == '&') {
      static const char* hex = "0123456789abcdef";
      out += "\\u00";
      out += hex[u >> 4];
      out += hex[u & 15];
    } else {
      out += c;
    }
  }
  return out + "\"";
}

constexpr const char* kAnimationScript = R"JS(
(function () {
  var D = VPF_DATA;
  var slider = document.getElementById('slider');
  var clock = document.getElementById('clock');
  var button = document.getElementById('play');
  var speedSel = document.getElementById('speed');
  var raysBox = document.getElementById('showrays');
  var bots = [], rings = [], rays = [], modes = [], labels = [];
  var ringColour = ['none', '#f0e442', '#e41a1c', 'none'];
  for (var i = 0; i < D.robots.length; i++) {
    bots.push(document.getElementById('bot' + i));
    rings.push(document.getElementById('ring' + i));
    rays.push(document.getElementById('rays' + i));
    modes.push(document.getElementById('mode' + i));
    labels.push(document.getElementById('label' + i));
  }
  var frame = 0, playing = true, last = null, acc = 0;
  function show(k) {
    frame = k;
    slider.value = String(k);
    for (var i = 0; i < D.robots.length; i++) {
      var r = D.robots[i];
      bots[i].setAttribute('transform', 'translate(' + r.x[k] + ' ' + r.y[k] + ') rotate(' + r.a[k] + ')');
      rings[i].setAttribute('stroke', ringColour[r.s[k]]);
      if (modes[i]) { modes[i].textContent = D.modes[r.m[k]]; }
      if (labels[i]) {
        labels[i].setAttribute('x', String(r.x[k]));
        labels[i].setAttribute('y', String(r.y[k] - r.r - 6));
      }
      if (rays[i] && D.rays) {
        var e = D.rays[i][k], d = '';
        if (raysBox.checked) {
          for (var j = 0; j + 1 < e.length; j += 2) {
            d += 'M' + r.x[k] + ' ' + r.y[k] + 'L' + e[j] + ' ' + e[j + 1];
          }
        }
        rays[i].setAttribute('d', d);
      }
    }
    clock.textContent = (k * D.dt).toFixed(1) + ' s';
  }
  function tick(ts) {
    if (playing) {
      if (last !== null) {
        acc += (ts - last) / 1000 * Number(speedSel.value);
        var k = Math.floor(acc / D.dt);
        if (k >= D.n) { acc = 0; k = 0; }
        if (k !== frame) { show(k); }
      }
      last = ts;
    } else {
      last = null;
    }
    window.requestAnimationFrame(tick);
  }
  slider.addEventListener('input', function () {
    acc = Number(slider.value) * D.dt;
    show(Number(slider.value));
  });
  button.addEventListener('click', function () {
    playing = !playing;
    button.textContent = playing ? 'Pause' : 'Play';
  });
  if (raysBox) { raysBox.addEventListener('change', function () { show(frame); }); }
  show(0);
  window.requestAnimationFrame(tick);
})();
)JS";

}  // namespace

namespace {

/// The mode of every robot at every frame, as indices into a list of names.
void frame_modes(const std::vector<std::vector<const TrajectorySample*>>& by, const Frames& f,
                 std::vector<std::string>& names, std::vector<std::vector<int>>& idx) {
  idx.assign(by.size(), {});
  for (std::size_t i = 0; i < by.size(); ++i) {
    for (int k = 0; k < f.count; ++k) {
      const TrajectorySample* s = at_time(by[i], k * f.dt);
      const std::string m = s != nullptr ? s->mode : "";
      auto it = std::find(names.begin(), names.end(), m);
      if (it == names.end()) {
        names.push_back(m);
        it = names.end() - 1;
      }
      idx[i].push_back(static_cast<int>(it - names.begin()));
    }
  }
}

/// The robot glyph the script moves: status ring, disc, heading line (and a name label).
void html_robot(Writer& fig, const std::string& id, double rp, const std::string& col,
                const std::string* name) {
  fig.open("g", {{"id", "bot" + id}});
  fig.leaf("circle", {{"id", "ring" + id},
                      {"r", num(rp + 4)},
                      {"fill", "none"},
                      {"stroke", "none"},
                      {"stroke-width", "4"}});
  robot_glyph(fig, rp, col);
  fig.close("g");
  if (name != nullptr) {
    fig.text("text",
             {{"id", "label" + id},
              {"x", "0"},
              {"y", "0"},
              {"font-size", "14"},
              {"text-anchor", "middle"},
              {"font-weight", "bold"},
              {"fill", col},
              {"stroke", "#ffffff"},
              {"stroke-width", "3.5"},
              {"stroke-linejoin", "round"},
              {"paint-order", "stroke"}},
             *name);
  }
}

/// The inline SVG of the page: background, empty ray paths and robot glyphs.
std::string html_figure(const Scenario& sc,
                        const std::vector<std::vector<const TrajectorySample*>>& by,
                        const std::vector<RobotResult>& robots, const RenderOptions& o,
                        const Layout& lay, const std::string& title) {
  const View& v = lay.view;
  const std::string w = num(lay.width, 0), h = num(lay.height - 40, 0);
  Writer fig;
  fig.open("svg", {{"xmlns", "http://www.w3.org/2000/svg"},
                   {"width", w},
                   {"height", h},
                   {"viewBox", "0 0 " + w + " " + h},
                   {"font-family", kFont}});
  fig.leaf("rect", {{"x", "0"}, {"y", "0"}, {"width", w}, {"height", h}, {"fill", "#ffffff"}});
  title_block(fig, kLeft, title, sc.description, run_stats(robots, end_time(by)));
  animation_background(fig, sc, by, v, o.seed);
  fig.open("g",
           {{"id", "rays"}, {"fill", "none"}, {"stroke-width", "0.8"}, {"stroke-opacity", "0.45"}});
  for (std::size_t i = 0; i < sc.robots.size() && o.rays; ++i) {
    fig.leaf("path", {{"id", "rays" + std::to_string(i)}, {"d", ""}, {"stroke", robot_colour(i)}});
  }
  fig.close("g");
  for (std::size_t i = 0; i < sc.robots.size(); ++i) {
    const double rp = std::max(sc.robots[i].params.radius * v.s, 3.0);
    html_robot(fig, std::to_string(i), rp, robot_colour(i),
               sc.robots.size() <= 12 ? &sc.robots[i].name : nullptr);
  }
  fig.close("svg");
  return fig.str();
}

/// Appends the numbers joined by commas.
template <class F>
void join(std::string& out, int count, F value) {
  for (int k = 0; k < count; ++k) {
    if (k > 0) {
      out += ',';
    }
    out += value(static_cast<std::size_t>(k));
  }
}

/// The rays of every robot at every frame as nested JSON arrays of pixel coordinates.
std::string rays_json(const std::vector<std::vector<std::vector<Vec2d>>>& rays, int frames) {
  std::string data = "[";
  for (std::size_t i = 0; i < rays.size(); ++i) {
    data += i > 0 ? ",[" : "[";
    join(data, frames, [&](std::size_t k) {
      std::string e = "[";
      join(e, static_cast<int>(2 * rays[i][k].size()), [&](std::size_t j) {
        const Vec2d& q = rays[i][k][j / 2];
        return num(j % 2 == 0 ? q.x() : q.y(), 1);
      });
      return e + "]";
    });
    data += "]";
  }
  return data + "]";
}

/// Play button, slider, clock, speed and (with rays) a rays switch.
void html_controls(Writer& h, int frames, bool rays) {
  h.open("div", {{"class", "controls"}});
  h.text("button", {{"type", "button"}, {"id", "play"}}, "Pause");
  h.raw(" ");
  h.leaf("input", {{"type", "range"},
                   {"id", "slider"},
                   {"min", "0"},
                   {"max", std::to_string(frames - 1)},
                   {"step", "1"},
                   {"value", "0"}});
  h.raw(" ");
  h.text("span", {{"id", "clock"}}, "0.0 s");
  h.raw(" ");
  h.open("label");
  h.raw("speed ");
  h.open("select", {{"id", "speed"}});
  for (const char* s : {"1", "2", "4", "8", "16"}) {
    if (std::string_view(s) == "4") {
      h.text("option", {{"value", s}, {"selected", "selected"}}, std::string(s) + "×");
    } else {
      h.text("option", {{"value", s}}, std::string(s) + "×");
    }
  }
  h.close("select");
  h.close("label");
  if (rays) {
    h.open("label");
    h.leaf("input", {{"type", "checkbox"}, {"id", "showrays"}, {"checked", "checked"}});
    h.raw(" rays");
    h.close("label");
  }
  h.close("div");
}

/// Robots, roles, the current mode (filled by the script) and outcomes.
void html_table(Writer& h, const Scenario& sc, const std::vector<RobotResult>& robots) {
  h.open("table");
  h.open("tr");
  for (const char* c : {"robot", "role", "mode", "outcome"}) {
    h.text("th", {}, c);
  }
  h.close("tr");
  for (std::size_t i = 0; i < sc.robots.size() && sc.robots.size() <= 50; ++i) {
    h.open("tr");
    h.text("td", {{"style", "color:" + robot_colour(i) + ";font-weight:bold"}}, sc.robots[i].name);
    h.text("td", {}, to_string(sc.robots[i].role));
    h.text("td", {{"id", "mode" + std::to_string(i)}}, "");
    const RobotResult* res = result_of(robots, static_cast<int>(i));
    h.text("td", {}, res != nullptr ? res->outcome + " at " + seconds(res->time_s) : "");
    h.close("tr");
  }
  h.close("table");
}

std::string html_page(const Scenario& sc, const std::vector<RobotResult>& robots,
                      const RenderOptions& o, int frames, const std::string& title,
                      const std::string& figure, const std::string& script) {
  Writer h;
  h.raw("<!DOCTYPE html>\n");
  h.open("html", {{"xmlns", "http://www.w3.org/1999/xhtml"}, {"lang", "en"}});
  h.open("head");
  h.leaf("meta", {{"charset", "utf-8"}});
  h.text("title", {}, title);
  h.text("style", {},
         "body{font-family:" + std::string(kFont) +
             ";margin:16px;color:#222}"
             ".controls{margin:8px 0 8px 70px;font-size:15px}"
             ".controls input[type=range]{width:480px;vertical-align:middle}"
             "table{margin-left:70px;border-collapse:collapse;font-size:14px}"
             "td,th{padding:2px 10px;text-align:left}");
  h.close("head");
  h.open("body");
  h.open("div", {{"class", "figure"}});
  h.raw(figure);
  h.close("div");
  html_controls(h, frames, o.rays);
  html_table(h, sc, robots);
  // polyglot: CDATA keeps the script well-formed XML, the // makes it a comment in HTML
  h.raw("<script>//<![CDATA[");
  h.raw(script);
  h.raw("//]]></script>\n");
  h.close("body");
  h.close("html");
  return h.str();
}

}  // namespace

std::string render_animation_html(const Scenario& sc, const std::vector<TrajectorySample>& samples,
                                  const std::vector<RobotResult>& robots, const RenderOptions& o) {
  const std::string title = run_title(sc, o, robots);
  const AnimationBase a = animation_base(sc, samples, o, o.rays ? 1500 : 5000, 2000000);
  const auto& by = a.by;
  const View& v = a.lay.view;
  const Frames& f = a.f;
  const std::size_t n = sc.robots.size();
  std::vector<std::string> mode_names;
  std::vector<std::vector<int>> mode_idx;
  frame_modes(by, f, mode_names, mode_idx);

  // the data
  std::string data = "{\"dt\":" + num(f.dt, 4);
  data += ",\"n\":";
  data += std::to_string(f.count);
  data += ",\"modes\":[";
  join(data, static_cast<int>(mode_names.size()), [&](std::size_t k) {
    return json_string(mode_names[k]);
  });
  data += "],\"robots\":[";
  for (std::size_t i = 0; i < n; ++i) {
    const std::vector<double> ang = unwrapped_deg(f.pose[i]);
    const auto& p = f.pose[i];
    data += i > 0 ? ",{\"name\":" : "{\"name\":";
    data += json_string(sc.robots[i].name);
    data += ",\"r\":";
    data += num(std::max(sc.robots[i].params.radius * v.s, 3.0), 1);
    data += ",\"x\":[";
    join(data, f.count, [&](std::size_t k) {
      return num(v.px(p[k].x), 1);
    });
    data += "],\"y\":[";
    join(data, f.count, [&](std::size_t k) {
      return num(v.py(p[k].y), 1);
    });
    data += "],\"a\":[";
    join(data, f.count, [&](std::size_t k) {
      return num(ang[k], 1);
    });
    data += "],\"s\":[";
    join(data, f.count, [&](std::size_t k) {
      return std::to_string(f.state[i][k]);
    });
    data += "],\"m\":[";
    join(data, f.count, [&](std::size_t k) {
      return std::to_string(mode_idx[i][k]);
    });
    data += "]}";
  }
  data += "]";
  if (o.rays) {
    data += ",\"rays\":";
    data += rays_json(frame_rays(sc, f, v, o.seed, o.ray_stride), f.count);
  }
  data += "}";
  std::string script = kAnimationScript;
  script.replace(script.find("VPF_DATA"), 8, data);
  return html_page(sc, robots, o, f.count, title, html_figure(sc, by, robots, o, a.lay, title),
                   script);
}

}  // namespace vpf::sim
