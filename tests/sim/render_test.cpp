// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include <gtest/gtest.h>

#include <vpf/sim/render.hpp>

#include "render/svg.hpp"

#include <unistd.h>

namespace vpf::sim {
namespace {

namespace fs = std::filesystem;
constexpr double kPiD = 3.141592653589793;

// ---- helpers --------------------------------------------------------------------------------

/// A scratch directory for this process, removed at exit unless VPF_KEEP_TEST_FILES is set
/// (then the SVG, PNG and HTML files stay for inspection).
class TempDir {
 public:
  TempDir() : path_(fs::temp_directory_path() / ("vpf_render_test_" + std::to_string(::getpid()))) {
    fs::create_directories(path_);
  }

  ~TempDir() {
    if (std::getenv("VPF_KEEP_TEST_FILES") == nullptr) {
      std::error_code ec;
      fs::remove_all(path_, ec);
    }
  }

  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  [[nodiscard]] const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

fs::path temp_dir() {
  static const TempDir dir;
  return dir.path();
}

fs::path write_file(const std::string& name, const std::string& content) {
  fs::path p = temp_dir() / name;
  std::ofstream(p, std::ios::binary) << content;
  return p;
}

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Runs a shell command; its exit code and stderr.
int run(const std::string& cmd, std::string& err) {
  const fs::path e = temp_dir() / "stderr.txt";
  const int rc = std::system((cmd + " 2> '" + e.string() + "'").c_str());
  err = read_file(e);
  return rc;
}

/// The document parses as XML with libxml2 (xmllint), without any error or warning.
::testing::AssertionResult valid_xml(const std::string& doc, const std::string& name) {
  const fs::path p = write_file(name, doc);
  std::string err;
  const int rc = run("xmllint --noout '" + p.string() + "'", err);
  if (rc != 0 || !err.empty()) {
    return ::testing::AssertionFailure() << name << ": xmllint rc " << rc << ": " << err;
  }
  return ::testing::AssertionSuccess();
}

/// libxml2's HTML parser accepts the document. It predates HTML5 and reports inline SVG
/// elements as unknown tags ("Tag svg invalid"); those and only those are tolerated.
::testing::AssertionResult valid_html(const std::string& doc, const std::string& name) {
  const fs::path p = write_file(name, doc);
  std::string err;
  const int rc = run("xmllint --html --noout '" + p.string() + "'", err);
  if (rc != 0) {
    return ::testing::AssertionFailure() << name << ": xmllint --html rc " << rc << ": " << err;
  }
  std::istringstream lines(err);
  std::string line;
  static const std::vector<std::string> svg_tags = {
      "svg",  "g",     "path", "circle",         "line", "rect",
      "text", "title", "defs", "linearGradient", "stop"};
  while (std::getline(lines, line)) {
    const auto k = line.find("HTML parser error : ");
    if (k == std::string::npos) {
      continue;  // context lines of the message above
    }
    bool tolerated = false;
    for (const auto& t : svg_tags) {
      tolerated = tolerated || line.find("Tag " + t + " invalid") != std::string::npos;
    }
    if (!tolerated) {
      return ::testing::AssertionFailure() << name << ": " << err;
    }
  }
  return ::testing::AssertionSuccess();
}

/// Pixel counts of a rasterized SVG: all non-white pixels, and pixels within distance 60
/// (RGB, 0-255) of each target colour.
struct Pixels {
  long total = 0;
  long non_white = 0;
  std::vector<long> near;
};

/// PNG decoder with the Python standard library only (zlib + struct), run via std::system.
constexpr const char* kPngCounter = R"PY(
import sys, zlib, struct
data = open(sys.argv[1], 'rb').read()
assert data[:8] == b'\x89PNG\r\n\x1a\n', 'not a PNG'
pos, idat = 8, b''
while pos < len(data):
    n, = struct.unpack('>I', data[pos:pos + 4])
    kind, body = data[pos + 4:pos + 8], data[pos + 8:pos + 8 + n]
    pos += 12 + n
    if kind == b'IHDR':
        w, h, depth, ctype, _, _, interlace = struct.unpack('>IIBBBBB', body)
        assert depth == 8 and interlace == 0 and ctype in (2, 6), 'unsupported PNG'
    elif kind == b'IDAT':
        idat += body
raw = zlib.decompress(idat)
bpp = 4 if ctype == 6 else 3
stride = w * bpp
targets = [tuple(int(c[i:i + 2], 16) for i in (0, 2, 4)) for c in sys.argv[2:]]
near = [0] * len(targets)
prev = bytearray(stride)
nonwhite = 0
i = 0
for y in range(h):
    f = raw[i]
    i += 1
    line = bytearray(raw[i:i + stride])
    i += stride
    if f == 1:
        for x in range(bpp, stride):
            line[x] = (line[x] + line[x - bpp]) & 255
    elif f == 2:
        for x in range(stride):
            line[x] = (line[x] + prev[x]) & 255
    elif f == 3:
        for x in range(stride):
            a = line[x - bpp] if x >= bpp else 0
            line[x] = (line[x] + ((a + prev[x]) >> 1)) & 255
    elif f == 4:
        for x in range(stride):
            a = line[x - bpp] if x >= bpp else 0
            b = prev[x]
            c = prev[x - bpp] if x >= bpp else 0
            p = a + b - c
            pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
            line[x] = (line[x] + (a if pa <= pb and pa <= pc else (b if pb <= pc else c))) & 255
    for x in range(0, stride, bpp):
        r, g, b = line[x], line[x + 1], line[x + 2]
        if bpp == 4 and line[x + 3] < 128:
            continue
        if r < 240 or g < 240 or b < 240:
            nonwhite += 1
            for k, (tr, tg, tb) in enumerate(targets):
                if (r - tr) ** 2 + (g - tg) ** 2 + (b - tb) ** 2 < 3600:
                    near[k] += 1
    prev = line
print(w * h, nonwhite, *near)
)PY";

::testing::AssertionResult rasterize(const std::string& svg_doc, const std::string& name,
                                     const std::vector<std::string>& colours, Pixels& px) {
  const fs::path svgp = write_file(name + ".svg", svg_doc);
  const fs::path png = temp_dir() / (name + ".png");
  std::string err;
  int rc = run("rsvg-convert -z 0.5 -f png -o '" + png.string() + "' '" + svgp.string() + "'", err);
  if (rc != 0) {
    return ::testing::AssertionFailure() << name << ": rsvg-convert rc " << rc << ": " << err;
  }
  const fs::path script = write_file("count_pixels.py", kPngCounter);
  std::string cmd = "python3 '" + script.string() + "' '" + png.string() + "'";
  for (const auto& c : colours) {
    cmd += " " + c.substr(1);
  }
  const fs::path out = temp_dir() / (name + ".counts");
  rc = run(cmd + " > '" + out.string() + "'", err);
  if (rc != 0) {
    return ::testing::AssertionFailure() << name << ": pixel count failed: " << err;
  }
  std::istringstream in(read_file(out));
  px = {};
  in >> px.total >> px.non_white;
  for (std::size_t k = 0; k < colours.size(); ++k) {
    long n = -1;
    in >> n;
    px.near.push_back(n);
  }
  if (!in || px.total <= 0) {
    return ::testing::AssertionFailure() << name << ": unreadable pixel counts";
  }
  return ::testing::AssertionSuccess();
}

std::size_t count(const std::string& s, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t k = s.find(what); k != std::string::npos; k = s.find(what, k + 1)) {
    ++n;
  }
  return n;
}

// ---- fixtures -------------------------------------------------------------------------------

Shape box(double x0, double y0, double x1, double y1) {
  Shape s;
  s.kind = Shape::Kind::kBox;
  s.center = Vec2d(0.5 * (x0 + x1), 0.5 * (y0 + y1));
  s.half_extents = Vec2d(0.5 * (x1 - x0), 0.5 * (y1 - y0));
  return s;
}

/// The lab of method.md §5.2, reduced to a leader and one follower.
Scenario lab() {
  Scenario sc;
  sc.name = "lab_test";
  sc.description = "A leader and a follower cross a 1.0 m gap";
  sc.world_min = Vec2d(0, 0);
  sc.world_max = Vec2d(8, 5);
  sc.stations.push_back({"E1", box(3.5, 0.0, 4.5, 2.0), {Vec2d(4.0, 0.0)}});
  sc.stations.push_back({"E2", box(3.5, 3.0, 4.5, 5.0), {}});
  sc.stations[0].delivery_points = {Vec2d(4.9, 1.0)};
  sc.obstacles.push_back({"P1", box(6.0, 0.3, 7.0, 1.2)});
  RobotSpec l;
  l.name = "L";
  l.role = RobotSpec::Role::kLeader;
  l.start = Pose2d{1.8, 2.5, 0};
  l.has_goal = true;
  l.goal = Vec2d(6.8, 2.5);
  l.station = "E1";
  RobotSpec f;
  f.name = "F1";
  f.role = RobotSpec::Role::kFollower;
  f.leader = "L";
  f.start = Pose2d{0.8, 2.5, 0};
  f.slot_range = 1.0;
  f.slot_bearing = kPiD;
  f.params.v_max = 0.5;
  sc.robots = {l, f};
  return sc;
}

/// A synthetic run: the leader drives straight through the gap, the follower 1 m behind;
/// the leader circulates between 10 and 20 s and the follower touches E2 at 30 s.
std::vector<TrajectorySample> synthetic_run(const Scenario& sc, bool with_events = true) {
  std::vector<TrajectorySample> out;
  for (int k = 0; k <= 500; ++k) {
    const double t = 0.1 * k;
    for (int i = 0; i < 2; ++i) {
      TrajectorySample s;
      s.time_s = t;
      s.robot = i;
      const double x = std::min(sc.robots[0].start.x + 0.1 * t, 6.8) - (i == 1 ? 1.0 : 0.0);
      s.x_m = x;
      s.y_m = 2.5 + 0.2 * std::sin(0.3 * t) * (i == 1 ? -1 : 1);
      s.theta_rad = 0.06 * std::cos(0.3 * t);
      s.v_mps = 0.1;
      s.mode = i == 0 ? "free" : "follow";
      s.status = "ok";
      s.clearance_m = 0.3;
      if (with_events && i == 0 && t >= 10 && t <= 20) {
        s.mode = "circulate";
      }
      if (with_events && i == 1 && t >= 30 && t <= 30.3) {
        s.clearance_m = -0.02;
      }
      out.push_back(s);
    }
  }
  return out;
}

std::vector<RobotResult> results() {
  RobotResult a;
  a.robot = 0;
  a.name = "L";
  a.role = "leader";
  a.outcome = "success";
  a.time_s = 50;
  a.path_length_m = 5.0;
  a.min_clearance_static_m = 0.3;
  a.min_clearance_robot_m = 0.5;
  a.pallets_delivered = 1;
  a.circulation_episodes = 1;
  RobotResult b = a;
  b.robot = 1;
  b.name = "F1";
  b.role = "follower";
  b.outcome = "collision";
  b.collisions = 1;
  b.pallets_delivered = 0;
  b.circulation_episodes = 0;
  return {a, b};
}

// ---- the SVG writer ---------------------------------------------------------------------------

TEST(RenderSvgTest, NumbersAreFixedTrimmedAndLocaleFree) {
  EXPECT_EQ(svg::num(1.23456, 3), "1.235");
  EXPECT_EQ(svg::num(2.0, 2), "2");
  EXPECT_EQ(svg::num(-0.0001, 2), "0");
  EXPECT_EQ(svg::num(-12.5, 1), "-12.5");
  EXPECT_EQ(svg::num(1e6, 2), "1000000");
  EXPECT_EQ(svg::num(std::nan(""), 2), "0");
  EXPECT_EQ(svg::num(1.0 / 0.0, 2), "0");
}

TEST(RenderSvgTest, EscapesMarkupAndDropsControlCharacters) {
  EXPECT_EQ(svg::escape("a<b & \"c\" 'd'>"), "a&lt;b &amp; &quot;c&quot; &apos;d&apos;&gt;");
  EXPECT_EQ(svg::escape(std::string("x\x01y\tz")), "xy\tz");
  EXPECT_EQ(svg::escape("Γ m²"), "Γ m²");
}

TEST(RenderSvgTest, ColourMapsAreColourBlindSafeAndClamped) {
  EXPECT_EQ(svg::hex(svg::viridis(0)), "#440154");
  EXPECT_EQ(svg::hex(svg::viridis(1)), "#fde725");
  EXPECT_EQ(svg::hex(svg::viridis(-5)), "#440154");
  EXPECT_EQ(svg::palette(0), "#0072b2");
  EXPECT_EQ(svg::palette(7), svg::palette(0));
}

// ---- trajectories ---------------------------------------------------------------------------

TEST(RenderTrajectoriesTest, IsValidDeterministicSvgWithTitleLegendAndNames) {
  const Scenario sc = lab();
  RenderOptions o;
  o.seed = 7;
  const std::string a = render_trajectories_svg(sc, synthetic_run(sc), results(), o);
  const std::string b = render_trajectories_svg(sc, synthetic_run(sc), results(), o);
  EXPECT_EQ(a, b);
  EXPECT_TRUE(valid_xml(a, "traj.svg"));
  EXPECT_NE(a.find("lab_test · seed 7 · failure (1 collision)"), std::string::npos);
  for (const char* s : {">E1<", ">E2<", ">P1<", "L · leader · to E1", "F1 · follower · follows L",
                        "collision at 50 s", "circulation (trap escape)", "1 m<"}) {
    EXPECT_NE(a.find(s), std::string::npos) << s;
  }
  // one end marker and one start footprint per robot, links at the snapshot instants
  EXPECT_NE(a.find("id=\"formation-links\""), std::string::npos);
  EXPECT_EQ(count(a, "stroke-dasharray=\"5 3\""), 3U + 1U);  // 3 snapshots + legend
}

TEST(RenderTrajectoriesTest, PathsAndFootprintsCoverPixelsInTheRobotsColours) {
  const Scenario sc = lab();
  const std::vector<std::string> colours = {svg::palette(0), svg::palette(1)};
  Pixels with, without;
  ASSERT_TRUE(
      rasterize(render_trajectories_svg(sc, synthetic_run(sc), results()), "with", colours, with));
  ASSERT_TRUE(rasterize(render_trajectories_svg(sc, {}, results()), "without", colours, without));
  // the legend alone has a few pixels of each colour; paths and footprints many more
  for (std::size_t k = 0; k < colours.size(); ++k) {
    EXPECT_GT(with.near[k], 500) << colours[k];
    EXPECT_GT(with.near[k], 4 * without.near[k] + 200) << colours[k];
  }
  EXPECT_GT(with.non_white, without.non_white + 5000);
  // the empty picture still shows the world (walls, stations, legend)
  EXPECT_GT(without.non_white, without.total / 50);
}

TEST(RenderTrajectoriesTest, MarksCollisionsAndCirculationOnlyWhereTheyHappen) {
  const Scenario sc = lab();
  const std::vector<std::string> colours = {"#e41a1c", "#f0e442"};
  Pixels ev, calm;
  RenderOptions o;
  o.legend = false;  // the legend shows both symbols regardless
  ASSERT_TRUE(rasterize(render_trajectories_svg(sc, synthetic_run(sc, true), results(), o),
                        "events", colours, ev));
  auto fine = results();
  fine[1].outcome = "success";  // no red outcome label either
  ASSERT_TRUE(rasterize(render_trajectories_svg(sc, synthetic_run(sc, false), fine, o), "calm",
                        colours, calm));
  EXPECT_GT(ev.near[0], 15);  // the collision star
  EXPECT_EQ(calm.near[0], 0);
  EXPECT_GT(ev.near[1], 80);  // the circulation highlight
  EXPECT_EQ(calm.near[1], 0);
}

TEST(RenderTrajectoriesTest, EscapesNamesAndIgnoresUnknownRobots) {
  Scenario sc = lab();
  sc.robots[0].name = "L<&>\"'";
  sc.robots[1].leader = sc.robots[0].name;
  sc.description = "quotes \" and <tags> & ampersands";
  sc.stations[1].name = "E&2";
  auto samples = synthetic_run(sc);
  TrajectorySample bogus = samples.front();
  bogus.robot = 9;
  samples.push_back(bogus);
  const std::string doc = render_trajectories_svg(sc, samples, {});
  EXPECT_TRUE(valid_xml(doc, "escaped.svg"));
  EXPECT_NE(doc.find("L&lt;&amp;&gt;&quot;&apos;"), std::string::npos);
}

TEST(RenderTrajectoriesTest, DrawsWorldEventsAsDashedOutlinesWithTimes) {
  Scenario sc = lab();
  WorldEvent ev;
  ev.time_s = 5;
  ev.kind = WorldEvent::Kind::kAppear;
  ev.obstacle = "X1";
  ev.shape = box(5.5, 3.5, 6.5, 4.5);
  sc.events.push_back(ev);
  const std::string doc = render_trajectories_svg(sc, synthetic_run(sc), results());
  EXPECT_TRUE(valid_xml(doc, "events.svg"));
  EXPECT_NE(doc.find("X1 (appears 5 s)"), std::string::npos);
  EXPECT_NE(doc.find("stroke-dasharray=\"6 4\""), std::string::npos);
}

TEST(RenderTrajectoriesTest, ManyRobotsGetAnOutcomeSummaryInsteadOfPerRobotLines) {
  Scenario sc;
  sc.name = "crowd";
  sc.world_min = Vec2d(0, 0);
  sc.world_max = Vec2d(40, 40);
  std::vector<TrajectorySample> samples;
  std::vector<RobotResult> res;
  for (int i = 0; i < 30; ++i) {
    RobotSpec r;
    r.name = "R" + std::to_string(i);
    r.start = Pose2d{2, 1.0 + i, 0};
    r.has_goal = true;
    r.goal = Vec2d(38, 1 + i);
    sc.robots.push_back(r);
    for (int k = 0; k <= 100; ++k) {
      TrajectorySample s;
      s.time_s = 0.5 * k;
      s.robot = i;
      s.x_m = 2 + 0.36 * k;
      s.y_m = 1 + i;
      s.mode = "free";
      s.clearance_m = 1;
      samples.push_back(s);
    }
    RobotResult rr;
    rr.robot = i;
    rr.name = r.name;
    rr.outcome = i < 27 ? "success" : "stuck";
    res.push_back(rr);
  }
  const std::string doc = render_trajectories_svg(sc, samples, res);
  EXPECT_TRUE(valid_xml(doc, "crowd.svg"));
  for (const char* s : {">30 robots<", ">27 success<", ">3 stuck<", "failure (3 stuck)"}) {
    EXPECT_NE(doc.find(s), std::string::npos) << s;
  }
  EXPECT_EQ(doc.find(">R5 · single"), std::string::npos);
  // animations stay bounded in size
  RenderOptions o;
  o.frame_interval_s = 0.01;
  EXPECT_LT(render_animation_html(sc, samples, res, o).size(), 30U * 1000U * 1000U);
}

// ---- animations -----------------------------------------------------------------------------

TEST(RenderAnimationTest, SmilSvgMovesEveryRobotThroughAllFrames) {
  const Scenario sc = lab();
  RenderOptions o;
  o.frame_interval_s = 0.5;
  const std::string doc = render_animation_svg(sc, synthetic_run(sc), results(), o);
  EXPECT_TRUE(valid_xml(doc, "anim.svg"));
  EXPECT_EQ(doc, render_animation_svg(sc, synthetic_run(sc), results(), o));
  EXPECT_EQ(count(doc, "type=\"translate\""), 2U);
  EXPECT_EQ(count(doc, "type=\"rotate\""), 2U);
  EXPECT_EQ(count(doc, "repeatCount=\"indefinite\""), 2U * 2U + 2U + 1U);  // + rings, bar
  // 50 s at 0.5 s per frame: 101 values per robot
  const auto k = doc.find("type=\"translate\" values=\"");
  ASSERT_NE(k, std::string::npos);
  const auto e = doc.find('"', k + 25);
  EXPECT_EQ(count(doc.substr(k, e - k), ";"), 100U);
  Pixels px;
  ASSERT_TRUE(rasterize(doc, "anim", {svg::palette(0)}, px));
  EXPECT_GT(px.near[0], 500);  // faint path and the robot at its first frame
}

TEST(RenderAnimationTest, RaysAreRecomputedFromThePoses) {
  const Scenario sc = lab();
  RenderOptions o;
  o.frame_interval_s = 5;
  o.rays = true;
  o.ray_stride = 30;  // 12 of 360 rays
  const std::string doc = render_animation_svg(sc, synthetic_run(sc), results(), o);
  EXPECT_TRUE(valid_xml(doc, "rays.svg"));
  const auto k = doc.find("attributeName=\"d\" values=\"");
  ASSERT_NE(k, std::string::npos);
  const std::string values = doc.substr(k, doc.find('"', k + 26) - k);
  EXPECT_EQ(count(values, ";"), 10U);        // 11 frames
  EXPECT_EQ(count(values, "M"), 11U * 12U);  // 12 rays per frame
}

TEST(RenderAnimationTest, HtmlIsSelfContainedAndParses) {
  const Scenario sc = lab();
  RenderOptions o;
  o.rays = true;
  o.frame_interval_s = 1;
  const std::string doc = render_animation_html(sc, synthetic_run(sc), results(), o);
  EXPECT_TRUE(valid_html(doc, "anim.html"));
  EXPECT_TRUE(valid_xml(doc, "anim.xhtml"));  // polyglot: the script sits in CDATA
  EXPECT_EQ(doc, render_animation_html(sc, synthetic_run(sc), results(), o));
  for (const char* s : {"id=\"slider\"", "id=\"play\"", "requestAnimationFrame", "\"rays\":[",
                        "\"name\":\"F1\"", "id=\"bot1\""}) {
    EXPECT_NE(doc.find(s), std::string::npos) << s;
  }
  // nothing is fetched: no external scripts, styles, images or links
  for (const char* s : {"src=", "<link", "href=\"http", "url(http", "@import"}) {
    EXPECT_EQ(doc.find(s), std::string::npos) << s;
  }
}

/// The page's script, run by node (when installed) against a minimal DOM stand-in: it must
/// start, advance with the animation clock, and follow the slider.
TEST(RenderAnimationTest, HtmlScriptPlaysAndFollowsTheSlider) {
  std::string err;
  if (run("node --version > /dev/null", err) != 0) {
    GTEST_SKIP() << "node not installed";
  }
  const Scenario sc = lab();
  RenderOptions o;
  o.frame_interval_s = 1;
  const std::string doc = render_animation_html(sc, synthetic_run(sc), results(), o);
  const auto a = doc.find("//<![CDATA[");
  const auto b = doc.find("//]]>");
  ASSERT_NE(a, std::string::npos);
  ASSERT_NE(b, std::string::npos);
  const std::string script = doc.substr(a + 11, b - a - 11);
  const std::string js = R"JS(
var els = {};
function el(id) {
  if (!els[id]) {
    els[id] = {attrs: {}, value: '0', checked: true, textContent: '', listeners: {},
               setAttribute: function (k, v) { this.attrs[k] = v; },
               addEventListener: function (t, f) { this.listeners[t] = f; }};
  }
  return els[id];
}
var document = {getElementById: el};
var pending = [];
var window = {requestAnimationFrame: function (f) { pending.push(f); }};
el('speed').value = '4';
)JS" + script + R"JS(
var t0 = els['bot0'].attrs.transform;
for (var k = 0, t = 0; k < 50; k++) { t += 100; pending.shift()(t); }
var t1 = els['bot0'].attrs.transform;
console.log(els['clock'].textContent);
console.log(t0 !== t1 ? 'moved' : 'still');
els['play'].listeners.click();
el('slider').value = '50';
els['slider'].listeners.input();
console.log(els['clock'].textContent);
console.log(els['label1'].attrs.y !== undefined ? 'label' : 'nolabel');
console.log(els['mode0'].textContent);
)JS";
  const fs::path p = write_file("anim_test.js", js);
  const fs::path out = temp_dir() / "anim_test.out";
  ASSERT_EQ(run("node '" + p.string() + "' > '" + out.string() + "'", err), 0) << err;
  // 49 frame intervals of 100 ms at 4x: 19.6 s of the run
  EXPECT_EQ(read_file(out), "19.0 s\nmoved\n50.0 s\nlabel\nfree\n");
}

