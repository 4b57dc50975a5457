// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
/// @file
/// SVG plans of svg.hpp: libxml2 (Debian libxml2-dev) builds the tree, without network access
/// or entity expansion; the geometry elements are read here.
#include "map/svg.hpp"

#include <array>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "map/map_files.hpp"

#include <libxml/parser.h>
#include <libxml/tree.h>

namespace vpf::sim::map {

namespace {

constexpr double kPi = 3.141592653589793;

/// 2-D affine transform (a c e / b d f), as SVG's matrix(a b c d e f).
struct Affine {
  double a = 1, b = 0, c = 0, d = 1, e = 0, f = 0;

  Affine then(const Affine& m) const {  // this first, then m... expressed as m * this
    return {m.a * a + m.c * b, m.b * a + m.d * b,       m.a * c + m.c * d,
            m.b * c + m.d * d, m.a * e + m.c * f + m.e, m.b * e + m.d * f + m.f};
  }

  Vec2d apply(double x, double y) const { return Vec2d(a * x + c * y + e, b * x + d * y + f); }
};

class Reader {
 public:
  Reader(const std::string& file, const MapSpec& spec) : file_(file), spec_(spec) {}

  [[noreturn]] void fail(const xmlNode* n, const std::string& msg) const {
    const std::string where = n != nullptr ? ":" + std::to_string(xmlGetLineNo(n)) + ": <" +
                                                 reinterpret_cast<const char*>(n->name) + ">"
                                           : "";
    throw MapError(file_ + where + ": " + msg);
  }

  static std::string attr(const xmlNode* n, const char* name) {
    xmlChar* v = xmlGetProp(n, reinterpret_cast<const xmlChar*>(name));
    if (v == nullptr) {
      return "";
    }
    std::string s(reinterpret_cast<const char*>(v));
    xmlFree(v);
    return s;
  }

  double number(const xmlNode* n, const char* name, bool required = true, double def = 0) const {
    const std::string s = attr(n, name);
    if (s.empty()) {
      if (required) {
        fail(n, std::string("attribute ") + name + " is missing");
      }
      return def;
    }
    char* end = nullptr;
    const double v = std::strtod(s.c_str(), &end);
    std::string rest(end);
    if (end == s.c_str() || !std::isfinite(v) || !(rest.empty() || rest == "px")) {
      fail(n, std::string("attribute ") + name + "=\"" + s +
                  "\" is not a finite number (units other than px are not supported)");
    }
    return v;
  }

  // numbers of a points/d/transform list (separators: spaces and commas)
  class Lexer {
   public:
    explicit Lexer(const std::string& s) : s_(s) {}

    void skip() {
      while (i_ < s_.size() &&
             (std::isspace(static_cast<unsigned char>(s_[i_])) != 0 || s_[i_] == ',')) {
        ++i_;
      }
    }

    bool at_end() {
      skip();
      return i_ >= s_.size();
    }

    bool at_number() {
      skip();
      return i_ < s_.size() && (std::isdigit(static_cast<unsigned char>(s_[i_])) != 0 ||
                                s_[i_] == '-' || s_[i_] == '+' || s_[i_] == '.');
    }

    char peek() {
      skip();
      return i_ < s_.size() ? s_[i_] : '\0';
    }

    char take() { return s_[i_++]; }

    bool number(double& out) {
      skip();
      const char* start = s_.c_str() + i_;
      char* end = nullptr;
      out = std::strtod(start, &end);
      if (end == start || !std::isfinite(out)) {
        return false;
      }
      i_ += static_cast<std::size_t>(end - start);
      return true;
    }

   private:
    const std::string& s_;
    std::size_t i_ = 0;
  };

