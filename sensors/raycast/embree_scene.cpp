#include "sensors/raycast/embree_scene.hpp"

#include <embree3/rtcore.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "autonomy/common/config_error.hpp"

namespace rtr::sensors {

struct EmbreeScene::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  // One Embree geometry per (terrain or meshes, material): the hit's geomID gives its material
  // through this small table, with no per-triangle lookup (that lookup missed the cache on
  // almost every hit of a million-triangle world: about 30% of the cost of a hit beyond
  // rtcIntersect1 itself).
  std::vector<worlds::MaterialId> geometry_material;  // [geomID]
  // Vertex buffers shared by the geometries of one source (padded: Embree reads 16 bytes).
  std::vector<float> terrain_vertices, mesh_vertices;
  std::size_t triangles = 0;

  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }

  // A triangle geometry over the shared `vertices` with room for `triangles` triangles; its
  // index buffer (3 vertex indices per triangle) is filled by the caller, then attach()ed.
  RTCGeometry newTriangles(const std::vector<float>& vertices, std::size_t triangles,
                           unsigned** index) {
    RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, vertices.data(), 0,
                               3 * sizeof(float), (vertices.size() - 1) / 3);
    *index = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
        g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), triangles));
    return g;
  }
  void attach(RTCGeometry g, std::size_t triangles_in_g, worlds::MaterialId material) {
    rtcCommitGeometry(g);
    const unsigned id = rtcAttachGeometry(scene, g);
    rtcReleaseGeometry(g);
    if (geometry_material.size() <= id) geometry_material.resize(id + 1, 0);
    geometry_material[id] = material;
    triangles += triangles_in_g;
  }
  // Attaches the triangles `idx` (3 vertex indices each) over the shared `vertices`.
  void attach(const std::vector<float>& vertices, const std::vector<unsigned>& idx,
              worlds::MaterialId material) {
    if (idx.empty()) return;
    unsigned* out = nullptr;
    RTCGeometry g = newTriangles(vertices, idx.size() / 3, &out);
    std::copy(idx.begin(), idx.end(), out);
    attach(g, idx.size() / 3, material);
  }
};

namespace {

void addTerrain(EmbreeScene::Impl& impl, const worlds::Heightfield& hf) {
  if (hf.nx < 2 || hf.ny < 2) return;
  checkConfig(hf.heights.size() == static_cast<std::size_t>(hf.nx) * hf.ny, "terrain.heights",
              "size must be nx * ny");
  const std::size_t nv = static_cast<std::size_t>(hf.nx) * hf.ny;
  std::vector<float>& v = impl.terrain_vertices;
  v.assign(3 * nv + 1, 0.0f);
  for (int j = 0; j < hf.ny; ++j) {
    for (int i = 0; i < hf.nx; ++i) {
      const std::size_t k = static_cast<std::size_t>(i) + static_cast<std::size_t>(hf.nx) * j;
      v[3 * k + 0] = static_cast<float>(hf.origin.x() + i * hf.cell_m);
      v[3 * k + 1] = static_cast<float>(hf.origin.y() + j * hf.cell_m);
      v[3 * k + 2] = hf.heights[k];
    }
  }
  // Cells grouped by the material of their lower-left vertex, two triangles each, written
  // straight into each material's index buffer.
  const bool have_mat = hf.materials.size() == nv;
  auto material = [&](std::size_t vertex) -> worlds::MaterialId {
    return have_mat ? hf.materials[vertex] : 0;
  };
  std::vector<std::size_t> cells;  // [material id]
  for (int j = 0; j + 1 < hf.ny; ++j) {
    for (int i = 0; i + 1 < hf.nx; ++i) {
      const std::size_t m = material(static_cast<std::size_t>(i + hf.nx * j));
      if (cells.size() <= m) cells.resize(m + 1, 0);
      ++cells[m];
    }
  }
  std::vector<RTCGeometry> geometry(cells.size(), nullptr);
  std::vector<unsigned*> cursor(cells.size(), nullptr);
  for (std::size_t m = 0; m < cells.size(); ++m) {
    if (cells[m] > 0) geometry[m] = impl.newTriangles(v, 2 * cells[m], &cursor[m]);
  }
  for (int j = 0; j + 1 < hf.ny; ++j) {
    for (int i = 0; i + 1 < hf.nx; ++i) {
      const unsigned a = static_cast<unsigned>(i + hf.nx * j);
      const unsigned b = a + 1, d = a + static_cast<unsigned>(hf.nx), e = d + 1;
      unsigned*& t = cursor[material(a)];
      // Counter-clockwise seen from above: normals point up.
      t[0] = a;
      t[1] = b;
      t[2] = e;
      t[3] = a;
      t[4] = e;
      t[5] = d;
      t += 6;
    }
  }
  for (std::size_t m = 0; m < cells.size(); ++m) {
    if (cells[m] > 0) impl.attach(geometry[m], 2 * cells[m], static_cast<worlds::MaterialId>(m));
  }
}

void addMeshes(EmbreeScene::Impl& impl, const std::vector<worlds::Mesh>& meshes) {
  std::size_t nv = 0;
  for (const auto& m : meshes) nv += m.vertices.size();
  std::vector<float>& v = impl.mesh_vertices;
  v.assign(3 * nv + 1, 0.0f);
  std::map<worlds::MaterialId, std::vector<unsigned>> by_material;
  std::size_t vo = 0;
  for (const auto& m : meshes) {
    const std::size_t base = vo;
    for (const auto& p : m.vertices) {
      v[3 * vo + 0] = p.x();
      v[3 * vo + 1] = p.y();
      v[3 * vo + 2] = p.z();
      ++vo;
    }
    std::vector<unsigned>& idx = by_material[m.material];
    for (const auto& t : m.triangles) {
      for (int c = 0; c < 3; ++c) {
        checkConfig(t[c] >= 0 && static_cast<std::size_t>(t[c]) < m.vertices.size(),
                    "meshes." + m.name + ".triangles", "vertex index out of range");
        idx.push_back(static_cast<unsigned>(base + t[c]));
      }
    }
  }
  for (const auto& [m, idx] : by_material) impl.attach(v, idx, m);
}

void fillRay(const Ray& ray, RTCRayHit& rh) {
  rh.ray.org_x = static_cast<float>(ray.origin.x());
  rh.ray.org_y = static_cast<float>(ray.origin.y());
  rh.ray.org_z = static_cast<float>(ray.origin.z());
  rh.ray.dir_x = static_cast<float>(ray.direction.x());
  rh.ray.dir_y = static_cast<float>(ray.direction.y());
  rh.ray.dir_z = static_cast<float>(ray.direction.z());
  rh.ray.tnear = static_cast<float>(ray.t_min);
  rh.ray.tfar =
      ray.t_max > 3e38 ? std::numeric_limits<float>::infinity() : static_cast<float>(ray.t_max);
  rh.ray.time = 0.0f;
  rh.ray.mask = 0xFFFFFFFFu;
  rh.ray.id = 0;
  rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
}

}  // namespace

