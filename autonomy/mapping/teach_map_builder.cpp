#include "autonomy/mapping/teach_map_builder.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <tuple>
#include <unordered_map>
#include <vector>

namespace rtr::mapping {
namespace {
constexpr double kDegToRad = std::numbers::pi / 180.0;

double rotationAngle(const SE3& T) { return T.rotation().log().norm(); }
}  // namespace

void TeachMapConfig::validate() const {
  checkConfig(vertex_translation_m > 0.0, "vertex_translation_m", "must be > 0");
  checkConfig(vertex_rotation_deg > 0.0, "vertex_rotation_deg", "must be > 0");
  checkConfig(submap_translation_m >= vertex_translation_m, "submap_translation_m",
              "must be >= vertex_translation_m");
  checkConfig(submap_rotation_deg > 0.0, "submap_rotation_deg", "must be > 0");
  checkConfig(submap_max_range_m > 0.0 && submap_max_range_m <= Submap::kMaxAbsCoordinateM,
              "submap_max_range_m", "must be in (0, 327.67] m (the int16 storage range)");
  checkConfig(submap_scans >= 1, "submap_scans", "must be >= 1");
  checkConfig(submap_voxel_m >= 0.0, "submap_voxel_m", "must be >= 0 (0 keeps every point)");
  checkConfig(submap_max_points >= 0, "submap_max_points", "must be >= 0 (0 keeps every cell)");
  checkConfig(lidar_submap_max_points >= 0, "lidar_submap_max_points",
              "must be >= 0 (0 keeps every point)");
  checkConfig(edge_translation_sigma_fraction >= 0.0, "edge_translation_sigma_fraction",
              "must be >= 0");
  checkConfig(edge_translation_sigma_floor_m > 0.0, "edge_translation_sigma_floor_m",
              "must be > 0");
  checkConfig(edge_rotation_sigma_rad_per_m >= 0.0, "edge_rotation_sigma_rad_per_m",
              "must be >= 0");
  checkConfig(edge_rotation_sigma_floor_rad > 0.0, "edge_rotation_sigma_floor_rad", "must be > 0");
}

TeachMapBuilder::TeachMapBuilder(const TeachMapConfig& config, MapMetadata metadata)
    : config_(config) {
  config_.validate();
  map_.metadata = std::move(metadata);
}

Mat6 TeachMapBuilder::modelCovariance(const SE3& T_from_to) const {
  const double d = T_from_to.translation().norm();
  const double st =
      config_.edge_translation_sigma_floor_m + config_.edge_translation_sigma_fraction * d;
  const double sr =
      config_.edge_rotation_sigma_floor_rad + config_.edge_rotation_sigma_rad_per_m * d;
  Vec6 var;
  var << st * st, st * st, st * st, sr * sr, sr * sr, sr * sr;
  return var.asDiagonal();
}

SubmapId TeachMapBuilder::makeSubmap(VertexId vertex, const SE3& T_world_vertex,
                                     std::span<const Vec3> map_points_world) {
  const SE3 T_vertex_world = T_world_vertex.inverse();
  const double max2 = config_.submap_max_range_m * config_.submap_max_range_m;
  std::vector<Vec2> points;
  auto keep = [&](const Vec3& p_world) {
    const Vec3 p = T_vertex_world * p_world;
    if (p.head<2>().squaredNorm() <= max2) points.push_back(p.head<2>());
  };
  if (config_.submap_source == TeachMapConfig::SubmapSource::kSlidingMap) {
    points.reserve(map_points_world.size());
    for (const Vec3& p : map_points_world) keep(p);
  } else {
    // One point per cell of the vertex frame, the newest scan's first, with the number of scans
    // that returned the cell; then the cap (see submap_max_points). Deterministic: cells keep
    // their first-seen order, and the ranking is a stable sort.
    struct Cell {
      Vec2 p;
      int scans;
      int last_scan;
      double range2;
    };
    std::vector<Cell> kept;
    std::unordered_map<std::uint64_t, std::size_t> index;
    const double inv = config_.submap_voxel_m > 0.0 ? 1.0 / config_.submap_voxel_m : 0.0;
    int k = 0;
    for (const std::vector<Vec3>& scan : recent_scans_world_) {
      for (const Vec3& p_world : scan) {
        const Vec2 q = (T_vertex_world * p_world).head<2>();
        if (q.squaredNorm() > max2) continue;
        if (inv == 0.0) {
          kept.push_back({q, 1, k, q.squaredNorm()});
          continue;
        }
        const auto cx = static_cast<std::int64_t>(std::floor(q.x() * inv));
        const auto cy = static_cast<std::int64_t>(std::floor(q.y() * inv));
        const std::uint64_t key =
            (static_cast<std::uint64_t>(cx) << 32) ^ static_cast<std::uint32_t>(cy);
        const auto [it, fresh] = index.try_emplace(key, kept.size());
        if (fresh) {
          kept.push_back({q, 1, k, q.squaredNorm()});
        } else if (Cell& c = kept[it->second]; c.last_scan != k) {
          ++c.scans;
          c.last_scan = k;
        }
      }
      ++k;
    }
    const auto cap = static_cast<std::size_t>(config_.submap_max_points);
    if (cap > 0 && kept.size() > cap) {
      std::stable_sort(kept.begin(), kept.end(), [](const Cell& a, const Cell& b) {
        return a.scans != b.scans ? a.scans > b.scans : a.range2 < b.range2;
      });
      kept.resize(cap);
    }
    points.reserve(kept.size());
    for (const Cell& c : kept) points.push_back(c.p);
  }
  const auto id = static_cast<SubmapId>(map_.submaps.size());
  map_.submaps.push_back(Submap::fromPoints(id, vertex, points));
  return id;
}

SubmapId TeachMapBuilder::makeLidarSubmap(VertexId vertex, const SE3& T_world_vertex,
                                          const OdometryFrame& frame) {
  const SE3 T_vertex_world = T_world_vertex.inverse();
  const Mat3 C_vertex_world = T_vertex_world.rotation().matrix();
  const double max2 = config_.submap_max_range_m * config_.submap_max_range_m;
  struct Kept {
    Vec3 p, n;
    double range2;
  };
  std::vector<Kept> kept;
  const std::size_t n = std::min(frame.map_points_world.size(), frame.map_normals_world.size());
  kept.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 p = T_vertex_world * frame.map_points_world[i];
    if (p.squaredNorm() <= max2) {
      kept.push_back({p, C_vertex_world * frame.map_normals_world[i], p.squaredNorm()});
    }
  }
  const auto cap = static_cast<std::size_t>(config_.lidar_submap_max_points);
  if (cap > 0 && kept.size() > cap) {
    // Nearest first; equally near points by position, so the cut does not depend on the order
    // of the sliding map's voxels.
    std::sort(kept.begin(), kept.end(), [](const Kept& a, const Kept& b) {
      return std::tie(a.range2, a.p.x(), a.p.y(), a.p.z()) <
             std::tie(b.range2, b.p.x(), b.p.y(), b.p.z());
    });
    kept.resize(cap);
  }
  std::vector<Vec3> points, normals;
  points.reserve(kept.size());
  normals.reserve(kept.size());
  for (const Kept& k : kept) {
    points.push_back(k.p);
    normals.push_back(k.n);
  }
  const auto id = static_cast<SubmapId>(map_.submaps.size());
  map_.submaps.push_back(Submap::fromLidarPoints(id, vertex, points, normals));
  return id;
}