// ---- the command field ----------------------------------------------------------------------

TEST(RenderFieldTest, PointsAtTheGoalInOpenSpaceAndTurnsAwayFromStations) {
  const Scenario sc = lab();
  FieldOptions o;
  o.cell_m = 0.25;
  const auto field = command_field(sc, 0, 0, o);
  ASSERT_FALSE(field.empty());
  const Vec2d goal = sc.robots[0].goal;
  const double vmax = sc.robots[0].params.v_max;
  int open = 0, blocked = 0, deflected = 0, inside = 0;
  for (const auto& s : field) {
    const bool in_station = s.p.x() > 3.5 - 0.25 && s.p.x() < 4.5 + 0.25 &&
                            (s.p.y() < 2.0 + 0.25 || s.p.y() > 3.0 - 0.25);
    if (in_station) {
      EXPECT_FALSE(s.free) << s.p.transpose();
      ++inside;
    }
    if (!s.free) {
      continue;
    }
    const Vec2d d = goal - s.p;
    const double bearing = std::atan2(d.y(), d.x());
    // far from everything: straight at the goal at full speed
    const bool clear = s.p.x() > 1.3 && s.p.x() < 2.4 && std::abs(s.p.y() - 2.5) < 0.3;
    if (clear) {
      EXPECT_NEAR(vpf::wrap(s.heading - bearing), 0, 0.05) << s.p.transpose();
      EXPECT_NEAR(s.v, vmax, 0.02 * vmax) << s.p.transpose();
      ++open;
    }
    // just in front of E1's west face, with the goal behind the station: the field bends
    if (s.p.x() > 2.8 && s.p.x() < 3.2 && s.p.y() > 0.4 && s.p.y() < 1.6) {
      ++blocked;
      if (std::abs(vpf::wrap(s.heading - bearing)) > 0.2 || s.v < 0.5 * vmax) {
        ++deflected;
      }
    }
    EXPECT_LE(s.v, vmax + 1e-12);
    EXPECT_GE(s.v, 0);
  }
  EXPECT_GT(open, 0);
  EXPECT_GT(inside, 0);
  ASSERT_GT(blocked, 0);
  EXPECT_EQ(deflected, blocked);
  EXPECT_THROW(command_field(sc, 5, 0, o), std::invalid_argument);
}

