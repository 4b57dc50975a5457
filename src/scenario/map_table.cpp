// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
/// @file
/// The [map] table (issue #22): a map_server YAML + image, a bare image with its resolution and
/// origin, or an SVG plan; paths relative to the scenario file. The files are read once, hashed
/// (SHA-256, into the canonical text) and traced here; a problem with a file is reported at the
/// scenario key that names it, followed by the file (and its line and key).

#include <cmath>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include <vpf/sim/scenario.hpp>

#include "map/map_files.hpp"
#include "map/map_query.hpp"
#include "map/svg.hpp"
#include "map/trace.hpp"
#include "scenario/builder.hpp"

namespace vpf::sim::loader {

namespace {

constexpr std::uint64_t kMaxMapFileBytes = 512ull << 20;
constexpr std::uint64_t kMaxYamlBytes = 1u << 20;

std::string file_of(const Ctx& ctx, const std::string& rel) {
  const fs::path base = fs::path(ctx.file).parent_path();
  return (base / fs::path(rel)).lexically_normal().string();
}

// a key the TOML must not set because the YAML does
void yaml_owned(Tab& t, const char* key) {
  t.forbid(key, std::string("set by the map_server YAML file; remove it here"));
}

// an optional sha256 key must match the bytes read (the canonical text carries them)
void check_hash(Tab& t, const char* key, const std::string& actual, const std::string& file) {
  if (auto h = t.get(key)) {
    const std::string want = h->string();
    h->require(want == actual, "the bytes of '" + file + "' have SHA-256 " + actual + ", not " +
                                   want + " (the map file changed)");
  }
}

}  // namespace

void Builder::read_map(Tab& top) {
  auto it = top.get("map");
  if (!it) {
    return;
  }
  Tab t(ctx, it->table(), "map");
  MapSpec& m = sc.map;
  const std::optional<Item> yaml = t.get("yaml");
  const std::optional<Item> image = t.get("image");
  const std::optional<Item> svg = t.get("svg");
  const int given = (yaml ? 1 : 0) + (image ? 1 : 0) + (svg ? 1 : 0);
  if (given != 1) {
    t.fail_here("needs exactly one of yaml, image or svg (got " + std::to_string(given) + ")");
  }
  const Item& src = yaml ? *yaml : image ? *image : *svg;
  m.path = src.string();
  src.require(!m.path.empty(), "must name a file");
  const std::string file = file_of(ctx, m.path);
  if (auto u = t.get("unknown")) {
    m.unknown_occupied = u->choice({"occupied", "free"}) == 0;
  }
  m.draw_image = t.boolean("draw_image", true);
  std::optional<Item> tol = t.get("tolerance");
  try {
    const std::string bytes = map::read_bytes(file, yaml ? kMaxYamlBytes : kMaxMapFileBytes);
    m.sha256 = map::sha256_hex(bytes);
    check_hash(t, "sha256", m.sha256, file);
    if (svg) {
      m.kind = MapSpec::Kind::kSvg;
      m.scale = positive(t.need("scale"));
      if (auto o = t.get("offset")) {
        m.svg_offset = o->vec2();
      }
      if (auto f = t.get("flatten")) {
        m.flatten = positive(*f);
        f->require(m.flatten <= 1, "must be <= 1 m");
      }
      m.data = map::load_svg(bytes, file, m);
    } else {
      std::string image_file = file;
      std::string image_bytes = bytes;
      if (yaml) {
        m.kind = MapSpec::Kind::kYaml;
        for (const char* k : {"resolution", "origin", "yaw_deg", "negate", "occupied_thresh",
                              "free_thresh", "mode"}) {
          yaml_owned(t, k);
        }
        const map::MapYaml y = map::parse_map_yaml(bytes, file);
        m.image = y.image;
        m.resolution = *y.resolution;
        m.origin = Pose2d{(*y.origin)[0], (*y.origin)[1], (*y.origin)[2]};
        m.negate = y.negate != 0;
        m.occupied_thresh = y.occupied_thresh;
        m.free_thresh = y.free_thresh;
        m.mode = y.mode == "scale" ? MapSpec::Mode::kScale
                 : y.mode == "raw" ? MapSpec::Mode::kRaw
                                   : MapSpec::Mode::kTrinary;
        image_file = (fs::path(file).parent_path() / fs::path(m.image)).lexically_normal().string();
        image_bytes = map::read_bytes(image_file, kMaxMapFileBytes);
        m.image_sha256 = map::sha256_hex(image_bytes);
        check_hash(t, "image_sha256", m.image_sha256, image_file);
      } else {
        m.kind = MapSpec::Kind::kImage;
        const Item r = t.need("resolution");
        m.resolution = positive(r);
        r.require(m.resolution >= map::kMinResolution && m.resolution <= 100,
                  "must be in [0.006, 100] m per cell (above Box2D's 5 mm slop), got " +
                      fmt(m.resolution));
        const Vec2d o = t.need("origin").vec2();
        double yaw = 0;
        if (auto y = t.get("yaw_deg")) {
          yaw = y->number();
          y->require(std::fabs(yaw) <= 360, "must be in [-360, 360] degrees");
        }
        m.origin = Pose2d{o.x(), o.y(), yaw * kDegToRad};
        m.negate = t.boolean("negate", false);
        const auto unit = [&](const char* key, double& out) {
          if (auto v = t.get(key)) {
            out = non_negative(*v);
            v->require(out <= 1, "must be in [0, 1], got " + fmt(out));
          }
        };
        unit("occupied_thresh", m.occupied_thresh);
        unit("free_thresh", m.free_thresh);
        if (!(m.free_thresh < m.occupied_thresh)) {
          t.need(t.has("free_thresh") ? "free_thresh" : "occupied_thresh")
              .fail("free_thresh must be below occupied_thresh");
        }
        if (auto md = t.get("mode")) {
          const std::size_t k = md->choice({"trinary", "scale", "raw"});
          m.mode = k == 0   ? MapSpec::Mode::kTrinary
                   : k == 1 ? MapSpec::Mode::kScale
                            : MapSpec::Mode::kRaw;
        }
      }
      m.tolerance = 0.5 * m.resolution;
      if (tol) {
        m.tolerance = non_negative(*tol);
        tol->require(m.tolerance <= m.resolution, "must be at most the resolution (" +
                                                      fmt(m.resolution) + " m), got " +
                                                      fmt(m.tolerance) + " m");
      }
      const map::GrayImage img = map::decode_image(image_bytes, image_file);
      m.data = map::build_grid_map(img, m, sc.world_min, sc.world_max);
    }
  } catch (const map::MapError& e) {
    src.fail(e.what());
  }
  if (svg && tol) {
    tol->fail("svg plans are not simplified (use flatten for curves)");
  }
  map_query = std::make_shared<map::MapQuery>(*m.data);
  t.finish();
}

}  // namespace vpf::sim::loader
