#include "worlds/generator.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <string>

#include "autonomy/common/config_error.hpp"
#include "autonomy/common/kdtree.hpp"
#include "autonomy/common/random.hpp"
#include "worlds/clearance.hpp"
#include "worlds/geometry_2d.hpp"
#include "worlds/mesh_primitives.hpp"
#include "worlds/route_builder.hpp"
#include "worlds/terrain.hpp"
#include "worlds/world_hash.hpp"

namespace rtr::worlds {
namespace {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
namespace mn = material_names;

constexpr double kDeg = std::numbers::pi / 180.0;

/// Planar footprints of everything placed so far (oriented rectangles), so that objects do not
/// overlap each other, buildings or fences.
class Occupancy {
 public:
  explicit Occupancy(const Eigen::AlignedBox2d& area) : grid_(area, 4.0) {}

  void addRect(const Vec2& c, const Vec2& half, double yaw) {
    const Vec2 ex(std::cos(yaw), std::sin(yaw)), ey(-std::sin(yaw), std::cos(yaw));
    const Vec2 reach = (ex * half.x()).cwiseAbs() + (ey * half.y()).cwiseAbs();
    grid_.insert(static_cast<int>(rects_.size()), Eigen::AlignedBox2d(c - reach, c + reach));
    rects_.push_back({c, half, ex, ey});
  }
  void addCircle(const Vec2& c, double r) { addRect(c, Vec2(r, r), 0.0); }

  /// True when a circle of radius r at p overlaps any footprint.
  bool blocked(const Vec2& p, double r) const {
    bool hit = false;
    grid_.forEachNear(p, r + 0.1, [&](int i) {
      if (hit) return;
      const Rect& q = rects_[static_cast<std::size_t>(i)];
      const Vec2 d = p - q.c;
      const Vec2 local(std::abs(d.dot(q.ex)), std::abs(d.dot(q.ey)));
      hit = (local - q.half).cwiseMax(0.0).norm() < r;
    });
    return hit;
  }

 private:
  struct Rect {
    Vec2 c, half, ex, ey;
  };
  GridIndex grid_;
  std::vector<Rect> rects_;
};

/// Everything the part generators share.
class Builder {
 public:
  Builder(const WorldSpec& spec, WorldDescription& world, Centerline line, const Eigen::AlignedBox2d& area)
      : world_(world), line_(std::move(line)), route_tree_(line_.points()), occ_(area) {
    half_width_ = 0.5 * spec.route.robot_width_m;
    for (const auto& p : spec.terrain.patches) {
      if (p.flatten) paved_.push_back(&p.polygon);
    }
  }

  const Centerline& line() const { return line_; }
  const Eigen::AlignedBox2d& bounds() const { return world_.bounds; }
  Occupancy& occupancy() { return occ_; }
  double halfWidth() const { return half_width_; }

  double ground(const Vec2& p) const { return world_.terrain.height(p.x(), p.y()); }
  Vec3 onGround(const Vec2& p, double dz = 0.0) const { return Vec3(p.x(), p.y(), ground(p) + dz); }
  /// Lowest ground under a footprint (so a building's walls reach into the slope, never float).
  double lowestGround(const Vec2& c, double reach) const {
    double z = ground(c);
    for (int k = 0; k < 8; ++k) {
      const double a = k * std::numbers::pi / 4;
      z = std::min(z, ground(c + reach * Vec2(std::cos(a), std::sin(a))));
    }
    return z - 0.1;
  }

  /// Distance from p to the centreline polyline: the segments on both sides of the nearest
  /// point (exact for a polyline whose spacing is small against its curvature radius).
  double routeDistance(const Vec2& p) const {
    const auto nn = route_tree_.nearest(p, 1e9);
    const auto& pts = line_.points();
    const std::size_t n = pts.size(), k = static_cast<std::size_t>(nn->index);
    return std::min(distanceToSegment(p, pts[(k + n - 1) % n], pts[k]),
                    distanceToSegment(p, pts[k], pts[(k + 1) % n]));
  }
  /// Colliding footprint of radius r at p respects the corridor of half width + keep_out.
  bool outsideCorridor(const Vec2& p, double r, double keep_out) const {
    return routeDistance(p) - r >= half_width_ + keep_out;
  }
  bool onPaved(const Vec2& p) const {
    for (const auto* poly : paved_) {
      if (pointInPolygon(p, *poly)) return true;
    }
    return false;
  }