TEST(RenderFieldTest, FollowerUsesItsLeadersGoalAndSvgShowsColouredArrows) {
  const Scenario sc = lab();
  FieldOptions o;
  o.cell_m = 0.4;
  EXPECT_NO_THROW(command_field(sc, 1, 0, o));
  const std::string doc = render_field_svg(sc, 0, 0, o);
  EXPECT_TRUE(valid_xml(doc, "field.svg"));
  EXPECT_EQ(doc, render_field_svg(sc, 0, 0, o));
  EXPECT_NE(doc.find("commanded speed v [m/s]"), std::string::npos);
  EXPECT_NE(doc.find("stops turning"), std::string::npos);
  // full-speed arrows have the top colour of the map
  Pixels px;
  ASSERT_TRUE(rasterize(doc, "field", {svg::hex(svg::viridis(0.82))}, px));
  EXPECT_GT(px.near[0], 300);
}

TEST(RenderFieldTest, AppliesWorldEventsUpToTheTime) {
  Scenario sc = lab();
  WorldEvent ev;
  ev.time_s = 5;
  ev.kind = WorldEvent::Kind::kAppear;
  ev.obstacle = "X1";
  ev.shape = box(1.9, 1.5, 2.9, 3.5);
  sc.events.push_back(ev);
  FieldOptions o;
  o.cell_m = 0.5;
  auto blocked_at = [&](double t) {
    int n = 0;
    for (const auto& s : command_field(sc, 0, t, o)) {
      n += s.free ? 0 : 1;
    }
    return n;
  };
  EXPECT_GT(blocked_at(6), blocked_at(4));
  EXPECT_NE(render_field_svg(sc, 0, 6, o).find(">X1<"), std::string::npos);
}