TeachUpdate TeachMapBuilder::add(const OdometryFrame& frame) {
  TeachUpdate update;
  PoseGraph& graph = map_.graph;
  if (graph.numVertices() > 0) {
    if (frame.increment_covariance) {
      // Compounding on the right (Barfoot 2017 §7.3.3): T_v_now = T_v_prev T_prev_now, so
      // Sigma_v_now = Ad(T_prev_now^-1) Sigma_v_prev Ad(T_prev_now^-1)^T + Sigma_increment.
      const Mat6 Ad = (last_T_world_robot_.inverse() * frame.T_world_robot).inverse().adjoint();
      pending_covariance_ = Ad * pending_covariance_ * Ad.transpose() + *frame.increment_covariance;
    } else {
      pending_has_covariance_ = false;
    }
  }
  last_T_world_robot_ = frame.T_world_robot;
  if (config_.submap_source == TeachMapConfig::SubmapSource::kRecentScans &&
      !frame.scan_points_robot.empty()) {
    std::vector<Vec3> world;
    world.reserve(frame.scan_points_robot.size());
    for (const Vec3& p : frame.scan_points_robot) world.push_back(frame.T_world_robot * p);
    recent_scans_world_.push_front(std::move(world));
    while (static_cast<int>(recent_scans_world_.size()) > config_.submap_scans)
      recent_scans_world_.pop_back();
  }
  if (graph.numVertices() > 0) {
    const Vertex& last = graph.vertices().back();
    const SE3 T_last_robot = last.T_world_vertex.inverse() * frame.T_world_robot;
    const bool far = T_last_robot.translation().norm() >= config_.vertex_translation_m ||
                     rotationAngle(T_last_robot) >= config_.vertex_rotation_deg * kDegToRad;
    if (!far) {
      update.vertex = last.id;
      return update;
    }
  }

  Vertex v;
  v.id = static_cast<VertexId>(graph.numVertices());
  v.stamp = frame.stamp;
  v.T_world_vertex = frame.T_world_robot;
  bool new_submap = last_submap_ < 0;
  if (!new_submap) {
    const SE3& T_world_s = graph.vertex(map_.submap(last_submap_).vertex_id).T_world_vertex;
    const SE3 T_s_robot = T_world_s.inverse() * frame.T_world_robot;
    new_submap = T_s_robot.translation().norm() > config_.submap_translation_m ||
                 rotationAngle(T_s_robot) > config_.submap_rotation_deg * kDegToRad;
  }
  if (new_submap) {
    last_submap_ = frame.map_normals_world.empty()
                       ? makeSubmap(v.id, v.T_world_vertex, frame.map_points_world)
                       : makeLidarSubmap(v.id, v.T_world_vertex, frame);
  }
  v.submap_id = last_submap_;
  v.T_vertex_submap = new_submap
                          ? SE3()
                          : v.T_world_vertex.inverse() *
                                graph.vertex(map_.submap(last_submap_).vertex_id).T_world_vertex;
  graph.addVertex(v);

  if (v.id > 0) {
    Edge e;
    e.from = v.id - 1;
    e.to = v.id;
    e.T_from_to = graph.vertex(e.from).T_world_vertex.inverse() * v.T_world_vertex;
    e.covariance = pending_has_covariance_ ? pending_covariance_ : modelCovariance(e.T_from_to);
    graph.addEdge(e);
  }
  pending_covariance_.setZero();
  pending_has_covariance_ = true;

  update.vertex_added = true;
  update.submap_added = new_submap;
  update.vertex = v.id;
  return update;
}

}  // namespace rtr::mapping
