// KITTI-style drift on synthetic trajectories with a known drift: a 1% scale error gives exactly
// 1% translational drift; a heading error growing 0.01 deg per metre gives 0.01 deg/m rotational
// drift (and the translational drift its chord predicts); a perfect estimate gives zero; the
// planar (SE(2)) drift ignores the pitch and height a 2-D radar cannot see.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "tools/eval/odometry_drift.hpp"

namespace rtr::eval {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// 1000 m at 1 m per frame along a gentle S curve.
std::vector<SE3> groundTruth() {
  std::vector<SE3> out{SE3::fromXyYaw(5.0, -3.0, 0.2)};
  for (int k = 0; k < 1000; ++k) {
    out.push_back(out.back() *
                  SE3::exp((Vec6() << 1.0, 0, 0, 0, 0, 0.01 * std::sin(0.01 * k)).finished()));
  }
  return out;
}

TEST(KittiDrift, PerfectEstimateHasNoDrift) {
  const auto gt = groundTruth();
  // The estimate lives in its own frame: only relative motion counts.
  std::vector<SE3> est;
  for (const SE3& T : gt) est.push_back(SE3::fromXyYaw(-100, 40, 1.0) * T);
  const DriftResult d = kittiDrift(gt, est);
  EXPECT_EQ(d.segments, 440);  // 101 starts; those with L metres left
  EXPECT_LT(d.translational_drift_pct, 1e-9);
  EXPECT_LT(d.rotational_drift_deg_per_m, 1e-9);
}

TEST(KittiDrift, ScaleErrorIsTranslationalDrift) {
  // On a straight line (chord = path length) a 1% scale error is exactly 1% drift.
  std::vector<SE3> gt;
  for (int k = 0; k <= 1000; ++k) gt.push_back(SE3::fromXyYaw(k, 0.0, 0.0));  // exact 1 m steps
  std::vector<SE3> est;
  for (const SE3& T : gt) est.push_back(SE3(T.rotation(), 1.01 * T.translation()));
  const DriftResult d = kittiDrift(gt, est);
  EXPECT_NEAR(d.translational_drift_pct, 1.0, 1e-6);
  EXPECT_NEAR(d.rotational_drift_deg_per_m, 0.0, 1e-9);
}

TEST(KittiDrift, HeadingRateErrorIsRotationalDrift) {
  // A straight line driven with the estimate turning 0.01 deg per metre: over a segment of L metres
  // the relative rotation error is 0.01 L deg and the end-point error the chord of that arc.
  std::vector<SE3> gt, est;
  const double bias = 0.01 * kDeg;  // rad per metre
  for (int k = 0; k <= 1000; ++k) {
    gt.push_back(SE3::fromXyYaw(k, 0.0, 0.0));
    const double a = bias * k;
    // Arc of curvature `bias`: position (sin(a), 1 - cos(a)) / bias, heading a.
    est.push_back(SE3::fromXyYaw(std::sin(a) / bias, (1.0 - std::cos(a)) / bias, a));
  }
  const DriftResult d = kittiDrift(gt, est);
  EXPECT_NEAR(d.rotational_drift_deg_per_m, 0.01, 1e-9);
  // Chord error for the arc of length L: |(L, 0) - 2 sin(bL/2)/b (cos(bL/2), sin(bL/2))| ~ b L^2 /
  // 2, rotated into the start frame: mean over the lengths of (b L / 2) * 100 %.
  double expected = 0.0;
  int n = 0;
  for (int start = 0; start <= 1000; start += 10) {
    for (double L = 100; L <= 800; L += 100) {
      if (start + L > 1000) continue;
      const double a = bias * L;
      const Vec2 chord_est(std::sin(a) / bias, (1 - std::cos(a)) / bias);
      // E = (est_rel)^-1 gt_rel: translation = R(-a) ((L, 0) - chord_est).
      const Vec2 diff = Vec2(L, 0) - chord_est;
      expected += diff.norm() / L;
      ++n;
    }
  }
  EXPECT_EQ(d.segments, n);
  EXPECT_NEAR(d.translational_drift_pct, 100.0 * expected / n, 1e-6);
}

TEST(KittiDrift, ShortTrajectoryHasNoSegment) {
  std::vector<SE3> gt;
  for (int k = 0; k < 50; ++k) gt.push_back(SE3::fromXyYaw(k, 0, 0));
  EXPECT_EQ(kittiDrift(gt, gt).segments, 0);
  EXPECT_THROW(kittiDrift(gt, std::vector<SE3>(3)), std::invalid_argument);
}

// A robot pitching by up to 2 degrees in potholes on flat ground against a planar estimate of
// the same horizontal motion: in SE(3) each segment start's pitch tilts the whole segment (about
// L sin(pitch) of height error), in SE(2) there is no drift.
TEST(KittiDrift, PlanarDriftIgnoresPitchAndHeight) {
  const auto flat = groundTruth();
  std::vector<SE3> gt;
  for (std::size_t k = 0; k < flat.size(); ++k) {
    const double pitch = 2.0 * kDeg * std::sin(0.7 * static_cast<double>(k));
    gt.emplace_back(flat[k].rotation() * SO3::exp(Vec3(0, pitch, 0)), flat[k].translation());
  }
  const DriftResult d3 = kittiDrift(gt, flat);
  const DriftResult d2 = kittiDrift(planarPoses(gt), planarPoses(flat));
  EXPECT_GT(d3.translational_drift_pct, 1.0);
  EXPECT_LT(d2.translational_drift_pct, 1e-6);
  EXPECT_LT(d2.rotational_drift_deg_per_m, 1e-9);
  const SE3 P = planarPoses({SE3(SO3::exp(Vec3(0.1, -0.2, 0.7)), Vec3(1, 2, 3))}).front();
  EXPECT_NEAR(P.translation().z(), 0.0, 1e-15);
  EXPECT_NEAR(std::abs(P.rotation().log().z()), 0.7, 0.05);  // the heading, roll and pitch gone
  EXPECT_NEAR(P.rotation().log().head<2>().norm(), 0.0, 1e-12);
}

}  // namespace
}  // namespace rtr::eval