// ---- elementary flows -----------------------------------------------------------------------

TEST(RenderFlowTest, UnknownFlowNamesTheValidOnes) {
  try {
    (void)render_flow_svg("uniform+swirl");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("swirl"), std::string::npos);
    EXPECT_NE(m.find("source|sink|vortex|spiral|doublet|uniform"), std::string::npos);
  }
  EXPECT_THROW(parse_flow(""), std::invalid_argument);
  EXPECT_THROW(parse_flow("source+"), std::invalid_argument);
}

TEST(RenderFlowTest, ElementsReproduceTheClassicalStagnationPoints) {
  const FlowOptions o;
  // Rankine half body: stagnation at q/(2 pi U) = 1 m upstream of the source
  EXPECT_LT(flow_velocity(parse_flow("uniform+source", o), Vec2d(-1, 0)).norm(), 1e-12);
  // flow past a cylinder of radius 1: stagnation fore and aft, 2U on the shoulders
  const auto cyl = parse_flow("uniform+doublet", o);
  EXPECT_LT(flow_velocity(cyl, Vec2d(-1, 0)).norm(), 1e-12);
  EXPECT_LT(flow_velocity(cyl, Vec2d(1, 0)).norm(), 1e-12);
  EXPECT_NEAR(flow_velocity(cyl, Vec2d(0, 1)).x(), 2.0, 1e-12);
  // Rankine oval: source upstream, sink downstream
  const auto oval = parse_flow("uniform+source+sink", o);
  ASSERT_EQ(oval.size(), 3U);
  EXPECT_LT(oval[1].center.x(), 0);
  EXPECT_GT(oval[2].center.x(), 0);
  // the spiral is a source and a vortex at one point: 45 degree streamlines here
  const Vec2d u = flow_velocity(parse_flow("spiral", o), Vec2d(1, 0));
  EXPECT_NEAR(u.x(), 1.0, 1e-12);
  EXPECT_NEAR(u.y(), 1.0, 1e-12);
}

