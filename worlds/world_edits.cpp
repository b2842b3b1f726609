#include "worlds/world_edits.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

#include "autonomy/common/config_error.hpp"
#include "worlds/materials.hpp"
#include "worlds/mesh_primitives.hpp"
#include "worlds/world_hash.hpp"

namespace rtr::worlds {
namespace {

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

/// Union-find over a mesh's vertices: pieces are the classes of vertices joined by triangles.
std::vector<int> pieceOfVertex(const Mesh& mesh) {
  std::vector<int> parent(mesh.vertices.size());
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  for (const auto& t : mesh.triangles) {
    const int a = find(t.x()), b = find(t.y()), c = find(t.z());
    parent[b] = a;
    parent[c] = a;
  }
  for (std::size_t v = 0; v < parent.size(); ++v) parent[v] = find(static_cast<int>(v));
  return parent;
}

}  // namespace

std::size_t addFrictionPatch(WorldDescription& world, const FrictionPatch& patch) {
  patch.validate();
  world.friction_patches.push_back(patch);
  world.content_hash = computeContentHash(world);
  return world.friction_patches.size() - 1;
}

void BoxObstacle::validate() const {
  checkConfig(!name.empty(), "box.name", "a box obstacle needs a name");
  checkConfig(center.allFinite(), "box.center", "must be finite");
  checkConfig(size_m.allFinite() && size_m.minCoeff() > 0.0, "box.size_m",
              "must be > 0 m along each axis, got [" + num(size_m.x()) + ", " + num(size_m.y()) +
                  ", " + num(size_m.z()) + "]");
  checkConfig(std::isfinite(yaw_rad), "box.yaw_rad", "must be finite");
  checkConfig(std::isnan(bottom_z_m) || std::isfinite(bottom_z_m), "box.bottom_z_m",
              "must be finite (or unset: on the terrain)");
}

std::size_t addBoxObstacle(WorldDescription& world, const BoxObstacle& box) {
  box.validate();
  if (!world.bounds.contains(box.center)) {
    char msg[96];
    std::snprintf(msg, sizeof msg, "(%g, %g) is outside the world's bounds", box.center.x(),
                  box.center.y());
    throw ConfigError("box.center", msg);
  }
  Mesh mesh;
  mesh.name = box.name;
  mesh.material = world.materialId(box.material);
  const Eigen::Vector2d ex(std::cos(box.yaw_rad), std::sin(box.yaw_rad)), ey(-ex.y(), ex.x());
  const Eigen::Vector2d half = 0.5 * box.size_m.head<2>();
  auto corner = [&](double sx, double sy) -> Eigen::Vector2d {
    return box.center + sx * half.x() * ex + sy * half.y() * ey;
  };
  double bottom = box.bottom_z_m;
  if (std::isnan(bottom)) {
    // The lowest ground under the footprint, sampled at least every terrain cell.
    const double step = std::max(world.terrain.cell_m, 1e-3);
    const int nx = static_cast<int>(std::ceil(box.size_m.x() / step)) + 1;
    const int ny = static_cast<int>(std::ceil(box.size_m.y() / step)) + 1;
    bottom = std::numeric_limits<double>::infinity();
    for (int i = 0; i < nx; ++i) {
      for (int j = 0; j < ny; ++j) {
        const Eigen::Vector2d p = corner(-1.0 + 2.0 * i / (nx - 1), -1.0 + 2.0 * j / (ny - 1));
        bottom = std::min(bottom, world.terrain.height(p.x(), p.y()));
      }
    }
  }
  addBox(mesh, Eigen::Vector3d(box.center.x(), box.center.y(), bottom), box.size_m, box.yaw_rad);
  // addBox leaves the bottom open (objects rest on the ground); close it, facing down, so that a
  // box raised above the ground is solid from below too.
  auto low = [&](double sx, double sy) {
    const Eigen::Vector2d p = corner(sx, sy);
    return Eigen::Vector3d(p.x(), p.y(), bottom);
  };
  addQuad(mesh, low(-1, -1), low(-1, 1), low(1, 1), low(1, -1));
  world.meshes.push_back(std::move(mesh));
  world.content_hash = computeContentHash(world);
  return world.meshes.size() - 1;
}

std::size_t meshIndex(const WorldDescription& world, const std::string& name) {
  for (std::size_t k = 0; k < world.meshes.size(); ++k) {
    if (world.meshes[k].name == name) return k;
  }
  std::string known;
  for (const auto& m : world.meshes) known += (known.empty() ? "" : ", ") + m.name;
  throw ConfigError("mesh", "no mesh called '" + name + "' (meshes: " + known + ")");
}

void transformMesh(WorldDescription& world, std::size_t index, const SE3& T_moved_original) {
  checkConfig(index < world.meshes.size(), "mesh",
              "index " + std::to_string(index) + " is out of range (the world has " +
                  std::to_string(world.meshes.size()) + " meshes)");
  const Eigen::Matrix3f R = T_moved_original.rotation().matrix().cast<float>();
  const Eigen::Vector3f t = T_moved_original.translation().cast<float>();
  for (auto& v : world.meshes[index].vertices) v = R * v + t;
  world.content_hash = computeContentHash(world);
}

int moveObjectsNear(WorldDescription& world, const Eigen::Vector2d& center, double radius_m,
                    const Eigen::Vector2d& shift_m, double yaw_rad) {
  checkConfig(center.allFinite() && shift_m.allFinite() && std::isfinite(yaw_rad), "move",
              "centre, shift and yaw must be finite");
  checkConfig(std::isfinite(radius_m) && radius_m > 0.0, "move.radius_m",
              "must be > 0 m, got " + num(radius_m));
  const Eigen::Vector2d target = center + shift_m;
  const double dz = world.terrain.height(target.x(), target.y()) - world.terrain.height(center.x(), center.y());
  const SE3 T = SE3(SO3::rotZ(yaw_rad), Eigen::Vector3d(target.x(), target.y(), dz)) *
                SE3(SO3(), Eigen::Vector3d(-center.x(), -center.y(), 0.0));
  const Eigen::Matrix3f R = T.rotation().matrix().cast<float>();
  const Eigen::Vector3f t = T.translation().cast<float>();
  int moved = 0;
  for (Mesh& mesh : world.meshes) {
    const std::vector<int> piece = pieceOfVertex(mesh);
    // Footprint box of each piece (indexed by its root vertex).
    std::vector<Eigen::AlignedBox2f> box(mesh.vertices.size());
    for (std::size_t v = 0; v < mesh.vertices.size(); ++v) box[piece[v]].extend(mesh.vertices[v].head<2>());
    std::vector<char> selected(mesh.vertices.size(), 0);
    for (std::size_t r = 0; r < box.size(); ++r) {
      if (box[r].isEmpty()) continue;
      if ((box[r].center().cast<double>() - center).norm() <= radius_m) {
        selected[r] = 1;
        ++moved;
      }
    }
    for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
      if (selected[piece[v]]) mesh.vertices[v] = R * mesh.vertices[v] + t;
    }
  }
  if (moved > 0) world.content_hash = computeContentHash(world);
  return moved;
}

