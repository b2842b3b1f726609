#include "autonomy/mapping/teach_path.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "autonomy/mapping/teach_map.hpp"

namespace rtr::mapping {

double TeachMap::teachLengthM() const {
  double length = 0.0;
  for (const Edge& e : graph.edges()) length += e.T_from_to.translation().norm();
  return length;
}

namespace {
std::vector<Vec2> planarPositions(const PoseGraph& graph) {
  std::vector<Vec2> out;
  out.reserve(graph.numVertices());
  for (const Vertex& v : graph.vertices()) out.push_back(v.T_world_vertex.translation().head<2>());
  return out;
}
}  // namespace

TeachPath::TeachPath(const PoseGraph& graph) : TeachPath(planarPositions(graph)) {}

TeachPath::TeachPath(std::vector<Vec2> positions_world) : positions_(std::move(positions_world)) {
  arclength_.reserve(positions_.size());
  double s = 0.0;
  for (std::size_t k = 0; k < positions_.size(); ++k) {
    if (k > 0) s += (positions_[k] - positions_[k - 1]).norm();
    arclength_.push_back(s);
  }
}

PathProjection TeachPath::project(const Vec2& p, int first, int last) const {
  PathProjection out;
  const int n_seg = static_cast<int>(positions_.size()) - 1;
  if (positions_.empty()) return out;
  if (n_seg == 0) {
    out.segment = 0;
    out.lateral_m = (p - positions_[0]).norm();
    out.distance_m = out.lateral_m;
    return out;
  }
  first = std::clamp(first, 0, n_seg - 1);
  last = last < 0 ? n_seg - 1 : std::clamp(last, first, n_seg - 1);
  double best_d2 = std::numeric_limits<double>::infinity();
  for (int k = first; k <= last; ++k) {
    const Vec2& a = positions_[k];
    const Vec2 ab = positions_[k + 1] - a;
    const double len2 = ab.squaredNorm();
    const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    const double d2 = (a + t * ab - p).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      out.segment = k;
      const double len = std::sqrt(len2);
      // Perpendicular distance to the segment's line: the cross product of the unit direction
      // with (p - a); equal to the clamped distance whenever the foot lies on the segment.
      out.lateral_m = len > 0.0 ? (ab.x() * (p - a).y() - ab.y() * (p - a).x()) / len : (p - a).norm();
      out.along_m = arclength_[k] + t * len;
      out.distance_m = std::sqrt(d2);
    }
  }
  return out;
}

}  // namespace rtr::mapping