  Affine transform_of(const xmlNode* n) const {
    const std::string t = attr(n, "transform");
    Affine m;
    std::size_t i = 0;
    while (i < t.size()) {
      while (i < t.size() && (std::isspace(static_cast<unsigned char>(t[i])) != 0 || t[i] == ',')) {
        ++i;
      }
      if (i >= t.size()) {
        break;
      }
      const std::size_t open = t.find('(', i), close = t.find(')', i);
      if (open == std::string::npos || close == std::string::npos || close < open) {
        fail(n, "transform \"" + t + "\" is not valid");
      }
      std::string name = t.substr(i, open - i);
      while (!name.empty() && std::isspace(static_cast<unsigned char>(name.back())) != 0) {
        name.pop_back();
      }
      const std::string args_text = t.substr(open + 1, close - open - 1);
      Lexer lx(args_text);
      std::vector<double> a;
      double v = 0;
      while (!lx.at_end()) {
        if (!lx.number(v)) {
          fail(n, "transform \"" + t + "\" is not valid");
        }
        a.push_back(v);
      }
      Affine s;
      if (name == "matrix" && a.size() == 6) {
        s = {a[0], a[1], a[2], a[3], a[4], a[5]};
      } else if (name == "translate" && (a.size() == 1 || a.size() == 2)) {
        s.e = a[0];
        s.f = a.size() == 2 ? a[1] : 0;
      } else if (name == "scale" && (a.size() == 1 || a.size() == 2)) {
        s.a = a[0];
        s.d = a.size() == 2 ? a[1] : a[0];
      } else if (name == "rotate" && (a.size() == 1 || a.size() == 3)) {
        const double r = a[0] * kPi / 180, cx = a.size() == 3 ? a[1] : 0,
                     cy = a.size() == 3 ? a[2] : 0;
        s = {std::cos(r), std::sin(r), -std::sin(r), std::cos(r), 0, 0};
        s.e = cx - (s.a * cx + s.c * cy);
        s.f = cy - (s.b * cx + s.d * cy);
      } else {
        fail(n, "transform \"" + name + "\" with " + std::to_string(a.size()) +
                    " arguments is not supported (matrix, translate, scale, rotate)");
      }
      m = s.then(m);  // the rightmost transform applies first
      i = close + 1;
    }
    return m;
  }

  void add(std::vector<Vec2d> pts, bool closed) {
    // drop points closer than 6 mm to the previous one (Box2D's slop)
    std::vector<Vec2d> out;
    for (const Vec2d& p : pts) {
      if (out.empty() || (p - out.back()).norm() > kMinResolution) {
        out.push_back(p);
      }
    }
    if (closed && out.size() > 1 && (out.front() - out.back()).norm() <= kMinResolution) {
      out.pop_back();
    }
    if (closed && out.size() >= 3) {
      data_->loops.push_back(std::move(out));
    } else if (out.size() >= 2) {
      data_->polylines.push_back(std::move(out));
    }
  }

  std::vector<Vec2d> points(const xmlNode* n, const Affine& m) const {
    const std::string s = attr(n, "points");
    Lexer lx(s);
    std::vector<Vec2d> out;
    double x = 0, y = 0;
    while (!lx.at_end()) {
      if (!lx.number(x) || !lx.number(y)) {
        fail(n, "points \"" + s + "\" is not a list of x,y pairs");
      }
      out.push_back(m.apply(x, y));
    }
    return out;
  }

  // segments per curve so that the flattening error stays below spec.flatten (in metres)
  int pieces(const Affine& m, double user_extent) const {
    const double scale = std::sqrt(std::fabs(m.a * m.d - m.b * m.c));
    const double ext = user_extent * scale;
    const int k = static_cast<int>(std::ceil(std::sqrt(ext / (8 * spec_.flatten))));
    return std::max(1, std::min(k * 2, 10000));
  }

  void ellipse(const xmlNode* n, const Affine& m, double cx, double cy, double rx, double ry) {
    if (!(rx > 0 && ry > 0)) {
      fail(n, "radius must be > 0");
    }
    // chord error r (1 - cos(pi / k)) <= flatten
    const double scale = std::sqrt(std::fabs(m.a * m.d - m.b * m.c));
    const double r = std::max(rx, ry) * scale;
    const double ratio = std::min(1.0, spec_.flatten / r);
    int k = static_cast<int>(std::ceil(kPi / std::acos(1 - ratio)));
    k = std::max(8, std::min(k, 4096));
    std::vector<Vec2d> pts;
    for (int i = 0; i < k; ++i) {
      const double t = 2 * kPi * i / k;
      pts.push_back(m.apply(cx + rx * std::cos(t), cy + ry * std::sin(t)));
    }
    add(std::move(pts), true);
  }

