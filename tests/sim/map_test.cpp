// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
// Floor plans (issue #22): tracing small maps with known answers, map_server's classification,
// loading a map_server PGM + YAML, a PNG and an SVG plan, and the map in the world.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <vpf/sim/render.hpp>
#include <vpf/sim/run.hpp>
#include <vpf/sim/scenario.hpp>

#include "map/map_files.hpp"
#include "map/map_query.hpp"
#include "map/trace.hpp"
#include "world/world.hpp"

#include <png.h>

namespace vpf::sim {
namespace {

namespace fs = std::filesystem;

constexpr double kPiD = 3.141592653589793;

// a grid from rows of text, top row first: '#' occupied, '.' free (bottom row first out)
std::vector<std::uint8_t> grid(const std::vector<std::string>& rows, int& w, int& h) {
  h = static_cast<int>(rows.size());
  w = static_cast<int>(rows[0].size());
  std::vector<std::uint8_t> occ(static_cast<std::size_t>(w * h));
  for (int r = 0; r < h; ++r) {
    for (int i = 0; i < w; ++i) {
      occ[static_cast<std::size_t>((h - 1 - r) * w + i)] =
          rows[static_cast<std::size_t>(r)][static_cast<std::size_t>(i)] == '#' ? 1 : 0;
    }
  }
  return occ;
}

double signed_area(const std::vector<Vec2d>& l) {
  double a = 0;
  for (std::size_t k = 0; k < l.size(); ++k) {
    const Vec2d& p = l[k];
    const Vec2d& q = l[(k + 1) % l.size()];
    a += p.x() * q.y() - q.x() * p.y();
  }
  return a / 2;
}

TEST(MapTraceTest, OneCellIsACounterClockwiseUnitSquare) {
  int w = 0, h = 0;
  const auto occ = grid({"...", ".#.", "..."}, w, h);
  const auto loops = map::trace_cells(occ, w, h, 0.0);
  ASSERT_EQ(loops.size(), 1u);
  ASSERT_EQ(loops[0].size(), 4u);
  EXPECT_DOUBLE_EQ(signed_area(loops[0]), 1.0);
  for (const Vec2d& p : loops[0]) {
    EXPECT_TRUE(p.x() == 1 || p.x() == 2) << p.x();
    EXPECT_TRUE(p.y() == 1 || p.y() == 2) << p.y();
  }
}

TEST(MapTraceTest, RingHasAnOuterLoopAndAClockwiseHole) {
  int w = 0, h = 0;
  const auto occ = grid({"#####", "#...#", "#...#", "#####"}, w, h);
  const auto loops = map::trace_cells(occ, w, h, 0.0);
  ASSERT_EQ(loops.size(), 2u);
  std::vector<double> areas{signed_area(loops[0]), signed_area(loops[1])};
  std::sort(areas.begin(), areas.end());
  EXPECT_DOUBLE_EQ(areas[0], -6.0);  // the free 3 x 2 hole, clockwise
  EXPECT_DOUBLE_EQ(areas[1], 20.0);  // the 5 x 4 outline
  // only corners are kept: 4 each
  EXPECT_EQ(loops[0].size() + loops[1].size(), 8u);
}

TEST(MapTraceTest, DiagonalContactsStayTwoLoopsAndAnLShapeKeepsItsCorners) {
  int w = 0, h = 0;
  const auto diag = grid({"#.", ".#"}, w, h);
  EXPECT_EQ(map::trace_cells(diag, w, h, 0.0).size(), 2u);
  const auto ell = grid({"#..", "#..", "###"}, w, h);
  const auto loops = map::trace_cells(ell, w, h, 0.0);
  ASSERT_EQ(loops.size(), 1u);
  EXPECT_EQ(loops[0].size(), 6u);
  EXPECT_DOUBLE_EQ(signed_area(loops[0]), 5.0);
}

TEST(MapTraceTest, SimplificationStaysWithinTheTolerance) {
  // a 1:3 staircase of 60 steps (its teeth are 3 / sqrt(10) = 0.95 cells deep, so only a
  // tolerance of a whole cell straightens it); every original corner within tol of the result
  std::vector<std::string> rows(62, std::string(190, '.'));
  for (int r = 0; r < 62; ++r) {
    for (int i = 0; i < 190; ++i) {
      if (i < 3 * (62 - r) && r > 0) {
        rows[static_cast<std::size_t>(r)][static_cast<std::size_t>(i)] = '#';
      }
    }
  }
  int w = 0, h = 0;
  const auto occ = grid(rows, w, h);
  const auto exact = map::trace_cells(occ, w, h, 0.0);
  const double tol = 1.0;
  EXPECT_GE(map::trace_cells(occ, w, h, 0.5)[0].size() * 10, exact[0].size() * 9);  // barely
  const auto simple = map::trace_cells(occ, w, h, tol);
  ASSERT_EQ(exact.size(), 1u);
  ASSERT_EQ(simple.size(), 1u);
  EXPECT_LT(simple[0].size() * 10, exact[0].size());
  for (const Vec2d& p : exact[0]) {
    double best = 1e9;
    const auto& s = simple[0];
    for (std::size_t k = 0; k < s.size(); ++k) {
      const Vec2d a = s[k], b = s[(k + 1) % s.size()];
      const double t = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
      best = std::min(best, (p - (a + t * (b - a))).norm());
    }
    EXPECT_LE(best, tol + 1e-12);
  }
}

// ---- a room with doors, through the whole loader and world --------------------------------

struct TempDir {
  fs::path path;