void GrassLean::validate() const {
  checkConfig(std::isfinite(heading_rad), "heading", "must be finite");
  checkConfig(std::isfinite(lean_rad) && lean_rad >= 0.0 && lean_rad <= M_PI / 3.0, "lean",
              "must be in [0, 60] deg, got " + num(lean_rad * 180.0 / M_PI) + " deg");
  checkConfig(std::isfinite(jitter_rad) && jitter_rad >= 0.0 && jitter_rad <= M_PI / 6.0,
              "jitter", "must be in [0, 30] deg, got " + num(jitter_rad * 180.0 / M_PI) + " deg");
}

bool isTallGrass(const WorldDescription& world, const Mesh& mesh) {
  return mesh.material < world.materials.size() &&
         world.materials[mesh.material].name == material_names::kTallGrass;
}

int leanGrass(WorldDescription& world, const GrassLean& lean, Rng& rng) {
  lean.validate();
  int leaned = 0;
  for (Mesh& mesh : world.meshes) {
    if (!isTallGrass(world, mesh)) continue;
    const std::vector<int> piece = pieceOfVertex(mesh);
    // The foot of each piece (indexed by its root vertex): the middle of its lowest edge.
    std::vector<Eigen::Vector3f> foot(mesh.vertices.size(), Eigen::Vector3f::Zero());
    std::vector<float> low(mesh.vertices.size(), INFINITY);
    std::vector<int> count(mesh.vertices.size(), 0);
    for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
      low[piece[v]] = std::min(low[piece[v]], mesh.vertices[v].z());
    }
    for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
      const int r = piece[v];
      // The lower edge: vertices within 0.1 m of the lowest, so both feet of a 0.5 m wide sheet
      // on ground sloping up to 20% across it (steeper: the lowest foot alone is the pivot).
      if (mesh.vertices[v].z() > low[r] + 0.1f) continue;
      foot[r] += mesh.vertices[v];
      ++count[r];
    }
    std::vector<Eigen::Matrix3f> turn(mesh.vertices.size());
    for (std::size_t r = 0; r < piece.size(); ++r) {
      if (piece[r] != static_cast<int>(r)) continue;  // one draw per piece, at its root
      foot[r] /= static_cast<float>(count[r]);
      const double heading = lean.heading_rad + rng.uniform(-lean.jitter_rad, lean.jitter_rad);
      const double angle =
          std::clamp(lean.lean_rad + rng.uniform(-lean.jitter_rad, lean.jitter_rad), 0.0, M_PI / 3.0);
      // Tops towards `heading`: a turn about the horizontal axis z x (cos h, sin h, 0).
      const Eigen::Vector3d axis(-std::sin(heading), std::cos(heading), 0.0);
      turn[r] = Eigen::AngleAxisd(angle, axis).toRotationMatrix().cast<float>();
      ++leaned;
    }
    for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
      const int r = piece[v];
      mesh.vertices[v] = foot[r] + turn[r] * (mesh.vertices[v] - foot[r]);
    }
  }
  if (leaned > 0) world.content_hash = computeContentHash(world);
  return leaned;
}

}  // namespace rtr::worlds