  void path(const xmlNode* n, const Affine& m) {
    const std::string d = attr(n, "d");
    Lexer lx(d);
    std::vector<Vec2d> cur;  // user units, transformed at the end of a subpath
    double x = 0, y = 0, sx = 0, sy = 0;
    double cx2 = 0, cy2 = 0;  // last control point (S, T)
    char cmd = 0, prev = 0;
    const auto flush = [&](bool closed) {
      std::vector<Vec2d> w;
      for (const Vec2d& p : cur) {
        w.push_back(m.apply(p.x(), p.y()));
      }
      add(std::move(w), closed);
      cur.clear();
    };
    const auto num = [&]() {
      double v = 0;
      if (!lx.number(v)) {
        fail(n, "path data \"" + d.substr(0, 40) + "\" is not valid");
      }
      return v;
    };
    while (!lx.at_end()) {
      if (!lx.at_number()) {
        cmd = lx.take();
      } else if (cmd == 0) {
        fail(n, "path data must start with a command");
      }
      const bool rel = std::islower(static_cast<unsigned char>(cmd)) != 0;
      const char c = static_cast<char>(std::toupper(static_cast<unsigned char>(cmd)));
      const double ox = rel ? x : 0, oy = rel ? y : 0;
      switch (c) {
        case 'M': {
          if (cur.size() > 1) {
            flush(false);
          }
          cur.clear();
          x = ox + num();
          y = oy + num();
          sx = x;
          sy = y;
          cur.emplace_back(x, y);
          cmd = rel ? 'l' : 'L';  // further pairs are line-tos
          break;
        }
        case 'L':
          x = ox + num();
          y = oy + num();
          cur.emplace_back(x, y);
          break;
        case 'H':
          x = ox + num();
          cur.emplace_back(x, y);
          break;
        case 'V':
          y = oy + num();
          cur.emplace_back(x, y);
          break;
        case 'Z':
          flush(true);
          x = sx;
          y = sy;
          cur.emplace_back(x, y);
          break;
        case 'C':
        case 'S':
        case 'Q':
        case 'T': {
          double x1 = 0, y1 = 0, x2 = 0, y2 = 0;
          const bool cubic = c == 'C' || c == 'S';
          const char p = static_cast<char>(std::toupper(static_cast<unsigned char>(prev)));
          if (c == 'C' || c == 'Q') {
            x1 = ox + num();
            y1 = oy + num();
          } else {
            const bool smooth = cubic ? (p == 'C' || p == 'S') : (p == 'Q' || p == 'T');
            x1 = smooth ? 2 * x - cx2 : x;
            y1 = smooth ? 2 * y - cy2 : y;
          }
          if (cubic) {
            x2 = ox + num();
            y2 = oy + num();
          }
          const double ex = ox + num(), ey = oy + num();
          if (!cubic) {
            x2 = x1;
            y2 = y1;
          }
          const double extent = std::hypot(x1 - x, y1 - y) + std::hypot(x2 - x1, y2 - y1) +
                                std::hypot(ex - x2, ey - y2);
          const int k = pieces(m, extent);
          for (int i = 1; i <= k; ++i) {
            const double t = static_cast<double>(i) / k, u = 1 - t;
            if (cubic) {
              cur.emplace_back(
                  u * u * u * x + 3 * u * u * t * x1 + 3 * u * t * t * x2 + t * t * t * ex,
                  u * u * u * y + 3 * u * u * t * y1 + 3 * u * t * t * y2 + t * t * t * ey);
            } else {
              cur.emplace_back(u * u * x + 2 * u * t * x1 + t * t * ex,
                               u * u * y + 2 * u * t * y1 + t * t * ey);
            }
          }
          cx2 = cubic ? x2 : x1;
          cy2 = cubic ? y2 : y1;
          x = ex;
          y = ey;
          break;
        }
        default:
          fail(n, std::string("path command '") + cmd +
                      "' is not supported (M L H V Z C S Q T; convert arcs to curves)");
      }
      prev = cmd;
    }
    if (cur.size() > 1) {
      flush(false);
    }
  }