TEST(RenderFlowTest, EveryPaperFlowRendersAsStreamlines) {
  for (const char* f :
       {"source", "sink", "vortex", "spiral", "doublet", "uniform", "uniform+source",
        "uniform+spiral", "uniform+doublet", "uniform+source+sink"}) {
    SCOPED_TRACE(f);
    FlowOptions o;
    o.spacing = 0.4;
    const std::string doc = render_flow_svg(f, o);
    EXPECT_TRUE(valid_xml(doc, std::string(f) + ".svg"));
    EXPECT_EQ(doc, render_flow_svg(f, o));
    EXPECT_GT(count(doc, "<path d=\"M"), 40U);
    // rasterize the paper's three (Figs 1-3) and the oval: the streamlines cover the plot
    const std::string name = f;
    if (name == "spiral" || name == "uniform" || name == "uniform+source+sink" ||
        name == "uniform+doublet") {
      Pixels px;
      ASSERT_TRUE(rasterize(doc, "flow_" + name, {}, px));
      EXPECT_GT(px.non_white, px.total / 25);
    }
  }
  // stagnation markers: two for the cylinder, one for the half body, none for a vortex
  const std::string mark = "fill=\"#e41a1c\" stroke=\"#000000\" stroke-width=\"1.5\"";
  EXPECT_EQ(count(render_flow_svg("uniform+doublet"), mark), 2U + 1U);  // + legend
  EXPECT_EQ(count(render_flow_svg("uniform+source"), mark), 1U + 1U);
  EXPECT_EQ(count(render_flow_svg("vortex"), mark), 0U + 1U);
}

