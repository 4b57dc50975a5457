// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#include "world/world.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <box2d/box2d.h>

#include "map/map_query.hpp"
#include "world/shape_rules.hpp"

namespace vpf::sim {

namespace {

// fixture user data: 0 = static geometry, i + 1 = robot i
constexpr std::uintptr_t kStaticTag = 0;

bool finite2(const Vec2d& v) noexcept {
  return std::isfinite(v.x()) && std::isfinite(v.y());
}

b2Vec2 to_b2(const Vec2d& v) {
  if (!finite2(v)) {
    throw std::invalid_argument("world: non-finite coordinate handed to Box2D");
  }
  return b2Vec2(static_cast<float>(v.x()), static_cast<float>(v.y()));
}

float to_f(double x) {
  if (!std::isfinite(x)) {
    throw std::invalid_argument("world: non-finite value handed to Box2D");
  }
  return static_cast<float>(x);
}

class ClosestHit final : public b2RayCastCallback {
 public:
  explicit ClosestHit(std::uintptr_t ignore) : ignore_(ignore) {}

  float ReportFixture(b2Fixture* fixture, const b2Vec2& point, const b2Vec2& normal,
                      float fraction) override {
    (void)normal;
    const std::uintptr_t tag = fixture->GetUserData().pointer;
    if (tag == ignore_) {
      return -1.0f;  // own body: filter
    }
    // hits arrive in broad-phase order: clip to this one and keep looking (dependencies §2.2)
    found = true;
    best_fraction = fraction;
    best_tag = tag;
    best_point = point;
    return fraction;
  }

  bool found = false;
  float best_fraction = 1.0f;
  std::uintptr_t best_tag = kStaticTag;
  b2Vec2 best_point{0.0f, 0.0f};

