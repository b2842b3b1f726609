#include "worlds/route_builder.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "autonomy/common/config_error.hpp"
#include "worlds/geometry_2d.hpp"

namespace rtr::worlds {
namespace {

using Vec2 = Eigen::Vector2d;

// Centripetal Catmull-Rom (alpha = 0.5) between p1 and p2, Barry-Goldman pyramid form.
Vec2 catmullRom(const Vec2& p0, const Vec2& p1, const Vec2& p2, const Vec2& p3, double u) {
  auto knot = [](double t, const Vec2& a, const Vec2& b) {
    return t + std::max(std::sqrt((b - a).norm()), 1e-6);
  };
  const double t0 = 0.0, t1 = knot(t0, p0, p1), t2 = knot(t1, p1, p2), t3 = knot(t2, p2, p3);
  const double t = t1 + u * (t2 - t1);
  const Vec2 a1 = (t1 - t) / (t1 - t0) * p0 + (t - t0) / (t1 - t0) * p1;
  const Vec2 a2 = (t2 - t) / (t2 - t1) * p1 + (t - t1) / (t2 - t1) * p2;
  const Vec2 a3 = (t3 - t) / (t3 - t2) * p2 + (t - t2) / (t3 - t2) * p3;
  const Vec2 b1 = (t2 - t) / (t2 - t0) * a1 + (t - t0) / (t2 - t0) * a2;
  const Vec2 b2 = (t3 - t) / (t3 - t1) * a2 + (t - t1) / (t3 - t1) * a3;
  return (t2 - t) / (t2 - t1) * b1 + (t - t1) / (t2 - t1) * b2;
}

std::vector<Vec2> sampleSpline(const std::vector<Vec2>& c, int per_segment) {
  const std::size_t n = c.size();
  std::vector<Vec2> out;
  out.reserve(n * per_segment);
  for (std::size_t k = 0; k < n; ++k) {
    const Vec2& p0 = c[(k + n - 1) % n];
    const Vec2& p1 = c[k];
    const Vec2& p2 = c[(k + 1) % n];
    const Vec2& p3 = c[(k + 2) % n];
    for (int j = 0; j < per_segment; ++j) out.push_back(catmullRom(p0, p1, p2, p3, double(j) / per_segment));
  }
  return out;
}

double closedLength(const std::vector<Vec2>& p) {
  double L = 0.0;
  for (std::size_t k = 0; k < p.size(); ++k) L += (p[(k + 1) % p.size()] - p[k]).norm();
  return L;
}

std::vector<Vec2> resample(const std::vector<Vec2>& dense, double spacing) {
  const double L = closedLength(dense);
  const std::size_t n = std::max<std::size_t>(8, static_cast<std::size_t>(std::ceil(L / spacing)));
  const double step = L / static_cast<double>(n);
  std::vector<Vec2> out;
  out.reserve(n);
  double s_seg = 0.0;  // arclength at the start of segment k
  std::size_t k = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double s = step * static_cast<double>(i);
    Vec2 a = dense[k], b = dense[(k + 1) % dense.size()];
    double seg = (b - a).norm();
    while (s > s_seg + seg && k + 1 < dense.size()) {
      s_seg += seg;
      ++k;
      a = dense[k];
      b = dense[(k + 1) % dense.size()];
      seg = (b - a).norm();
    }
    const double u = seg > 0 ? std::clamp((s - s_seg) / seg, 0.0, 1.0) : 0.0;
    out.push_back(a + u * (b - a));
  }
  return out;
}

double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

bool segmentsCross(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  const double d1 = cross(b - a, c - a), d2 = cross(b - a, d - a);
  const double d3 = cross(d - c, a - c), d4 = cross(d - c, b - c);
  // Touching counts: the callers only compare segments that share no end point.
  return d1 * d2 <= 0.0 && d3 * d4 <= 0.0;
}

}  // namespace

Centerline::Centerline(std::vector<Vec2> points) : points_(std::move(points)) {
  s_.resize(points_.size());
  double s = 0.0;
  for (std::size_t k = 0; k < points_.size(); ++k) {
    s_[k] = s;
    s += (points_[(k + 1) % points_.size()] - points_[k]).norm();
  }
  length_ = s;
}

std::size_t Centerline::segmentAt(double& s) const {
  s = std::fmod(s, length_);
  if (s < 0) s += length_;
  const auto it = std::upper_bound(s_.begin(), s_.end(), s);
  const std::size_t k = static_cast<std::size_t>(std::max<std::ptrdiff_t>(0, (it - s_.begin()) - 1));
  s -= s_[k];
  return k;
}