// ---- CSV input ------------------------------------------------------------------------------

constexpr const char* kHeader =
    "time_s,robot,x_m,y_m,theta_rad,v_mps,omega_radps,mode,status,clearance_m,"
    "formation_error_m,formation_error_rad\n";

TEST(RenderCsvTest, ReadsTrajectoriesAsVpfsimWritesThem) {
  const fs::path p = write_file("traj.csv", std::string(kHeader) +
                                                "0,0,1.5,2.5,0,0.4,-0.1,free,ok,0.3,0,0\n"
                                                "0.1,1,1,2,3.1,0.5,0,follow,ok,inf,0.01,-0.02\r\n");
  const auto s = read_trajectory_csv(p.string());
  ASSERT_EQ(s.size(), 2U);
  EXPECT_EQ(s[0].robot, 0);
  EXPECT_DOUBLE_EQ(s[0].x_m, 1.5);
  EXPECT_DOUBLE_EQ(s[0].omega_radps, -0.1);
  EXPECT_EQ(s[0].mode, "free");
  EXPECT_EQ(s[1].status, "ok");
  EXPECT_TRUE(std::isinf(s[1].clearance_m));
  EXPECT_DOUBLE_EQ(s[1].formation_error_rad, -0.02);
  EXPECT_EQ(s[1].target, -1);
}

