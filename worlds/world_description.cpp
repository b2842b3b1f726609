#include "worlds/world_description.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "autonomy/common/config_error.hpp"

namespace rtr::worlds {

double Heightfield::height(double x, double y) const {
  if (nx == 0 || ny == 0) return 0.0;
  const double fx = std::clamp((x - origin.x()) / cell_m, 0.0, nx - 1.0);
  const double fy = std::clamp((y - origin.y()) / cell_m, 0.0, ny - 1.0);
  const int i = std::min(static_cast<int>(fx), nx - 2 < 0 ? 0 : nx - 2);
  const int j = std::min(static_cast<int>(fy), ny - 2 < 0 ? 0 : ny - 2);
  const double u = fx - i, v = fy - j;
  const int i1 = std::min(i + 1, nx - 1), j1 = std::min(j + 1, ny - 1);
  return (1 - u) * (1 - v) * at(i, j) + u * (1 - v) * at(i1, j) + (1 - u) * v * at(i, j1) +
         u * v * at(i1, j1);
}

Eigen::Vector3d Heightfield::normal(double x, double y) const {
  const double h = cell_m;
  const double dzdx = (height(x + h, y) - height(x - h, y)) / (2 * h);
  const double dzdy = (height(x, y + h) - height(x, y - h)) / (2 * h);
  return Eigen::Vector3d(-dzdx, -dzdy, 1.0).normalized();
}

MaterialId Heightfield::materialAt(double x, double y) const {
  if (nx == 0 || ny == 0 || materials.empty()) return 0;
  const int i = std::clamp(static_cast<int>(std::lround((x - origin.x()) / cell_m)), 0, nx - 1);
  const int j = std::clamp(static_cast<int>(std::lround((y - origin.y()) / cell_m)), 0, ny - 1);
  return materials[static_cast<std::size_t>(i) + static_cast<std::size_t>(nx) * j];
}

double Route::length() const {
  double L = 0.0;
  for (std::size_t k = 1; k < points.size(); ++k) L += (points[k] - points[k - 1]).norm();
  if (closed && points.size() > 2) L += (points.front() - points.back()).norm();
  return L;
}

MaterialId WorldDescription::materialId(const std::string& name) const {
  for (std::size_t k = 0; k < materials.size(); ++k) {
    if (materials[k].name == name) return static_cast<MaterialId>(k);
  }
  std::string known;
  for (const auto& m : materials) known += (known.empty() ? "" : ", ") + m.name;
  throw ConfigError("material", "unknown material '" + name + "' (known: " + known + ")");
}

bool FrictionPatch::contains(const Eigen::Vector2d& p) const {
  const Eigen::Vector2d d = p - center;
  if (shape == Shape::kDisc) return d.squaredNorm() <= radius_m * radius_m;
  const double c = std::cos(yaw_rad), s = std::sin(yaw_rad);
  return std::abs(c * d.x() + s * d.y()) <= half_extents_m.x() &&
         std::abs(-s * d.x() + c * d.y()) <= half_extents_m.y();
}

void FrictionPatch::validate() const {
  const std::string key = "friction_patches" + (name.empty() ? std::string() : "." + name);
  checkConfig(center.allFinite(), key + ".center", "must be finite");
  checkConfig(std::isfinite(friction) && friction >= 0.0 && friction <= 2.0, key + ".friction",
              "must be within [0, 2] (Coulomb coefficient), got " + std::to_string(friction));
  if (shape == Shape::kDisc) {
    checkConfig(std::isfinite(radius_m) && radius_m > 0.0, key + ".radius_m",
                "must be > 0 m, got " + std::to_string(radius_m));
  } else {
    checkConfig(half_extents_m.allFinite() && half_extents_m.minCoeff() > 0.0,
                key + ".half_extents_m", "must be > 0 m along both axes");
    checkConfig(std::isfinite(yaw_rad), key + ".yaw_rad", "must be finite");
  }
}

double WorldDescription::frictionAt(double x, double y) const {
  const Eigen::Vector2d p(x, y);
  for (auto it = friction_patches.rbegin(); it != friction_patches.rend(); ++it) {
    if (it->contains(p)) return it->friction;
  }
  const MaterialId id = terrain.materialAt(x, y);
  return id < materials.size() ? materials[id].friction : Material{}.friction;
}

std::size_t WorldDescription::triangleCount() const {
  std::size_t n = 0;
  for (const auto& m : meshes) n += m.triangles.size();
  return n;
}

}  // namespace rtr::worlds