  explicit TempDir(const std::string& name)
      : path(fs::temp_directory_path() / ("vpf_map_test_" + name)) {
    fs::remove_all(path);
    fs::create_directories(path);
  }

  ~TempDir() { fs::remove_all(path); }

  void write(const std::string& file, const std::string& bytes) const {
    std::ofstream(path / file, std::ios::binary) << bytes;
  }
};

std::string pgm(const std::vector<std::string>& rows, char occupied = '#') {
  std::string out =
      "P5\n" + std::to_string(rows[0].size()) + " " + std::to_string(rows.size()) + "\n255\n";
  for (const auto& r : rows) {
    for (char c : r) {
      out += static_cast<char>(c == occupied ? 0 : c == '?' ? 205 : 254);
    }
  }
  return out;
}

std::string scenario_text(const std::string& map_table, const std::string& extra = "") {
  return "description = \"map test\"\n[world]\nmin = [0, 0]\nmax = [10, 10]\n"
         "boundary_walls = false\n[map]\n" +
         map_table +
         "\n[[robots]]\nname = \"R0\"\nstart = { x = 0.5, y = 0.5, theta_deg = 0 }\n"
         "goal = [0.5, 1.5]\n" +
         extra;
}

// a 4 m x 2 m room at 0.05 m (80 x 40 cells, walls one cell thick) split by a wall at x = 2 m
// with a door of `door` cells; the robot's diameter is 10 cells (r = 0.25 m)
std::vector<std::string> room(int door) {
  std::vector<std::string> rows(40, std::string(80, '.'));
  for (int r = 0; r < 40; ++r) {
    for (int i = 0; i < 80; ++i) {
      const bool border = r == 0 || r == 39 || i == 0 || i == 79;
      const int y = 39 - r;  // cell row from the bottom
      const bool wall = i == 40 && !(y >= 15 && y < 15 + door);
      if (border || wall) {
        rows[static_cast<std::size_t>(r)][static_cast<std::size_t>(i)] = '#';
      }
    }
  }
  return rows;
}

// the largest disc clearance along the door's line x = 2.025 m (the wall cell's centre)
double best_clearance_in_door(const World& world) {
  double best = -1e9;
  for (double y = 0.1; y < 1.9; y += 0.0025) {
    best = std::max(best, world.nearest_static(Vec2d(2.025, y), 0.0).clearance);
  }
  return best;
}

TEST(MapWorldTest, DoorOneCellWiderThanTheRobotStaysOpenAndAOneCellGapStaysClosed) {
  TempDir dir("door");
  const double r = 0.25;
  for (const int door : {11, 1}) {
    dir.write("room.pgm", pgm(room(door)));
    dir.write("room.yaml",
              "image: room.pgm\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n"
              "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
    const Scenario sc =
        load_scenario_text(scenario_text("yaml = \"room.yaml\""), (dir.path / "s.toml").string());
    ASSERT_TRUE(sc.map.data);
    const World world(sc);
    const double best = best_clearance_in_door(world);
    if (door == 11) {
      // 11 cells = 0.55 m: the robot's disc (0.5 m) fits with 0.025 m to spare on each side
      EXPECT_NEAR(best, 0.275, 1e-9);
      EXPECT_GE(best, r);
    } else {
      // 1 cell: the gap is exactly one cell wide, far too narrow for the robot
      EXPECT_NEAR(best, 0.025, 1e-9);
      EXPECT_LT(best, r);
    }
    // a ray along the door's middle crosses the wall there only when there is a door; the
    // wall itself (one cell thick) stops every ray across it elsewhere
    const double y_door = 0.75 + door * 0.025;
    const RayHit through = world.cast(Vec2d(1.0, y_door), Vec2d(1, 0), 2.0);
    EXPECT_EQ(through.hit, vpf::HitClass::kNone) << door;
    for (double y = 0.1; y < 0.7; y += 0.01) {
      const RayHit h = world.cast(Vec2d(1.0, y), Vec2d(1, 0), 2.0);
      EXPECT_EQ(h.hit, vpf::HitClass::kStatic) << y;
      EXPECT_NEAR(h.range, 1.0, 1e-5) << y;
    }
  }
}

TEST(MapClassifyTest, NegateAndThresholdsBehaveAsMapServerDocuments) {
  map::GrayImage img;
  img.width = 6;
  img.height = 1;
  // p = (255 - c) / 255: 0 -> 1.0, 50 -> 0.804, 100 -> 0.608, 205 -> 0.196, 230 -> 0.098, 254
  img.pixels = {0, 50, 100, 205, 230, 254};
  MapSpec s;
  const auto cls = [&]() {
    std::string out;
    for (const std::uint8_t v : map::classify(img, s)) {
      out += v != 0 ? '#' : '.';
    }
    return out;
  };
  // trinary, 0.65 / 0.196, unknown -> occupied: 100 (0.608) and 205 (0.19608) are unknown
  EXPECT_EQ(cls(), "####..");
  s.unknown_occupied = false;
  EXPECT_EQ(cls(), "##....");
  // negate: p = c / 255: 254, 230 occupied; 205 (0.804) occupied; 100 (0.39) unknown
  s.negate = true;
  EXPECT_EQ(cls(), "...###");
  s.negate = false;
  s.occupied_thresh = 0.5;  // 100 (0.608) now occupied
  EXPECT_EQ(cls(), "###...");
  s.unknown_occupied = true;
  EXPECT_EQ(cls(), "####..");
  s.free_thresh = 0.2;  // 205 (0.19608) now free
  EXPECT_EQ(cls(), "###...");
  // scale: in-between counts as occupied, whatever `unknown` says
  s = MapSpec{};
  s.unknown_occupied = false;
  s.mode = MapSpec::Mode::kScale;
  EXPECT_EQ(cls(), "####..");
  // raw: the value is the occupancy in percent, > 100 unknown
  s = MapSpec{};
  s.mode = MapSpec::Mode::kRaw;
  img.pixels = {0, 19, 50, 66, 100, 255};
  // 0 and 19 free (< 19.6 %), 50 unknown, 66 and 100 occupied (> 65 %), 255 unknown
  s.unknown_occupied = false;
  EXPECT_EQ(cls(), "...##.");
  s.unknown_occupied = true;
  EXPECT_EQ(cls(), "..####");
}

TEST(MapClassifyTest, ImageRowZeroIsTheTopOfTheMap) {
  TempDir dir("rows");
  // occupied cell in the top-left pixel only
  dir.write("m.pgm", pgm({"#...", "....", "....", "...."}));
  const Scenario sc =
      load_scenario_text(scenario_text("image = \"m.pgm\"\nresolution = 0.5\norigin = [1, 2]"),
                         (dir.path / "s.toml").string());
  const MapData& m = *sc.map.data;
  EXPECT_TRUE(m.occupied_at(Vec2d(1.25, 3.75)));
  EXPECT_FALSE(m.occupied_at(Vec2d(1.25, 2.25)));
  ASSERT_EQ(m.loops.size(), 1u);
  EXPECT_NEAR(std::fabs(signed_area(m.loops[0])), 0.25, 1e-12);
}

TEST(MapLoadTest, PgmPngAndSvgEachLoadAndEnterTheCanonicalText) {
  TempDir dir("formats");
  const std::vector<std::string> rows = room(11);
  // map_server PGM + YAML
  dir.write("room.pgm", pgm(rows));
  dir.write("room.yaml",
            "image: room.pgm\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n"
            "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
  const Scenario a =
      load_scenario_text(scenario_text("yaml = \"room.yaml\""), (dir.path / "s.toml").string());
  // the same picture as a PNG (grey, 8 bit), given directly
  std::vector<std::uint8_t> px;
  for (const auto& r : rows) {
    for (char c : r) {
      px.push_back(c == '#' ? 0 : 254);
    }
  }
  png_image img{};
  img.version = PNG_IMAGE_VERSION;
  img.width = 80;
  img.height = 40;
  img.format = PNG_FORMAT_GRAY;
  ASSERT_NE(
      png_image_write_to_file(&img, (dir.path / "room.png").c_str(), 0, px.data(), 0, nullptr), 0);
  const Scenario b =
      load_scenario_text(scenario_text("image = \"room.png\"\nresolution = 0.05\norigin = [0, 0]"),
                         (dir.path / "s.toml").string());
  ASSERT_TRUE(a.map.data && b.map.data);
  EXPECT_EQ(a.map.data->loops, b.map.data->loops);
  // the outline (4 corners) and the two rooms joined by the door (12 corners)
  EXPECT_EQ(a.map.data->segment_count(), 16u);
  EXPECT_NE(a.canonical.find("sha256 = \"" + a.map.sha256 + "\""), std::string::npos);
  EXPECT_NE(a.canonical.find("image_sha256 = \"" + a.map.image_sha256 + "\""), std::string::npos);
  EXPECT_EQ(a.map.sha256.size(), 64u);
  // an SVG plan: a rect room outline (open polyline walls), a pillar and a curved path
  dir.write("plan.svg",
            "<?xml version=\"1.0\"?>\n"
            "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 100 50\">\n"
            "  <polyline points=\"0,0 100,0 100,50 0,50 0,0\"/>\n"
            "  <rect x=\"40\" y=\"20\" width=\"10\" height=\"10\"/>\n"
            "  <g transform=\"translate(70 25)\"><circle r=\"5\"/></g>\n"
            "  <path d=\"M 75 40 L 85 40 Q 95 40 95 30 Z\"/>\n"
            "  <line x1=\"60\" y1=\"0\" x2=\"60\" y2=\"10\"/>\n"
            "</svg>\n");
  const Scenario c = load_scenario_text(scenario_text("svg = \"plan.svg\"\nscale = 0.04"),
                                        (dir.path / "s.toml").string());
  ASSERT_TRUE(c.map.data);
  const MapData& m = *c.map.data;
  EXPECT_EQ(m.polylines.size(), 2u);  // outline and line
  EXPECT_EQ(m.loops.size(), 3u);      // rect, circle, path
  // the rect: user (40..50, 20..30) -> world x 1.6..2.0, y (50 - 30..20) * 0.04 = 0.8..1.2
  const World world(c);
  const map::MapQuery q(m);
  EXPECT_TRUE(q.inside(Vec2d(1.8, 1.0)));
  EXPECT_FALSE(q.inside(Vec2d(1.0, 1.0)));
  EXPECT_NEAR(q.distance(Vec2d(1.8, 0.5)), 0.3, 1e-9);
  // the circle (centre user (70, 25) -> (2.8, 1.0), r 0.2 m) flattened within 0.01 m
  const RayHit h = world.cast(Vec2d(2.8, 0.1), Vec2d(0, 1), 2.0);
  EXPECT_EQ(h.hit, vpf::HitClass::kStatic);
  EXPECT_NEAR(h.range, 0.7, 0.011);
}

TEST(MapLoadTest, StartsInsideTheMapsWallsAreRejected) {
  TempDir dir("starts");
  dir.write("room.pgm", pgm(room(11)));
  const std::string table = "image = \"room.pgm\"\nresolution = 0.05\norigin = [0, 0]";
  // (2.0, 1.0) lies on the partition wall
  const std::string text =
      "description = \"map test\"\n[world]\nmin = [0, 0]\nmax = [10, 10]\n"
      "[map]\n" +
      table +
      "\n[[robots]]\nname = \"R0\"\nstart = { x = 2.02, y = 0.4, "
      "theta_deg = 0 }\ngoal = [0.5, 1.5]\n";
  try {
    (void)load_scenario_text(text, (dir.path / "s.toml").string());
    FAIL() << "expected a ScenarioError";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("map"), std::string::npos) << e.what();
  }
}

TEST(MapLoadTest, OnlyRegularFilesAreRead) {
  // /dev/zero would never end; the error names the scenario key and the file
  try {
    (void)load_scenario_text(
        scenario_text("image = \"/dev/zero\"\nresolution = 0.05\norigin = [0, 0]"),
        "/tmp/vpf_map_test_zero.toml");
    FAIL() << "expected a ScenarioError";
  } catch (const ScenarioError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("map.image: /dev/zero: cannot read the file (missing or not a regular file)"),
              std::string::npos)
        << m;
  }
}

TEST(MapLoadTest, FreeStartsAndGoalsKeepTheirClearanceAndAreReproducible) {
  TempDir dir("free");
  dir.write("room.pgm", pgm(room(11)));
  const std::string table = "image = \"room.pgm\"\nresolution = 0.05\norigin = [0, 0]";
  std::string robots;
  for (int i = 0; i < 4; ++i) {
    robots += "\n[[robots]]\nname = \"F" + std::to_string(i) +
              "\"\nstart = { free = 0.1, theta_deg = 90 }\ngoal = { free = 0.05 }\n";
  }
  const std::string text =
      "description = \"map test\"\n[world]\nmin = [0, 0]\nmax = [4, 2]\n"
      "[map]\n" +
      table + "\n" + robots;
  const std::string file = (dir.path / "s.toml").string();
  const Scenario a = load_scenario_text(text, file);
  const Scenario b = load_scenario_text(text, file);
  EXPECT_EQ(a.canonical, b.canonical);
  const map::MapQuery q(*a.map.data);
  const double jitter = std::hypot(0.1, 0.1);  // the default start_xy on both axes
  for (std::size_t i = 0; i < a.robots.size(); ++i) {
    const RobotSpec& r = a.robots[i];
    EXPECT_GE(q.clearance(r.start.position(), r.params.radius), 0.1 + jitter - 1e-12) << r.name;
    EXPECT_GE(q.clearance(r.goal, r.params.radius), 0.05 - 1e-12) << r.name;
    EXPECT_NEAR(r.start.theta, kPiD / 2, 1e-12);
    for (std::size_t j = 0; j < i; ++j) {
      const RobotSpec& o = a.robots[j];
      EXPECT_GE((r.start.position() - o.start.position()).norm(),
                r.params.radius + o.params.radius + 0.1 + jitter - 1e-12);
      EXPECT_GE((r.goal - o.goal).norm(), r.params.radius + o.params.radius + 0.05 - 1e-12);
    }
  }
  // a clearance no point of the room has
  std::string bad = text;
  bad.replace(bad.find("free = 0.05"), 11, "free = 1.50");
  try {
    (void)load_scenario_text(bad, file);
    FAIL() << "expected a ScenarioError";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("robots[0].goal.free: found no free point"),
              std::string::npos)
        << e.what();
  }
}

TEST(MapWorldTest, FastScanMatchesBox2DOnATracedMap) {
  const Scenario sc = load_scenario("plant_map");
  ASSERT_TRUE(sc.map.data);
  EXPECT_GT(sc.map.data->segment_count(), 50u);
  const World world(sc);
  std::vector<double> angles(360), range(360);
  for (int k = 0; k < 360; ++k) {
    angles[static_cast<std::size_t>(k)] = -kPiD + (k + 0.5) * 2 * kPiD / 360;
  }
  const FastScanOut out{range.data(), nullptr, nullptr, nullptr};
  int checked = 0;
  for (double x = 0.6; x < 29.5; x += 1.7) {
    for (double y = 0.6; y < 19.5; y += 1.3) {
      if (sc.map.data->occupied_at(Vec2d(x, y)) ||
          world.nearest_static(Vec2d(x, y), 0.0).clearance < 0.05) {
        continue;
      }
      world.scan_fast(Vec2d(x, y), 0.0, angles.data(), 360, 5.0, -1, out);
      for (int k = 0; k < 360; ++k) {
        const RayHit h =
            world.cast(Vec2d(x, y), vpf::unit(angles[static_cast<std::size_t>(k)]), 5.0);
        const double fast = range[static_cast<std::size_t>(k)];
        if (std::isinf(h.range)) {
          EXPECT_TRUE(std::isinf(fast) || fast > 5.0 - 1e-4) << x << " " << y << " " << k;
        } else {
          EXPECT_NEAR(fast, h.range, 2e-4) << x << " " << y << " " << k;
        }
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 20000);
}

TEST(MapRenderTest, PicturesDrawTheImageUnderTheTracedGeometryOrTheGeometryAlone) {
  const Scenario sc = load_scenario("plant_map");
  FieldOptions o;
  o.cell_m = 0.5;
  const std::string with = render_field_svg(sc, 0, 0.0, o);
  EXPECT_NE(with.find("<image"), std::string::npos);
  EXPECT_NE(with.find("data:image/png;base64,"), std::string::npos);
  EXPECT_NE(with.find("fill-rule=\"evenodd\""), std::string::npos);
  const Scenario bare = load_scenario("plant_map", {{"map.draw_image", "false"}});
  const std::string without = render_field_svg(bare, 0, 0.0, o);
  EXPECT_EQ(without.find("<image"), std::string::npos);
  EXPECT_NE(without.find("fill-rule=\"evenodd\""), std::string::npos);
  // the field skips the inside of the map's obstacles (the machine block, 19.5..22.5 x
  // 8.5..11.5), which its segments alone, having no inside, would not
  int inside = 0;
  for (const FieldSample& f : command_field(sc, 0, 0.0, o)) {
    if (f.p.x() > 20 && f.p.x() < 22 && f.p.y() > 9 && f.p.y() < 11) {
      EXPECT_FALSE(f.free) << f.p.x() << " " << f.p.y();
      ++inside;
    }
  }
  EXPECT_GT(inside, 0);
}

}  // namespace
}  // namespace vpf::sim
