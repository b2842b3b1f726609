// Route centreline: spline through control points, exact length scaling, uniform spacing,
// self-intersection detection.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "autonomy/common/config_error.hpp"
#include "autonomy/common/random.hpp"
#include "worlds/route_builder.hpp"

namespace rtr::worlds {
namespace {

RouteSpec circle(double radius, int n) {
  RouteSpec r;
  for (int k = 0; k < n; ++k) {
    const double a = 2 * std::numbers::pi * k / n;
    r.points.emplace_back(radius * std::cos(a), radius * std::sin(a));
  }
  return r;
}

TEST(RouteBuilder, SplineThroughCirclePointsHasCircleLength) {
  const Centerline c = buildCenterline(circle(20.0, 12));
  EXPECT_NEAR(c.length(), 2 * std::numbers::pi * 20.0, 0.01 * 2 * std::numbers::pi * 20.0);
  for (const auto& p : c.points()) EXPECT_NEAR(p.norm(), 20.0, 0.3);
}

TEST(RouteBuilder, ScalesToTheRequestedLengthWithUniformSpacing) {
  RouteSpec spec = circle(20.0, 12);
  spec.length_m = 373.0;
  spec.spacing_m = 0.25;
  const Centerline c = buildCenterline(spec);
  EXPECT_NEAR(c.length(), 373.0, 0.01);
  const auto& p = c.points();
  for (std::size_t k = 0; k < p.size(); ++k) {
    const double d = (p[(k + 1) % p.size()] - p[k]).norm();
    EXPECT_LE(d, 0.25 + 1e-9);
    EXPECT_GT(d, 0.24);
  }
}

TEST(RouteBuilder, OffsetPointsAreOnTheLeft) {
  const Centerline c = buildCenterline(circle(20.0, 12));  // counter-clockwise: left is inside
  for (double s : {0.0, 30.0, 77.0}) {
    EXPECT_NEAR(c.offsetPoint(s, 2.0).norm(), 18.0, 0.3);
    EXPECT_NEAR(c.tangentAt(s).norm(), 1.0, 1e-12);
  }
}

TEST(RouteBuilder, SelfIntersectingRouteIsRejected) {
  RouteSpec spec;
  spec.points = {{0, 0}, {20, 20}, {20, 0}, {0, 20}};  // a figure of eight
  try {
    buildCenterline(spec);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "points");
    EXPECT_NE(std::string(e.what()).find("crosses itself"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(findSelfIntersection(buildCenterline(circle(10.0, 8)).points()));
}

// The pairwise search the grid search replaced: the first a, then the first b, that cross.
std::optional<std::pair<std::size_t, std::size_t>> bruteForceIntersection(const std::vector<Eigen::Vector2d>& p) {
  const std::size_t n = p.size();
  auto cross = [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); };
  for (std::size_t a = 0; a < n; ++a) {
    for (std::size_t b = a + 2; b < n; ++b) {
      if (a == 0 && b == n - 1) continue;
      const auto &a0 = p[a], &a1 = p[(a + 1) % n], &b0 = p[b], &b1 = p[(b + 1) % n];
      const Eigen::AlignedBox2d box_a(a0.cwiseMin(a1), a0.cwiseMax(a1)), box_b(b0.cwiseMin(b1), b0.cwiseMax(b1));
      if (!box_a.intersects(box_b)) continue;
      if (cross(a1 - a0, b0 - a0) * cross(a1 - a0, b1 - a0) <= 0.0 &&
          cross(b1 - b0, a0 - b0) * cross(b1 - b0, a1 - b0) <= 0.0) {
        return std::make_pair(a, b);
      }
    }
  }
  return std::nullopt;
}

TEST(RouteBuilder, GridSearchFindsTheSameCrossingAsThePairwiseSearch) {
  Rng rng = makeRng(5, "test/worlds/self_intersection");
  int crossing = 0;
  for (int trial = 0; trial < 300; ++trial) {
    // Random closed polylines: star-shaped ones (simple) and free ones (mostly crossing), with
    // segments of very different lengths.
    const int n = 4 + static_cast<int>(rng.below(60));
    std::vector<Eigen::Vector2d> p;
    for (int k = 0; k < n; ++k) {
      if (trial % 2 == 0) {
        const double a = 2 * std::numbers::pi * k / n, r = rng.uniform(5.0, 50.0);
        p.emplace_back(r * std::cos(a), r * std::sin(a));
      } else {
        p.emplace_back(rng.uniform(-30.0, 30.0), rng.uniform(-30.0, 30.0) * (k % 7 == 0 ? 10.0 : 1.0));
      }
    }
    const auto expected = bruteForceIntersection(p);
    EXPECT_EQ(findSelfIntersection(p), expected) << "trial " << trial;
    crossing += expected.has_value();
  }
  EXPECT_GT(crossing, 100);
  EXPECT_LT(crossing, 300);
}

TEST(RouteBuilder, ThousandsOfControlPointsAreChecked) {
  // 8000 control points (512 k spline samples): the pairwise search took minutes.
  const Centerline c = buildCenterline(circle(2000.0, 8000));
  EXPECT_NEAR(c.length(), 2 * std::numbers::pi * 2000.0, 1.0);
}

TEST(RouteBuilder, RunawayRoutesAreRefusedNamingTheKey) {
  auto errorOf = [](const RouteSpec& spec) -> std::pair<std::string, std::string> {
    try {
      spec.validate();
    } catch (const ConfigError& e) {
      return {e.key(), e.what()};
    }
    return {"", "(no error)"};
  };
  RouteSpec spec = circle(20.0, 12);
  spec.length_m = 1e9;
  EXPECT_EQ(errorOf(spec).first, "length_m") << errorOf(spec).second;
  spec = circle(4000.0, 12);  // 25 km of centreline
  EXPECT_EQ(errorOf(spec).first, "points");
  EXPECT_NE(errorOf(spec).second.find("at most 20000 m"), std::string::npos) << errorOf(spec).second;
  spec = circle(20.0, 12);
  spec.points[3].x() = std::nan("");
  EXPECT_NE(errorOf(spec).second.find("point 3 (nan, "), std::string::npos) << errorOf(spec).second;
  spec = circle(20.0, 12);
  spec.points[2].y() = 1e30;
  EXPECT_NE(errorOf(spec).second.find("beyond 100000 m"), std::string::npos) << errorOf(spec).second;
  spec = circle(2000.0, 12);
  spec.spacing_m = 1e-4;
  EXPECT_EQ(errorOf(spec).first, "spacing_m");
  EXPECT_NE(errorOf(spec).second.find("centreline points; at most 400000"), std::string::npos) << errorOf(spec).second;
}

}  // namespace
}  // namespace rtr::worlds
