// RoutePath projection: the windowed projection the route pilot calls every control tick must find
// the closest route point inside its window wherever the hint lies, in particular exactly on a
// vertex (where the projection of a point outside a bend lands) and within rounding error of one.
#include "sim/route_path.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "autonomy/common/random.hpp"
#include "tests/sim/fakes.hpp"

namespace rtr::sim {
namespace {

using test::roundedRectangle;

/// A closed route with vertices every 0.25 m along a curve that never repeats a direction, so the
/// cumulative arclengths are sums of rounded lengths (as in the generated worlds, whose routes are
/// resampled every 0.25 m and then scaled to an exact length).
worlds::Route wavyLoop(double radius_m, double amplitude_m, int points) {
  worlds::Route route;
  route.name = "wavy";
  for (int i = 0; i < points; ++i) {
    const double a = 2.0 * std::numbers::pi * i / points;
    const double r = radius_m + amplitude_m * std::sin(5.0 * a);
    route.points.emplace_back(r * std::cos(a), r * std::sin(a));
  }
  route.clearance_m.assign(route.points.size(), 1.0);
  return route;
}

/// Distance from p to the closed polyline, over every segment (independent of RoutePath).
double distanceToLoop(const worlds::Route& route, const Eigen::Vector2d& p) {
  double best = 1e300;
  for (std::size_t k = 0; k < route.points.size(); ++k) {
    const Eigen::Vector2d a = route.points[k], b = route.points[(k + 1) % route.points.size()];
    const double t = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
    best = std::min(best, (a + t * (b - a) - p).norm());
  }
  return best;
}

/// For every vertex, and for hints just below, at and just above it, a point 0.1 m further along
/// the route must project 0.1 m ahead of the hint (the pilot's back 1 m / ahead 3 m window).
int countLostProjections(const worlds::Route& route) {
  const RoutePath path(route);
  int lost = 0;
  double s_vertex = 0.0;
  for (int lap = 0; lap < 2; ++lap) {
    for (std::size_t k = 0; k < route.points.size(); ++k) {
      const std::size_t next = (k + 1) % route.points.size();
      for (const double eps : {-1e-12, 0.0, 1e-12}) {
        const double hint = s_vertex + eps;
        const double got = path.project(path.point(hint + 0.1), hint, 1.0, 3.0);
        if (std::abs(got - (hint + 0.1)) > 1e-6) ++lost;
      }
      s_vertex += (route.points[next] - route.points[k]).norm();
    }
  }
  return lost;
}

TEST(RoutePath, ProjectionFromAHintOnAVertexFindsThePointAhead) {
  EXPECT_EQ(countLostProjections(roundedRectangle(20.0, 10.0, 3.0)), 0);
  EXPECT_EQ(countLostProjections(wavyLoop(30.0, 2.0, 900)), 0);
}

TEST(RoutePath, PilotTrackingAcrossVerticesAdvancesMonotonically) {
  // What the pilot does: a point moving along the route in 0.1 m steps (0.1 s at 1 m/s), offset
  // sideways so that it lands in the wedge outside each bend (projection exactly on a vertex),
  // and each projection is the next tick's hint.
  const worlds::Route route = wavyLoop(30.0, 2.0, 900);
  const RoutePath path(route);
  for (const double offset : {-0.1, 0.0, 0.1}) {
    double s = path.projectGlobal(route.points.front());
    const double s0 = s;
    for (int tick = 1; tick <= static_cast<int>(1.5 * path.length() / 0.1); ++tick) {
      const double s_true = s0 + 0.1 * tick;
      const Eigen::Vector2d p = path.point(s_true) + offset * path.normal(s_true);
      const double next = path.project(p, s, 1.0, 3.0);
      ASSERT_GT(next, s) << "offset " << offset << " tick " << tick;
      ASSERT_NEAR(next, s_true, 0.05) << "offset " << offset << " tick " << tick;
      s = next;
    }
  }
}

TEST(RoutePath, ProjectionStaysInItsWindowAndMatchesBruteForceInside) {
  const worlds::Route route = wavyLoop(20.0, 1.5, 600);
  const RoutePath path(route);
  Rng rng = makeRng(3, "tests/sim/route_path");
  for (int i = 0; i < 500; ++i) {
    const double s_true = rng.uniform(0.0, 2.0 * path.length());
    const Eigen::Vector2d p = path.point(s_true) + rng.uniform(-1.0, 1.0) * path.normal(s_true);
    // A hint close enough that the closest point lies inside the window.
    const double hint = s_true - 0.5;
    const double got = path.project(p, hint, 1.0, 3.0);
    ASSERT_GE(got, hint - 1.0);
    ASSERT_LE(got, hint + 3.0);
    ASSERT_NEAR((path.point(got) - p).norm(), distanceToLoop(route, p), 1e-9);
    // A window that excludes the closest point returns its nearer end.
    const double far = path.project(p, s_true + 5.0, 1.0, 3.0);
    ASSERT_NEAR(far, s_true + 4.0, 0.3);
  }
}

TEST(RoutePath, GlobalProjectionAndOpenRoutes) {
  worlds::Route route = roundedRectangle(20.0, 10.0, 3.0);
  const RoutePath closed(route);
  EXPECT_NEAR(closed.projectGlobal(Eigen::Vector2d(10.0, -0.5)), 7.0, 1e-9);
  route.closed = false;
  const RoutePath open(route);
  // The window is clamped to [0, length]: behind the start is the start.
  EXPECT_NEAR(open.project(Eigen::Vector2d(-2.0, -1.0), 0.5, 1.0, 3.0), 0.0, 1e-12);
  EXPECT_NEAR(open.project(Eigen::Vector2d(10.0, 0.2), 6.0, 1.0, 3.0), 7.0, 1e-9);
  const double end = open.length();
  const std::size_t n = route.points.size();
  const Eigen::Vector2d beyond =
      route.points[n - 1] + 0.5 * (route.points[n - 1] - route.points[n - 2]).normalized();
  EXPECT_NEAR(open.project(beyond, end - 0.5, 1.0, 3.0), end, 1e-9);
}

// Clearance: linear between route points, the least over a window equals brute-force sampling
// (also across the closing point of a loop), and a route without clearance has no limit.
TEST(RoutePath, ClearanceInterpolatesAndItsWindowMinimumMatchesSampling) {
  worlds::Route route = wavyLoop(20.0, 2.0, 400);
  for (std::size_t k = 0; k < route.clearance_m.size(); ++k) route.clearance_m[k] = 0.5 + 0.4 * std::sin(0.37 * k);
  const RoutePath path(route);
  EXPECT_NEAR(path.clearance(0.0), route.clearance_m[0], 1e-12);
  const double s1 = (route.points[1] - route.points[0]).norm();
  EXPECT_NEAR(path.clearance(0.5 * s1), 0.5 * (route.clearance_m[0] + route.clearance_m[1]), 1e-9);
  Rng rng = makeRng(5, "test/route_path/clearance");
  for (int trial = 0; trial < 200; ++trial) {
    const double from = rng.uniform(-path.length(), 2.0 * path.length());
    const double to = from + rng.uniform(0.0, 6.0);
    double sampled = std::numeric_limits<double>::infinity();
    for (double s = from; s <= to; s += 1e-3) sampled = std::min(sampled, path.clearance(s));
    sampled = std::min(sampled, path.clearance(to));
    EXPECT_NEAR(path.minClearance(from, to), sampled, 1e-3) << from << " " << to;
  }
  route.clearance_m.clear();
  EXPECT_TRUE(std::isinf(RoutePath(route).minClearance(0.0, 5.0)));
}

}  // namespace
}  // namespace rtr::sim
