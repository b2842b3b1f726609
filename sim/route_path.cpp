#include "sim/route_path.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "autonomy/common/config_error.hpp"
#include "autonomy/common/lie_types.hpp"

namespace rtr::sim {

RoutePath::RoutePath(const worlds::Route& route, double smoothing_m) : closed_(route.closed) {
  // Drop repeated points (zero-length segments have no direction), keeping the smaller clearance.
  const bool has_clearance = route.clearance_m.size() == route.points.size() && !route.points.empty();
  for (std::size_t k = 0; k < route.points.size(); ++k) {
    const auto& p = route.points[k];
    if (pts_.empty() || (p - pts_.back()).norm() > 1e-6) {
      pts_.push_back(p);
      if (has_clearance) clearance_.push_back(route.clearance_m[k]);
    } else if (has_clearance) {
      clearance_.back() = std::min(clearance_.back(), route.clearance_m[k]);
    }
  }
  if (closed_ && pts_.size() > 1 && (pts_.front() - pts_.back()).norm() <= 1e-6) {
    pts_.pop_back();
    if (has_clearance) {
      clearance_.front() = std::min(clearance_.front(), clearance_.back());
      clearance_.pop_back();
    }
  }
  if (pts_.size() < 2) throw ConfigError("route", "a route needs at least two distinct points");
  if (closed_) {
    pts_.push_back(pts_.front());
    if (has_clearance) clearance_.push_back(clearance_.front());
  }
  s_.assign(pts_.size(), 0.0);
  for (std::size_t i = 1; i < pts_.size(); ++i) s_[i] = s_[i - 1] + (pts_[i] - pts_[i - 1]).norm();
  length_ = s_.back();

  // Curvature at each vertex: heading change over the window [s - h, s + h] divided by its length.
  const std::size_t n = pts_.size();
  kappa_.assign(n, 0.0);
  const double h = std::max(smoothing_m, 1e-3);
  for (std::size_t i = 0; i < n; ++i) {
    double lo = s_[i] - h, hi = s_[i] + h;
    if (!closed_) { lo = std::max(lo, 0.0); hi = std::min(hi, length_); }
    if (hi - lo < 1e-6) continue;
    const Eigen::Vector2d a = tangent(lo), b = tangent(hi);
    const double dtheta = std::atan2(a.x() * b.y() - a.y() * b.x(), a.dot(b));
    kappa_[i] = dtheta / (hi - lo);
  }
}

double RoutePath::wrap(double s) const {
  if (!closed_) return std::clamp(s, 0.0, length_);
  double w = std::fmod(s, length_);
  if (w < 0.0) w += length_;
  return w;
}

std::size_t RoutePath::segment(double s, double& s_local) const {
  const double w = wrap(s);
  auto it = std::upper_bound(s_.begin(), s_.end(), w);
  std::size_t i = it == s_.begin() ? 0 : static_cast<std::size_t>(it - s_.begin()) - 1;
  i = std::min(i, pts_.size() - 2);
  s_local = w - s_[i];
  return i;
}

Eigen::Vector2d RoutePath::point(double s) const {
  double u;
  const std::size_t i = segment(s, u);
  const double len = s_[i + 1] - s_[i];
  return pts_[i] + (pts_[i + 1] - pts_[i]) * (u / len);
}

Eigen::Vector2d RoutePath::tangent(double s) const {
  double u;
  const std::size_t i = segment(s, u);
  return (pts_[i + 1] - pts_[i]).normalized();
}

double RoutePath::curvature(double s) const {
  double u;
  const std::size_t i = segment(s, u);
  const double a = u / (s_[i + 1] - s_[i]);
  return (1.0 - a) * kappa_[i] + a * kappa_[i + 1];
}

double RoutePath::maxCurvatureAhead(double s, double ahead_m) const {
  double k = std::abs(curvature(s));
  for (double d = 0.25; d <= ahead_m; d += 0.25) k = std::max(k, std::abs(curvature(s + d)));
  return k;
}

double RoutePath::project(const Eigen::Vector2d& p, double s_hint, double back_m, double ahead_m) const {
  const double lo = closed_ ? s_hint - back_m : std::max(0.0, s_hint - back_m);
  const double hi = closed_ ? s_hint + ahead_m : std::min(length_, s_hint + ahead_m);
  // Walk the segments overlapping [lo, hi] by index, from the one holding lo; on a closed route
  // the arclength stays unwrapped around s_hint. (Stepping by arclength instead stalls when lo
  // falls within rounding error below a vertex: that segment's end then looks like no progress.)
  double u;
  std::size_t i = segment(lo, u);
  double seg_start = lo - u;  // unwrapped arclength of vertex i
  const std::size_t segments = pts_.size() - 1;
  double best_s = s_hint, best_d2 = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k <= segments && seg_start <= hi; ++k) {
    const Eigen::Vector2d a = pts_[i], d = pts_[i + 1] - pts_[i];
    const double len = s_[i + 1] - s_[i];
    const double tt = std::clamp((p - a).dot(d) / (len * len), 0.0, 1.0);
    const double cand = std::clamp(seg_start + tt * len, lo, hi);
    const double local = std::clamp(cand - seg_start, 0.0, len);
    const double d2 = (a + d * (local / len) - p).squaredNorm();
    if (d2 < best_d2) { best_d2 = d2; best_s = cand; }
    seg_start += len;
    if (++i == segments) {
      if (!closed_) break;
      i = 0;
    }
  }
  return best_s;
}

double RoutePath::projectGlobal(const Eigen::Vector2d& p) const {
  return wrap(project(p, 0.5 * length_, 0.5 * length_, 0.5 * length_ - 1e-9));
}

double RoutePath::clearance(double s) const {
  if (clearance_.empty()) return std::numeric_limits<double>::infinity();
  double u;
  const std::size_t i = segment(s, u);
  const double a = u / (s_[i + 1] - s_[i]);
  return (1.0 - a) * clearance_[i] + a * clearance_[i + 1];
}

double RoutePath::minClearance(double from_s, double to_s) const {
  if (clearance_.empty()) return std::numeric_limits<double>::infinity();
  if (!closed_) {
    from_s = std::clamp(from_s, 0.0, length_);
    to_s = std::clamp(to_s, 0.0, length_);
  }
  double best = std::min(clearance(from_s), clearance(to_s));
  // The route points inside (from_s, to_s), walked by index from the segment holding from_s.
  double u;
  std::size_t i = segment(from_s, u);
  double s_next = from_s - u + (s_[i + 1] - s_[i]);  // unwrapped arclength of point i + 1
  const std::size_t segments = pts_.size() - 1;
  for (std::size_t k = 0; k <= segments && s_next < to_s; ++k) {
    best = std::min(best, clearance_[i + 1]);
    if (++i == segments) {
      if (!closed_) break;
      i = 0;
    }
    s_next += s_[i + 1] - s_[i];
  }
  return best;
}

double RoutePath::lateralOffset(const Eigen::Vector2d& p, double s) const {
  return (p - point(s)).dot(normal(s));
}

}  // namespace rtr::sim