 private:
  std::uintptr_t ignore_;
};

}  // namespace

World::World(const Scenario& scenario, const std::vector<Obstacle>& extra)
    : world_(std::make_unique<b2World>(b2Vec2(0.0f, 0.0f))) {
  // boundary walls: a closed chain (two-sided for rays) and four segments for clearance
  if (scenario.boundary_walls) {
    const Vec2d lo = scenario.world_min;
    const Vec2d hi = scenario.world_max;
    // the loader's rule (shape_rules.hpp), checked again: CreateLoop would assert
    if (const std::string problem = world_bounds_problem(lo, hi); !problem.empty()) {
      throw std::invalid_argument("world: " + problem);
    }
    const Vec2d corners[4] = {lo, Vec2d(hi.x(), lo.y()), hi, Vec2d(lo.x(), hi.y())};
    b2Vec2 v[4];
    for (int k = 0; k < 4; ++k) {
      v[k] = to_b2(corners[k]);
    }
    b2BodyDef bd;
    bd.type = b2_staticBody;
    b2Body* body = world_->CreateBody(&bd);
    b2ChainShape chain;
    chain.CreateLoop(v, 4);
    b2FixtureDef fd;
    fd.shape = &chain;
    fd.userData.pointer = kStaticTag;
    body->CreateFixture(&fd);
    for (int k = 0; k < 4; ++k) {
      Shape s;
      s.kind = Shape::Kind::kSegment;
      s.points = {corners[k], corners[(k + 1) % 4]};
      geoms_.push_back(make_geom(s));
      named_.push_back(
          {"__wall" + std::to_string(k), static_cast<int>(geoms_.size()) - 1, nullptr, s});
    }
  }
  // the traced floor plan (issue #22): chains for Box2D (two-sided for rays, dependencies.md
  // §2.2), segments for clearance and the fast scanner; unnamed (never moved by an event)
  if (scenario.map.data) {
    const MapData& m = *scenario.map.data;
    b2BodyDef bd;
    bd.type = b2_staticBody;
    b2Body* body = world_->CreateBody(&bd);
    std::vector<b2Vec2> v;
    const auto add_chain = [&](const std::vector<Vec2d>& pts, bool loop) {
      v.clear();
      for (const Vec2d& p : pts) {
        v.push_back(to_b2(p));
      }
      for (std::size_t k = 0; k + 1 < v.size() + (loop ? 1 : 0); ++k) {
        if (b2DistanceSquared(v[k], v[(k + 1) % v.size()]) <= b2_linearSlop * b2_linearSlop) {
          throw std::invalid_argument("world: map vertices closer than Box2D's linear slop");
        }
      }
      b2ChainShape chain;
      if (loop) {
        chain.CreateLoop(v.data(), static_cast<int32>(v.size()));
      } else {
        chain.CreateChain(v.data(), static_cast<int32>(v.size()), v.front(), v.back());
      }
      b2FixtureDef fd;
      fd.shape = &chain;
      fd.userData.pointer = kStaticTag;
      body->CreateFixture(&fd);
    };
    for (const auto& l : m.loops) {
      if (l.size() < 3) {
        throw std::invalid_argument("world: a map loop needs >= 3 vertices");
      }
      add_chain(l, true);
    }
    for (const auto& l : m.polylines) {
      if (l.size() < 2) {
        throw std::invalid_argument("world: a map polyline needs >= 2 vertices");
      }
      add_chain(l, false);
    }
    std::vector<StaticGeom> segs = map::map_segments(m);
    geoms_.insert(geoms_.end(), std::make_move_iterator(segs.begin()),
                  std::make_move_iterator(segs.end()));
  }
  auto add_all = [&](const std::string& name, const Shape& shape) {
    if (!add_obstacle(name, shape)) {
      throw std::invalid_argument("world: duplicate obstacle name '" + name + "'");
    }
  };
  for (const auto& o : scenario.obstacles) {
    add_all(o.name, o.shape);
  }
  for (const auto& s : scenario.stations) {
    add_all(s.name, s.shape);
  }
  for (const auto& o : extra) {
    add_all(o.name, o.shape);
  }
  index_.build(geoms_);
  fast_.set_static(geoms_, scan_cell_);
  fast_ready_ = true;

  // robots: kinematic discs
  for (std::size_t i = 0; i < scenario.robots.size(); ++i) {
    const auto& spec = scenario.robots[i];
    const double r = spec.params.radius;
    if (!(std::isfinite(r) && r > 0)) {
      throw std::invalid_argument("world: robot radius must be finite and > 0");
    }
    if (!spec.start.finite()) {
      throw std::invalid_argument("world: non-finite robot start pose");
    }
    b2BodyDef bd;
    bd.type = b2_kinematicBody;
    bd.position = to_b2(spec.start.position());
    bd.angle = to_f(spec.start.theta);
    b2Body* body = world_->CreateBody(&bd);
    b2CircleShape circle;
    circle.m_radius = to_f(r);
    b2FixtureDef fd;
    fd.shape = &circle;
    fd.userData.pointer = static_cast<std::uintptr_t>(i) + 1;
    body->CreateFixture(&fd);
    robot_bodies_.push_back(body);
    poses_.push_back(spec.start);
    radii_.push_back(r);
  }
  sync();
}

World::~World() = default;

b2Body* World::create_static(const Shape& shape) {
  // the loader's rules (shape_rules.hpp), checked again: Box2D asserts where they fail
  if (const std::string problem = shape_problem(shape); !problem.empty()) {
    throw std::invalid_argument("world: " + problem);
  }
  const Vec2d c = body_origin(shape);
  b2BodyDef bd;
  bd.type = b2_staticBody;
  bd.position = to_b2(c);
  b2Body* body = nullptr;
  b2FixtureDef fd;
  fd.userData.pointer = kStaticTag;
  switch (shape.kind) {
    case Shape::Kind::kBox: {
      b2PolygonShape poly;
      poly.SetAsBox(to_f(shape.half_extents.x()), to_f(shape.half_extents.y()), b2Vec2(0, 0),
                    to_f(shape.angle));
      body = world_->CreateBody(&bd);
      fd.shape = &poly;
      body->CreateFixture(&fd);
      break;
    }
    case Shape::Kind::kCircle: {
      b2CircleShape circle;
      circle.m_radius = to_f(shape.radius);
      body = world_->CreateBody(&bd);
      fd.shape = &circle;
      body->CreateFixture(&fd);
      break;
    }
    case Shape::Kind::kPolygon: {
      b2Vec2 v[b2_maxPolygonVertices];
      for (std::size_t k = 0; k < shape.points.size(); ++k) {
        v[k] = to_b2(shape.points[k] - c);
      }
      b2PolygonShape poly;
      poly.Set(v, static_cast<int32>(shape.points.size()));
      body = world_->CreateBody(&bd);
      fd.shape = &poly;
      body->CreateFixture(&fd);
      break;
    }
    case Shape::Kind::kSegment: {
      b2EdgeShape edge;
      edge.SetTwoSided(to_b2(shape.points[0] - c), to_b2(shape.points[1] - c));
      body = world_->CreateBody(&bd);
      fd.shape = &edge;
      body->CreateFixture(&fd);
      break;
    }
  }
  return body;
}

int World::find(const std::string& name) const {
  for (std::size_t k = 0; k < named_.size(); ++k) {
    if (named_[k].name == name && geoms_[static_cast<std::size_t>(named_[k].geom)].active) {
      return static_cast<int>(k);
    }
  }
  return -1;
}

bool World::add_obstacle(const std::string& name, const Shape& shape) {
  if (find(name) >= 0) {
    return false;
  }
  b2Body* body = create_static(shape);
  geoms_.push_back(make_geom(shape));
  named_.push_back({name, static_cast<int>(geoms_.size()) - 1, body, shape});
  // while the constructor adds shapes it indexes them once at the end (a map has many)
  if (fast_ready_) {
    index_.build(geoms_);
    update_scanners(static_cast<int>(geoms_.size()) - 1);
  }
  return true;
}

Shape World::moved(const Shape& shape, const Vec2d& to) {
  Shape s = shape;
  const Vec2d d = to - body_origin(shape);
  s.center += d;
  for (auto& p : s.points) {
    p += d;
  }
  return s;
}

bool World::move_obstacle(const std::string& name, const Vec2d& to) {
  const int k = find(name);
  if (k < 0 || named_[static_cast<std::size_t>(k)].body == nullptr) {
    return false;
  }
  auto& n = named_[static_cast<std::size_t>(k)];
  n.shape = moved(n.shape, to);
  n.body->SetTransform(to_b2(body_origin(n.shape)), n.body->GetAngle());
  geoms_[static_cast<std::size_t>(n.geom)] = make_geom(n.shape);
  index_.build(geoms_);
  update_scanners(n.geom);
  sync();
  return true;
}

void World::move_obstacles(const std::vector<std::pair<std::string, Vec2d>>& moves) {
  if (moves.empty()) {
    return;
  }
  for (const auto& [name, to] : moves) {
    const int k = find(name);
    if (k < 0 || named_[static_cast<std::size_t>(k)].body == nullptr) {
      continue;
    }
    auto& o = named_[static_cast<std::size_t>(k)];
    o.shape = moved(o.shape, to);
    o.body->SetTransform(to_b2(body_origin(o.shape)), o.body->GetAngle());
    geoms_[static_cast<std::size_t>(o.geom)] = make_geom(o.shape);
    update_scanners(o.geom);
  }
  index_.build(geoms_);
  sync();
}

bool World::remove_obstacle(const std::string& name) {
  const int k = find(name);
  if (k < 0 || named_[static_cast<std::size_t>(k)].body == nullptr) {
    return false;
  }
  auto& n = named_[static_cast<std::size_t>(k)];
  world_->DestroyBody(n.body);
  n.body = nullptr;
  geoms_[static_cast<std::size_t>(n.geom)].active = false;
  index_.build(geoms_);
  update_scanners(n.geom);
  return true;
}

const Shape* World::obstacle_shape(const std::string& name) const {
  const int k = find(name);
  return k < 0 ? nullptr : &named_[static_cast<std::size_t>(k)].shape;
}

bool World::footprint_free(const Shape& shape, double margin) const {
  const StaticGeom g = make_geom(shape);
  for (std::size_t i = 0; i < poses_.size(); ++i) {
    if (disc_clearance(g, poses_[i].position(), radii_[i] + margin) < 0) {
      return false;
    }
  }
  return true;
}

bool World::set_robot_pose(int i, const Pose2d& pose) {
  const auto ui = static_cast<std::size_t>(i);
  if (ui >= poses_.size() || !pose.finite() || std::abs(pose.x) > 1e5 || std::abs(pose.y) > 1e5) {
    return false;
  }
  poses_[ui] = pose;
  robot_bodies_[ui]->SetTransform(to_b2(pose.position()), to_f(pose.theta));
  robots_dirty_ = true;
  return true;
}

void World::update_scanners(int geom) {
  fast_.update_static(geoms_, geom);
  for (FastScanner& f : fast_more_) {
    f.update_static(geoms_, geom);
  }
}

void World::set_scan_threads(int threads) {
  // copies of the scanner as it is: the same static index (and the same future updates)
  fast_more_.assign(static_cast<std::size_t>(std::max(threads, 1) - 1), fast_);
  robots_dirty_ = true;
}

void World::prepare_scans() const {
  if (!robots_dirty_) {
    return;
  }
  centres_.resize(poses_.size());
  for (std::size_t i = 0; i < poses_.size(); ++i) {
    centres_[i] = poses_[i].position();
  }
  fast_.set_robots(centres_, radii_);
  for (FastScanner& f : fast_more_) {
    f.set_robots(centres_, radii_);
  }
  robots_dirty_ = false;
}

void World::scan_fast(const Vec2d& origin, double heading, const double* angle_R, int n,
                      double max_range, int ignore_robot, const FastScanOut& out,
                      int thread) const {
  if (thread <= 0) {
    prepare_scans();
    fast_.scan(origin, heading, angle_R, n, max_range, ignore_robot, out);
    return;
  }
  // a worker's scan: prepare_scans() ran before the workers started
  fast_more_.at(static_cast<std::size_t>(thread - 1))
      .scan(origin, heading, angle_R, n, max_range, ignore_robot, out);
}

void World::sync() {
  // a zero-length step finds new broad-phase pairs (clearing the move buffer) and solves nothing
  world_->Step(0.0f, 0, 0);
}

RayHit World::cast(const Vec2d& origin, const Vec2d& dir, double max_range,
                   int ignore_robot) const {
  RayHit out;
  if (!finite2(origin) || !finite2(dir) || !std::isfinite(max_range) || max_range <= 1e-6) {
    out.valid = false;
    return out;
  }
  const double dn = dir.norm();
  if (!(dn > 1e-12)) {
    out.valid = false;
    return out;
  }
  const Vec2d end = origin + dir * (max_range / dn);
  const b2Vec2 p1 = to_b2(origin);
  const b2Vec2 p2 = to_b2(end);
  if ((p2 - p1).LengthSquared() <= 0.0f) {
    out.valid = false;
    return out;
  }
  ClosestHit cb(ignore_robot >= 0 ? static_cast<std::uintptr_t>(ignore_robot) + 1
                                  : ~std::uintptr_t{0});
  world_->RayCast(&cb, p1, p2);
  if (!cb.found) {
    return out;
  }
  out.range = static_cast<double>(cb.best_fraction) * max_range;
  out.point = origin + dir * (out.range / dn);
  if (cb.best_tag == kStaticTag) {
    out.hit = vpf::HitClass::kStatic;
  } else {
    out.hit = vpf::HitClass::kRobot;
    out.robot = static_cast<int>(cb.best_tag - 1);
  }
  return out;
}

}  // namespace vpf::sim