  /// The mesh of (group, material), created on first use (so mesh order is deterministic). The
  /// reference is invalidated by the next call that creates a mesh.
  Mesh& mesh(const std::string& group, const std::string& material) {
    const std::string name = group + "/" + material;
    const auto it = mesh_index_.find(name);
    if (it != mesh_index_.end()) return world_.meshes[it->second];
    mesh_index_[name] = world_.meshes.size();
    Mesh m;
    m.name = name;
    m.material = static_cast<MaterialId>(findMaterial(world_.materials, material));
    world_.meshes.push_back(std::move(m));
    return world_.meshes.back();
  }

 private:
  WorldDescription& world_;
  Centerline line_;
  KdTree<2> route_tree_;
  Occupancy occ_;
  double half_width_ = 0.69;
  std::vector<const std::vector<Vec2>*> paved_;
  std::map<std::string, std::size_t> mesh_index_;
};

double yawOf(const Vec2& d) { return std::atan2(d.y(), d.x()); }

// --- structures -------------------------------------------------------------------------------

void buildBuilding(Builder& b, const BuildingSpec& s) {
  const double yaw = s.yaw_deg * kDeg;
  const double z = b.lowestGround(s.center, 0.5 * s.size_m.norm());
  addBox(b.mesh("buildings", s.material), Vec3(s.center.x(), s.center.y(), z),
         Vec3(s.size_m.x(), s.size_m.y(), s.height_m + (b.ground(s.center) - z)), yaw);
  b.occupancy().addRect(s.center, 0.5 * s.size_m, yaw);
}

void buildDome(Builder& b, const DomeSpec& s) {
  const double z = b.lowestGround(s.center, s.radius_m);
  // 32 slices keep the facets under 2.5 m on a 12 m dome: smooth enough for a 4 cm range bin.
  addSphericalCap(b.mesh("domes", s.material), Vec3(s.center.x(), s.center.y(), z), s.radius_m,
                  s.height_m + (b.ground(s.center) - z), 32, 10);
  b.occupancy().addCircle(s.center, s.radius_m);
}

/// Posts every post_spacing_m along the polyline and one chain-link panel between neighbours.
void buildFencePolyline(Builder& b, const std::vector<Vec2>& line, const FenceSpec& s) {
  std::vector<Vec2> posts{line.front()};
  double carry = 0.0;
  for (std::size_t k = 1; k < line.size(); ++k) {
    const Vec2 a = line[k - 1], d = line[k] - line[k - 1];
    const double L = d.norm();
    double u = s.post_spacing_m - carry;
    while (u < L) {
      posts.push_back(a + (u / L) * d);
      u += s.post_spacing_m;
    }
    carry = L - (u - s.post_spacing_m);
  }
  if ((posts.back() - line.back()).norm() > 0.3) posts.push_back(line.back());
  Mesh& post_mesh = b.mesh("fences", s.post_material);
  for (const Vec2& p : posts) {
    addCylinder(post_mesh, b.onGround(p, -0.2), s.post_radius_m, s.height_m + 0.25, 6, true);
  }
  Mesh& panel_mesh = b.mesh("fences", s.material);
  for (std::size_t k = 1; k < posts.size(); ++k) {
    const Vec2 a = posts[k - 1], c = posts[k];
    const double za = b.ground(a), zc = b.ground(c);
    addQuad(panel_mesh, Vec3(a.x(), a.y(), za + 0.03), Vec3(c.x(), c.y(), zc + 0.03),
            Vec3(c.x(), c.y(), zc + s.height_m), Vec3(a.x(), a.y(), za + s.height_m));
    const Vec2 mid = 0.5 * (a + c);
    b.occupancy().addRect(mid, Vec2(0.5 * (c - a).norm(), 0.1), yawOf(c - a));
  }
}

std::vector<Vec2> alongRoute(const Centerline& line, double from, double to, double offset, double step) {
  if (to < 0) to = line.length();
  std::vector<Vec2> out;
  for (double s = from; s < to; s += step) out.push_back(line.offsetPoint(s, offset));
  out.push_back(line.offsetPoint(to, offset));
  return out;
}

void buildFence(Builder& b, const FenceSpec& s) {
  buildFencePolyline(b, s.points.empty() ? alongRoute(b.line(), s.from_m, s.to_m, s.offset_m, 1.0) : s.points, s);
}

void buildGate(Builder& b, const GateSpec& g) {
  const Vec2 p = b.line().pointAt(g.at_m);
  const Vec2 n = b.line().leftNormalAt(g.at_m);
  const double post_r = 0.08;  // 6 in gate posts
  for (double side : {-1.0, 1.0}) {
    const Vec2 q = p + side * (0.5 * g.width_m + post_r) * n;
    addCylinder(b.mesh("gates", mn::kSteelPost), b.onGround(q, -0.2), post_r, g.height_m + 0.4, 8, true);
    b.occupancy().addCircle(q, post_r);
    if (g.wing_m > 0) {
      FenceSpec wing;
      wing.points = {q + side * post_r * n, q + side * (post_r + g.wing_m) * n};
      buildFencePolyline(b, wing.points, wing);
    }
  }
  // Top beam: a 15 x 20 cm steel box across the opening.
  addBox(b.mesh("gates", mn::kSteelPost), b.onGround(p, g.height_m), Vec3(0.15, g.width_m + 4 * post_r, 0.2), yawOf(b.line().tangentAt(g.at_m)));
}

void buildGarage(Builder& b, const GarageSpec& g) {
  const Vec2 p = b.line().pointAt(g.at_m);
  const Vec2 t = b.line().tangentAt(g.at_m);
  const Vec2 n(-t.y(), t.x());
  const double yaw = yawOf(t), wall = 0.2;
  const double z = b.lowestGround(p, 0.5 * std::hypot(g.length_m, g.width_m));
  const double top = b.ground(p) + g.height_m;
  Mesh& m = b.mesh("garages", g.material);
  for (double side : {-1.0, 1.0}) {
    const Vec2 c = p + side * (0.5 * g.width_m + 0.5 * wall) * n;
    addBox(m, Vec3(c.x(), c.y(), z), Vec3(g.length_m, wall, top - z), yaw);
    b.occupancy().addRect(c, Vec2(0.5 * g.length_m, 0.5 * wall), yaw);
  }
  addBox(m, Vec3(p.x(), p.y(), top), Vec3(g.length_m, g.width_m + 2 * wall, 0.25), yaw);
}

// --- object groups ----------------------------------------------------------------------------

struct Placed {
  Vec2 p;
  double yaw;
};

double draw(Rng& rng, const Interval& i) { return rng.uniform(i.min, i.max); }

/// Collision radius of one object of the group (drawn first, so placement can check it).
double footprintRadius(ObjectKind kind, double size) {
  return kind == ObjectKind::kGrass ? 0.0 : size;
}

void buildObject(Builder& b, const ObjectGroupSpec& g, Rng& rng, const Vec2& p, double yaw, double size) {
  switch (g.kind) {
    case ObjectKind::kTree: {
      const double height = draw(rng, g.height_m);
      const double base = std::min(draw(rng, g.canopy_base_m), 0.6 * height);
      const double rz = 0.5 * (height - base);
      const double rc = draw(rng, g.canopy_radius_m);
      const double ex = rng.uniform(0.85, 1.15);
      // Trunk to the middle of the canopy; 8 sides keep a 0.2 m trunk round to 1.5 cm.
      addCylinder(b.mesh("trees", mn::kBark), b.onGround(p, -0.2), size, base + rz + 0.2, 8, false);
      addEllipsoid(b.mesh("trees", mn::kFoliage), b.onGround(p, base + rz), Vec3(rc * ex, rc / ex, rz), 10, 6);
      b.occupancy().addCircle(p, size);
      break;
    }
    case ObjectKind::kBush: {
      const double h = draw(rng, g.height_m);
      addEllipsoid(b.mesh("bushes", mn::kShrub), b.onGround(p, 0.45 * h), Vec3(size, size * rng.uniform(0.8, 1.2), 0.55 * h), 8, 5);
      b.occupancy().addCircle(p, size);
      break;
    }
    case ObjectKind::kGrass: {
      // Two crossed vertical blades sheets: rays cross several tufts and lose power in each.
      const double h = draw(rng, g.height_m);
      Mesh& m = b.mesh("grass", mn::kTallGrass);
      for (double a : {yaw, yaw + 0.5 * std::numbers::pi}) {
        const Vec2 d = size * Vec2(std::cos(a), std::sin(a));
        const Vec2 q0 = p - d, q1 = p + d;
        const double z0 = b.ground(q0) - 0.05, z1 = b.ground(q1) - 0.05;
        addQuad(m, Vec3(q0.x(), q0.y(), z0), Vec3(q1.x(), q1.y(), z1), Vec3(q1.x(), q1.y(), z1 + h),
                Vec3(q0.x(), q0.y(), z0 + h));
      }
      break;
    }
    case ObjectKind::kVehicle: {
      const double L = draw(rng, g.length_m), W = size * 2.0, H = draw(rng, g.height_m);
      const Vec2 f(std::cos(yaw), std::sin(yaw));
      Mesh& m = b.mesh("vehicles", mn::kCarMetal);
      // Body (0.2 m ground clearance to 55 % of the height) and a cabin set back on it.
      const double z = b.ground(p);
      addBox(m, Vec3(p.x(), p.y(), z + 0.2), Vec3(L, W, 0.55 * H - 0.2), yaw);
      const Vec2 c = p - 0.08 * L * f;
      addBox(m, Vec3(c.x(), c.y(), z + 0.55 * H), Vec3(0.55 * L, 0.92 * W, 0.45 * H), yaw);
      b.occupancy().addRect(p, Vec2(0.5 * L, 0.5 * W), yaw);
      break;
    }
  }
}

/// Size parameter that sets the footprint: trunk / bush / tuft radius, or a car's half width.
double drawSize(Rng& rng, const ObjectGroupSpec& g) {
  return g.kind == ObjectKind::kVehicle ? 0.5 * draw(rng, g.width_m) : draw(rng, g.radius_m);
}

bool acceptable(Builder& b, const ObjectGroupSpec& g, const Vec2& p, double size) {
  const double r = g.kind == ObjectKind::kVehicle ? 2.5 : footprintRadius(g.kind, size);
  if (g.avoid_patches && b.onPaved(p)) return false;
  if (g.kind == ObjectKind::kVehicle) {
    if (b.routeDistance(p) - 0.5 * 4.9 < b.halfWidth() + g.keep_out_m) return false;
    return !b.occupancy().blocked(p, 1.0);
  }
  return b.outsideCorridor(p, r, g.keep_out_m) && !b.occupancy().blocked(p, std::max(r, 0.05));
}

void buildRow(Builder& b, const ObjectGroupSpec& g, Rng& rng) {
  const Centerline& line = b.line();
  const double to = g.to_m < 0 ? line.length() : g.to_m;
  for (double s = g.from_m; s <= to; s += g.spacing_m) {
    for (double side : {1.0, -1.0}) {
      if ((side > 0 && g.side == Side::kRight) || (side < 0 && g.side == Side::kLeft)) continue;
      const bool occupied = rng.uniform() < g.fill;
      const double js = rng.uniform(-g.jitter_m, g.jitter_m), jo = rng.uniform(-g.jitter_m, g.jitter_m);
      const double size = drawSize(rng, g);
      Rng object_rng(rng());
      if (!occupied) continue;
      const Vec2 p = line.offsetPoint(s + js, side * (g.offset_m.min + jo));
      const double yaw = yawOf(line.tangentAt(s + js)) + side * g.yaw_deg * kDeg;
      if (!acceptable(b, g, p, size)) continue;
      buildObject(b, g, object_rng, p, yaw, size);
    }
  }
}

void buildScatter(Builder& b, const ObjectGroupSpec& g, Rng& rng) {
  const Centerline& line = b.line();
  const double to = g.to_m < 0 ? line.length() : g.to_m;
  const int sides = g.side == Side::kBoth ? 2 : 1;
  Eigen::AlignedBox2d box;
  double area = 0.0;
  if (!g.polygon.empty()) {
    for (const auto& c : g.polygon) box.extend(c);
    area = polygonArea(g.polygon);
  } else {
    area = (to - g.from_m) * (g.offset_m.max - g.offset_m.min) * sides;
    for (double s = g.from_m; s <= to; s += 2.0) {
      box.extend(line.offsetPoint(s, g.offset_m.max + 1.0));
      box.extend(line.offsetPoint(s, -g.offset_m.max - 1.0));
    }
  }
  const auto target = static_cast<std::size_t>(g.density_per_100m2 * area / 100.0);
  // The spacing grid covers the part of the region inside the world, in at most ~1024 x 1024
  // cells (a polygon may reach far beyond the terrain). Points outside fall into the border cells,
  // so no neighbour is missed; the grid only selects candidates for the exact distance test.
  const Eigen::AlignedBox2d grid_box = box.intersection(b.bounds());
  const double grid_cell = std::max({1.0, g.min_spacing_m, grid_box.isEmpty() ? 1.0 : grid_box.sizes().maxCoeff() / 1024.0});
  GridIndex spacing(grid_box.isEmpty() ? b.bounds() : grid_box, grid_cell);
  std::vector<Vec2> placed;
  for (std::size_t attempt = 0; attempt < 4 * target && placed.size() < target; ++attempt) {
    Vec2 p;
    if (!g.polygon.empty()) {
      p = box.min() + Vec2(rng.uniform(), rng.uniform()).cwiseProduct(box.sizes());
    } else {
      const double s = rng.uniform(g.from_m, to);
      double side = 1.0;
      if (g.side == Side::kBoth) side = rng.uniform() < 0.5 ? -1.0 : 1.0;
      if (g.side == Side::kRight) side = -1.0;
      p = line.offsetPoint(s, side * rng.uniform(g.offset_m.min, g.offset_m.max));
    }
    const double yaw = rng.uniform(0.0, 2.0 * std::numbers::pi);
    const double size = drawSize(rng, g);
    Rng object_rng(rng());
    if (!g.polygon.empty() && !pointInPolygon(p, g.polygon)) continue;
    bool crowded = false;
    spacing.forEachNear(p, g.min_spacing_m, [&](int i) {
      crowded = crowded || (placed[static_cast<std::size_t>(i)] - p).norm() < g.min_spacing_m;
    });
    if (crowded || !acceptable(b, g, p, size)) continue;
    spacing.insert(static_cast<int>(placed.size()), Eigen::AlignedBox2d(p, p));
    placed.push_back(p);
    buildObject(b, g, object_rng, p, yaw, size);
  }
}

Eigen::AlignedBox2d worldArea(const WorldSpec& spec, const Centerline& line) {
  Eigen::AlignedBox2d box;
  for (const auto& p : line.points()) box.extend(p);
  box.extend(Vec2(box.min().array() - spec.terrain.margin_m));
  box.extend(Vec2(box.max().array() + spec.terrain.margin_m));
  if (spec.terrain.heightmap) {
    const auto& h = *spec.terrain.heightmap;
    box = Eigen::AlignedBox2d(h.origin, h.origin + h.cell_m * Vec2(h.nx - 1, h.ny - 1));
  }
  return box;
}

std::string indexed(const char* part, std::size_t k) { return std::string("worlds/") + part + "/" + std::to_string(k); }

std::string count(double v) {
  char text[32];
  std::snprintf(text, sizeof text, std::abs(v) < 1e9 ? "%.0f" : "%.3g", v);
  return text;
}

double polylineLength(const std::vector<Vec2>& p) {
  double L = 0.0;
  for (std::size_t k = 1; k < p.size(); ++k) L += (p[k] - p[k - 1]).norm();
  return L;
}

/// Cells of a w x h metre box on a grid of `cell` metres, as the loops visit them (inclusive ends).
double boxCells(const Vec2& size, double cell) {
  return (std::max(0.0, size.x()) / cell + 2.0) * (std::max(0.0, size.y()) / cell + 2.0);
}

GenerationCost costOf(const WorldSpec& spec, const Centerline& line) {
  using namespace limits;
  GenerationCost c;
  c.route_points = line.points().size();
  const Eigen::AlignedBox2d area = worldArea(spec, line);
  const bool user = spec.terrain.heightmap.has_value();
  const Vec2 size = area.sizes();
  checkConfig(size.maxCoeff() <= kMaxWorldSizeM, user ? "terrain.heightmap" : "terrain.margin_m",
              "the world would be " + count(size.x()) + " x " + count(size.y()) + " m; at most " +
                  count(kMaxWorldSizeM) + " m along each axis");
  const double cell = user ? spec.terrain.heightmap->cell_m : spec.terrain.cell_m;
  c.terrain_cells = boxCells(size, cell);
  checkConfig(c.terrain_cells <= kMaxTerrainCells, user ? "terrain.heightmap" : "terrain.cell_m",
              "the terrain would have " + count(c.terrain_cells) + " cells; at most " + count(kMaxTerrainCells) +
                  " (use a coarser cell_m or a smaller margin_m)");

  // Rasterising: the track paints a disc of cells around every centreline point, potholes a disc
  // each, patches test every cell of their bounding box against the polygon (twice when flattened).
  auto addWork = [&](double work, const std::string& key) {
    checkConfig(work <= kMaxWork, key, "would take " + count(work) + " raster steps; at most " + count(kMaxWork));
    c.raster_visits += work;
  };
  const TerrainSpec& t = spec.terrain;
  if (!t.route_material.empty() && t.route_width_m > 0.0) {
    const double rc = std::ceil(0.5 * t.route_width_m / cell);
    addWork(static_cast<double>(c.route_points) * (2 * rc + 1) * (2 * rc + 1), "terrain.route_width_m");
  }
  for (std::size_t k = 0; k < t.patches.size(); ++k) {
    const auto& patch = t.patches[k];
    Eigen::AlignedBox2d box;
    for (const auto& p : patch.polygon) box.extend(p);
    const Eigen::AlignedBox2d inside = box.intersection(area);
    const double cells = inside.isEmpty() ? 0.0 : boxCells(inside.sizes(), cell);
    addWork(cells * static_cast<double>(patch.polygon.size()) * (patch.flatten ? 2.0 : 1.0),
            "terrain.patches[" + std::to_string(k) + "]");
  }
  if (!user && t.potholes.density_per_100m2 > 0.0) {
    const double holes = t.potholes.density_per_100m2 * size.prod() / 100.0;
    const double rc = std::ceil(t.potholes.radius_m.max / cell);
    addWork(holes * (2 * rc + 1) * (2 * rc + 1), "terrain.potholes.density_per_100m2");
  }

  // Objects: every slot of a row, every target of a scatter (tried up to 4 times, each try
  // testing the group's polygon and the paved patches).
  double paved_corners = 0.0;
  for (const auto& p : t.patches) paved_corners += p.flatten ? static_cast<double>(p.polygon.size()) : 0.0;
  for (std::size_t k = 0; k < spec.objects.size(); ++k) {
    const ObjectGroupSpec& g = spec.objects[k];
    const std::string key = "objects[" + std::to_string(k) + "]";
    const double to = g.to_m < 0 ? line.length() : g.to_m;
    const double sides = g.side == Side::kBoth ? 2.0 : 1.0;
    double n = 0.0;
    if (g.layout == ObjectGroupSpec::Layout::kRow) {
      n = (std::floor(std::max(0.0, to - g.from_m) / g.spacing_m) + 1.0) * sides;
      checkConfig(n <= kMaxObjects, key + ".spacing_m",
                  "the row has " + count(n) + " slots; at most " + count(kMaxObjects) + " objects");
    } else {
      const double region = g.polygon.empty() ? (to - g.from_m) * (g.offset_m.max - g.offset_m.min) * sides
                                              : polygonArea(g.polygon);
      n = g.density_per_100m2 * region / 100.0;
      checkConfig(n <= kMaxObjects, key + ".density_per_100m2",
                  "would scatter " + count(n) + " objects; at most " + count(kMaxObjects));
      addWork(4.0 * n * (static_cast<double>(g.polygon.size()) + paved_corners + 1.0), key);
    }
    c.objects += n;
  }
  checkConfig(c.objects <= kMaxObjects, "objects",
              "the groups ask for " + count(c.objects) + " objects; at most " + count(kMaxObjects));

  for (std::size_t k = 0; k < spec.fences.size(); ++k) {
    const FenceSpec& f = spec.fences[k];
    const double length = f.points.empty() ? polylineLength(alongRoute(line, f.from_m, f.to_m, f.offset_m, 1.0))
                                           : polylineLength(f.points);
    const double posts = length / f.post_spacing_m + static_cast<double>(f.points.size()) + 2.0;
    checkConfig(posts <= kMaxFencePosts, "fences[" + std::to_string(k) + "].post_spacing_m",
                "the fence has " + count(posts) + " posts; at most " + count(kMaxFencePosts));
    c.fence_posts += posts;
  }
  for (const GateSpec& g : spec.gates) c.fence_posts += 2.0 * (g.wing_m / FenceSpec{}.post_spacing_m + 2.0);
  checkConfig(c.fence_posts <= kMaxFencePosts, "fences",
              "the fences and gate wings have " + count(c.fence_posts) + " posts; at most " + count(kMaxFencePosts));
  return c;
}

}  // namespace

GenerationCost checkGenerationCost(const WorldSpec& spec) {
  spec.validate();
  return costOf(spec, buildCenterline(spec.route));
}

WorldDescription generateWorld(const WorldSpec& spec) {
  spec.validate();
  WorldDescription world;
  world.name = spec.name;
  world.seed = spec.seed;
  world.materials = spec.materials;

  Centerline line = buildCenterline(spec.route);
  (void)costOf(spec, line);
  const Eigen::AlignedBox2d area = worldArea(spec, line);
  if (spec.terrain.heightmap) {
    for (const Vec2& p : line.points()) {
      checkConfig(area.contains(p), "terrain.heightmap",
                  "the route leaves the heightmap's extent: move the heightmap origin or the route");
    }
  }
  world.terrain = generateTerrain(spec.terrain, world.materials, line, area, spec.seed);
  world.bounds = Eigen::AlignedBox2d(world.terrain.origin,
                                     world.terrain.origin + world.terrain.cell_m *
                                         Vec2(world.terrain.nx - 1, world.terrain.ny - 1));

  Builder b(spec, world, line, world.bounds);
  for (const auto& s : spec.buildings) buildBuilding(b, s);
  for (const auto& s : spec.domes) buildDome(b, s);
  for (const auto& s : spec.garages) buildGarage(b, s);
  for (const auto& s : spec.gates) buildGate(b, s);
  for (const auto& s : spec.fences) buildFence(b, s);
  for (std::size_t k = 0; k < spec.objects.size(); ++k) {
    const ObjectGroupSpec& g = spec.objects[k];
    Rng rng = makeRng(spec.seed, indexed("objects", k));
    if (g.layout == ObjectGroupSpec::Layout::kRow) {
      buildRow(b, g, rng);
    } else {
      buildScatter(b, g, rng);
    }
  }
  for (const auto& u : spec.meshes) {
    Mesh m;
    m.name = u.name;
    m.material = static_cast<MaterialId>(findMaterial(world.materials, u.material));
    m.vertices = u.vertices;
    m.triangles = u.triangles;
    if (u.on_ground) {
      const auto dz = static_cast<float>(b.ground(u.origin));
      for (auto& v : m.vertices) v.z() += dz;
    }
    world.meshes.push_back(std::move(m));
  }
  // Drop meshes that stayed empty (a group that found no free spot).
  std::erase_if(world.meshes, [](const Mesh& m) { return m.triangles.empty(); });

  world.route.name = spec.route.name;
  world.route.points = line.points();
  world.route.closed = true;
  world.route.clearance_m = computeClearance(world, world.route.points, 0.5 * spec.route.robot_width_m,
                                             spec.route.max_clearance_m);
  const Vec2 start = line.pointAt(spec.route.start_at_m);
  world.start_pose = SE2(start.x(), start.y(), yawOf(line.tangentAt(spec.route.start_at_m)));
  world.content_hash = computeContentHash(world);
  return world;
}

}  // namespace rtr::worlds