EmbreeScene::EmbreeScene(const worlds::WorldDescription& world) : impl_(std::make_unique<Impl>()) {
  impl_->device = rtcNewDevice(nullptr);
  if (!impl_->device) throw std::runtime_error("Embree: rtcNewDevice failed");
  impl_->scene = rtcNewScene(impl_->device);
  addTerrain(*impl_, world.terrain);
  addMeshes(*impl_, world.meshes);
  rtcCommitScene(impl_->scene);
  if (rtcGetDeviceError(impl_->device) != RTC_ERROR_NONE) {
    throw std::runtime_error("Embree: scene build failed for world '" + world.name + "'");
  }
}

EmbreeScene::~EmbreeScene() = default;

std::size_t EmbreeScene::triangleCount() const { return impl_->triangles; }

namespace {

void fillHit(const RTCRayHit& rh, const std::vector<worlds::MaterialId>& geometry_material,
             RayHit& out) {
  out = RayHit{};
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return;
  out.hit = true;
  out.distance_m = rh.ray.tfar;
  out.primitive = rh.hit.primID;
  Eigen::Vector3f n(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z);
  const float len = n.norm();
  n = len > 0.0f ? Eigen::Vector3f(n / len) : Eigen::Vector3f::UnitZ();
  if (n.x() * rh.ray.dir_x + n.y() * rh.ray.dir_y + n.z() * rh.ray.dir_z > 0.0f) n = -n;
  out.normal = n;
  out.material = geometry_material[rh.hit.geomID];
}

}  // namespace

RayHit EmbreeScene::intersect(const Ray& ray) const {
  RayHit out;
  intersectMany(&ray, 1, &out);
  return out;
}

void EmbreeScene::intersectMany(const Ray* rays, std::size_t n, RayHit* hits) const {
  // In groups: first the Embree calls, then the conversions of the group's hits. The
  // normalisation (a square root and a division) then overlaps across hits instead of waiting
  // behind each traversal; the arithmetic, and so every RayHit, is the same as one by one.
  constexpr std::size_t kGroup = 32;
  RTCRayHit rh[kGroup];
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  for (std::size_t k0 = 0; k0 < n; k0 += kGroup) {
    const std::size_t g = std::min(kGroup, n - k0);
    for (std::size_t i = 0; i < g; ++i) {
      fillRay(rays[k0 + i], rh[i]);
      rtcIntersect1(impl_->scene, &ctx, &rh[i]);
    }
    for (std::size_t i = 0; i < g; ++i) fillHit(rh[i], impl_->geometry_material, hits[k0 + i]);
  }
}

void EmbreeScene::intersectRaw(const Ray* rays, std::size_t n, float* distance_out) const {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  for (std::size_t k = 0; k < n; ++k) {
    RTCRayHit rh;
    fillRay(rays[k], rh);
    rtcIntersect1(impl_->scene, &ctx, &rh);
    distance_out[k] = rh.hit.geomID == RTC_INVALID_GEOMETRY_ID
                          ? std::numeric_limits<float>::infinity()
                          : rh.ray.tfar;
  }
}

std::unique_ptr<RayCaster> makeEmbreeScene(const worlds::WorldDescription& world) {
  return std::make_unique<EmbreeScene>(world);
}

}  // namespace rtr::sensors