  void element(const xmlNode* n, const Affine& parent) {
    if (n->type != XML_ELEMENT_NODE) {
      return;
    }
    const std::string name = reinterpret_cast<const char*>(n->name);
    if (name == "defs" || name == "metadata" || name == "title" || name == "desc" ||
        name == "style" || name == "text") {
      return;  // nothing drawn on the floor
    }
    const Affine m = transform_of(n).then(parent);
    if (name == "line") {
      add({m.apply(number(n, "x1"), number(n, "y1")), m.apply(number(n, "x2"), number(n, "y2"))},
          false);
    } else if (name == "polyline") {
      add(points(n, m), false);
    } else if (name == "polygon") {
      add(points(n, m), true);
    } else if (name == "rect") {
      const double x = number(n, "x", false), y = number(n, "y", false);
      const double w = number(n, "width"), h = number(n, "height");
      if (!(w > 0 && h > 0)) {
        fail(n, "width and height must be > 0");
      }
      add({m.apply(x, y), m.apply(x + w, y), m.apply(x + w, y + h), m.apply(x, y + h)}, true);
    } else if (name == "circle") {
      const double r = number(n, "r");
      ellipse(n, m, number(n, "cx", false), number(n, "cy", false), r, r);
    } else if (name == "ellipse") {
      ellipse(n, m, number(n, "cx", false), number(n, "cy", false), number(n, "rx"),
              number(n, "ry"));
    } else if (name == "path") {
      path(n, m);
    }
    for (const xmlNode* c = n->children; c != nullptr; c = c->next) {
      element(c, m);
    }
  }

  std::shared_ptr<MapData> read(const std::string& bytes) {
    xmlDoc* doc = xmlReadMemory(bytes.data(), static_cast<int>(bytes.size()), file_.c_str(),
                                nullptr, XML_PARSE_NONET | XML_PARSE_NOERROR | XML_PARSE_NOWARNING);
    if (doc == nullptr) {
      const xmlError* e = xmlGetLastError();
      throw MapError(file_ + (e != nullptr ? ":" + std::to_string(e->line) : "") +
                     ": not a valid SVG (XML) file" +
                     (e != nullptr && e->message != nullptr ? std::string(" (") + e->message + ")"
                                                            : std::string()));
    }
    std::unique_ptr<xmlDoc, void (*)(xmlDoc*)> guard(doc, xmlFreeDoc);
    const xmlNode* root = xmlDocGetRootElement(doc);
    if (root == nullptr || std::string(reinterpret_cast<const char*>(root->name)) != "svg") {
      throw MapError(file_ + ": not an SVG file (the root element is not <svg>)");
    }
    // the drawing's frame: viewBox, else width x height
    double vx = 0, vy = 0, vh = 0;
    const std::string vb = attr(root, "viewBox");
    if (!vb.empty()) {
      Lexer lx(vb);
      double v[4];
      for (double& k : v) {
        if (!lx.number(k)) {
          fail(root, "viewBox \"" + vb + "\" is not four numbers");
        }
      }
      vx = v[0];
      vy = v[1];
      vh = v[3];
    } else {
      vh = number(root, "height");
    }
    const double s = spec_.scale;
    // user (x, y) -> offset + s * (x - vx, vy + vh - y)
    const Affine to_world{
        s, 0, 0, -s, spec_.svg_offset.x() - s * vx, spec_.svg_offset.y() + s * (vy + vh)};
    data_ = std::make_shared<MapData>();
    for (const xmlNode* c = root->children; c != nullptr; c = c->next) {
      element(c, transform_of(root).then(to_world));
    }
    if (data_->loops.empty() && data_->polylines.empty()) {
      throw MapError(file_ +
                     ": the SVG plan draws nothing (no line, polyline, polygon, rect, "
                     "circle, ellipse or path)");
    }
    return data_;
  }

 private:
  std::string file_;
  const MapSpec& spec_;
  std::shared_ptr<MapData> data_;
};

}  // namespace

std::shared_ptr<MapData> load_svg(const std::string& bytes, const std::string& file,
                                  const MapSpec& spec) {
  Reader r(file, spec);
  return r.read(bytes);
}

}  // namespace vpf::sim::map