TEST(RenderCsvTest, RejectsBadFilesWithPathAndLine) {
  auto message = [](const std::string& name, const std::string& content) {
    const fs::path p = write_file(name, content);
    try {
      (void)read_trajectory_csv(p.string());
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  const std::string dir = temp_dir().string();
  EXPECT_EQ(message("h.csv", "time,robot\n0,0\n").rfind(dir + "/h.csv:1: unexpected header", 0),
            0U);
  EXPECT_NE(message("n.csv", std::string(kHeader) + "0,0,1,2,0,0,0,free,ok,0,0,0\n"
                                                    "0.1,0,x,2,0,0,0,free,ok,0,0,0\n")
                .find("n.csv:3: column x_m: not a number: 'x'"),
            std::string::npos);
  EXPECT_NE(message("c.csv", std::string(kHeader) + "0,0,1,2\n").find("c.csv:2: expected 12"),
            std::string::npos);
  EXPECT_NE(message("r.csv", std::string(kHeader) + "0,-1,1,2,0,0,0,free,ok,0,0,0\n")
                .find("r.csv:2: column robot"),
            std::string::npos);
  EXPECT_NE(message("missing_dir/none.csv", "").find(":0: cannot open"), std::string::npos);
}

TEST(RenderCsvTest, ReadsTheRowsOfOneSeedFromRobotsCsv) {
  const fs::path p = write_file(
      "robots.csv",
      "seed,robot,name,role,outcome,time_s,path_length_m,min_clearance_static_m,"
      "min_clearance_robot_m,collisions,formation_rms_l_m,formation_max_l_m,"
      "formation_rms_psi_rad,formation_max_psi_rad,circulation_episodes,pallets_delivered\n"
      "0,0,L,leader,success,40,5,0.2,0.6,0,0,0,0,0,1,1\n"
      "1,0,L,leader,stuck,200,3,0.1,0.6,0,0,0,0,0,2,0\n"
      "1,1,F1,follower,crashed,,,,,,,,,,,\n");
  const auto r = read_robots_csv(p.string(), 1);
  ASSERT_EQ(r.size(), 2U);
  EXPECT_EQ(r[0].outcome, "stuck");
  EXPECT_EQ(r[0].circulation_episodes, 2);
  EXPECT_EQ(r[1].name, "F1");
  EXPECT_EQ(r[1].outcome, "crashed");
  EXPECT_EQ(read_robots_csv(p.string(), 0).size(), 1U);
}

TEST(RenderCsvTest, ReadsRobotsCsvWithTheWaitingColumnsOfIssue8) {
  // the header of issue #8, before issue #17 appended longest_still_s
  const std::string header8(kRobotsCsvHeader.substr(0, kRobotsCsvHeader.rfind(',')));
  const fs::path p = write_file("robots8.csv", header8 +
                                                   "\n0,0,A,single,timeout,200,3,0.4,0.6,0,0,0,0,0,"
                                                   "0,0,180.5,1\n"
                                                   "0,1,F1,follower,crashed,,,,,,,,,,,,,\n");
  const auto r = read_robots_csv(p.string(), 0);
  ASSERT_EQ(r.size(), 2U);
  EXPECT_DOUBLE_EQ(r[0].waiting_time_s, 180.5);
  EXPECT_TRUE(r[0].blocked);
  EXPECT_FALSE(r[1].blocked);
  // 16 columns under the 18-column header are a broken file, not an old one
  const fs::path q =
      write_file("robots8_short.csv", header8 + "\n0,0,A,single,success,1,1,1,1,0,0,0,0,0,0,1\n");
  EXPECT_THROW((void)read_robots_csv(q.string(), 0), std::runtime_error);
}

TEST(RenderCsvTest, ReadsTheLongestStillnessOfIssue17) {
  const std::string header = std::string(kRobotsCsvHeader) + "\n";
  const fs::path p = write_file(
      "robots17.csv", header + "0,0,A,single,success,20,3,0.4,0.6,0,0,0,0,0,1,1,0.5,0,12.5\n");
  const auto r = read_robots_csv(p.string(), 0);
  ASSERT_EQ(r.size(), 1U);
  EXPECT_DOUBLE_EQ(r[0].longest_still_s, 12.5);
  EXPECT_EQ(r[0].circulation_episodes, 1);
  // 18 columns under the 19-column header are a broken file, not an old one
  const fs::path q = write_file("robots17_short.csv",
                                header + "0,0,A,single,success,20,3,0.4,0.6,0,0,0,0,0,1,1,0.5,0\n");
  EXPECT_THROW((void)read_robots_csv(q.string(), 0), std::runtime_error);
}

}  // namespace
}  // namespace vpf::sim