Vec2 Centerline::pointAt(double s) const {
  const std::size_t k = segmentAt(s);
  const Vec2& a = points_[k];
  const Vec2& b = points_[(k + 1) % points_.size()];
  const double seg = (b - a).norm();
  return seg > 0 ? Vec2(a + (s / seg) * (b - a)) : a;
}

Vec2 Centerline::tangentAt(double s) const {
  const std::size_t k = segmentAt(s);
  const std::size_t n = points_.size();
  // Central difference over the neighbouring points: smooth, unlike a per-segment direction.
  const Vec2 d = points_[(k + 1) % n] - points_[(k + n - 1) % n];
  return d.normalized();
}

Vec2 Centerline::leftNormalAt(double s) const {
  const Vec2 t = tangentAt(s);
  return Vec2(-t.y(), t.x());
}

Vec2 Centerline::offsetPoint(double s, double offset) const {
  return pointAt(s) + offset * leftNormalAt(s);
}

std::optional<std::pair<std::size_t, std::size_t>> findSelfIntersection(const std::vector<Vec2>& p) {
  const std::size_t n = p.size();
  if (n < 4) return std::nullopt;
  auto boxOf = [&](std::size_t k) {
    const Vec2& a = p[k];
    const Vec2& b = p[(k + 1) % n];
    return Eigen::AlignedBox2d(a.cwiseMin(b), a.cwiseMax(b));
  };
  // Segments binned in a grid of about 4 segment lengths (at most 512 x 512 cells), so each
  // segment is tested against its neighbours only: O(n) for a route, where testing every pair
  // took minutes for a few thousand control points. The answer is the same as the pairwise
  // search's: the crossing with the smallest a, and for it the smallest b.
  Eigen::AlignedBox2d all;
  double total = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    all.extend(p[k]);
    total += (p[(k + 1) % n] - p[k]).norm();
  }
  const double cell = std::max({4.0 * total / static_cast<double>(n), all.sizes().maxCoeff() / 512.0, 1e-9});
  GridIndex grid(all, cell);
  for (std::size_t k = 0; k < n; ++k) grid.insert(static_cast<int>(k), boxOf(k));
  std::vector<std::size_t> seen(n, n);  // seen[b] == a: b was tested against a already
  for (std::size_t a = 0; a < n; ++a) {
    const Vec2& a0 = p[a];
    const Vec2& a1 = p[(a + 1) % n];
    const Eigen::AlignedBox2d box_a = boxOf(a);
    std::size_t best = n;
    grid.forEachNear(box_a.center(), 0.5 * box_a.sizes().maxCoeff(), [&](int item) {
      const auto b = static_cast<std::size_t>(item);
      if (b < a + 2 || b >= best || seen[b] == a) return;
      seen[b] = a;
      if (a == 0 && b == n - 1) return;  // adjacent through the closing segment
      if (!box_a.intersects(boxOf(b))) return;
      if (segmentsCross(a0, a1, p[b], p[(b + 1) % n])) best = b;
    });
    if (best < n) return std::make_pair(a, best);
  }
  return std::nullopt;
}

Centerline buildCenterline(const RouteSpec& spec) {
  std::vector<Vec2> control = spec.points;
  constexpr int kSamplesPerSegment = 64;
  if (spec.length_m > 0.0) {
    // Scaling the control points scales the spline about the same centre (it is affine-invariant).
    Vec2 centroid = Vec2::Zero();
    for (const auto& p : control) centroid += p;
    centroid /= static_cast<double>(control.size());
    const double scale = spec.length_m / closedLength(sampleSpline(control, kSamplesPerSegment));
    for (auto& p : control) p = centroid + scale * (p - centroid);
  }
  const std::vector<Vec2> dense = sampleSpline(control, kSamplesPerSegment);
  const double length = closedLength(dense);
  if (!(length <= limits::kMaxRouteLengthM)) {
    char text[160];
    std::snprintf(text, sizeof text, "the route centreline is %.0f m long; at most %.0f m", length,
                  limits::kMaxRouteLengthM);
    throw ConfigError(spec.length_m > 0.0 ? "length_m" : "points", text);
  }
  if (!(length / spec.spacing_m <= limits::kMaxRoutePoints)) {
    char text[160];
    std::snprintf(text, sizeof text,
                  "a %.0f m route at this spacing has %.3g centreline points; at most %.0f", length,
                  length / spec.spacing_m, limits::kMaxRoutePoints);
    throw ConfigError("spacing_m", text);
  }
  if (const auto hit = findSelfIntersection(dense)) {
    const Vec2 where = dense[hit->first];
    char text[160];
    std::snprintf(text, sizeof text,
                  "the route centreline crosses itself near (%.1f, %.1f) m: reorder the control "
                  "points",
                  where.x(), where.y());
    throw ConfigError("points", text);
  }
  return Centerline(resample(dense, spec.spacing_m));
}

}  // namespace rtr::worlds
