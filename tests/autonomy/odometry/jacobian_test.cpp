// Every Jacobian of the odometry against central finite differences on seeded random states:
// the WNOA prior (eq. 2), GP interpolation and extrapolation (eqs. 3-4), the point residual
// through the GP pose (eq. 9, point-to-point and point-to-line), and the gyro yaw-increment factor
// (eq. 7) with respect to both poses and to the preintegrated yaw (the gyro bias term).
#include <gtest/gtest.h>

#include "autonomy/common/random.hpp"
#include "autonomy/odometry/continuous_icp.hpp"
#include "autonomy/odometry/gyro_factors.hpp"
#include "autonomy/odometry/wnoa_trajectory.hpp"

namespace rtr::odometry {
namespace {

constexpr int kSamples = 200;
constexpr double kStep = 1e-6;
constexpr double kTol = 1e-6;

Vec6 randomVec6(Rng& rng, double trans, double rot) {
  Vec6 v;
  for (int i = 0; i < 3; ++i) v(i) = rng.uniform(-trans, trans);
  for (int i = 3; i < 6; ++i) v(i) = rng.uniform(-rot, rot);
  return v;
}

// A pair of states 0.25 s apart with velocities of a fast Warthog (up to 2 m/s, 1 rad/s) and
// poses not on the constant-velocity path.
std::pair<TrajectoryState, TrajectoryState> randomPair(Rng& rng) {
  TrajectoryState x1{Time::fromSeconds(10.0), SE3::exp(randomVec6(rng, 20.0, 3.0)),
                     randomVec6(rng, 2.0, 1.0)};
  TrajectoryState x2{Time::fromSeconds(10.25),
                     x1.T_world_robot * SE3::exp(randomVec6(rng, 0.6, 0.3)),
                     randomVec6(rng, 2.0, 1.0)};
  return {x1, x2};
}

TrajectoryState perturb(const TrajectoryState& x, const Eigen::Matrix<double, 12, 1>& d) {
  return {x.stamp, x.T_world_robot * SE3::exp(d.head<6>()), x.w_robot + d.tail<6>()};
}

template <class M>
double relErr(const M& a, const M& b) {
  return (a - b).norm() / std::max(1.0, b.norm());
}

TEST(Jacobians, WnoaPrior) {
  Rng rng = makeRng(11, "test/jac_prior");
  for (int s = 0; s < kSamples; ++s) {
    auto [x1, x2] = randomPair(rng);
    const PriorError p = wnoaPriorError(x1, x2);
    Mat12 fd1, fd2;
    for (int k = 0; k < 12; ++k) {
      Vec12 d = Vec12::Zero();
      d(k) = kStep;
      fd1.col(k) =
          (wnoaPriorError(perturb(x1, d), x2).error - wnoaPriorError(perturb(x1, -d), x2).error) /
          (2 * kStep);
      fd2.col(k) =
          (wnoaPriorError(x1, perturb(x2, d)).error - wnoaPriorError(x1, perturb(x2, -d)).error) /
          (2 * kStep);
    }
    ASSERT_LT(relErr(p.J_x1, fd1), kTol) << s;
    ASSERT_LT(relErr(p.J_x2, fd2), kTol) << s;
  }
}

TEST(Jacobians, GpInterpolationAndExtrapolation) {
  Rng rng = makeRng(12, "test/jac_interp");
  for (int s = 0; s < kSamples; ++s) {
    auto [x1, x2] = randomPair(rng);
    const Time t = x1.stamp + Time::fromSeconds(rng.uniform(0.0, 0.25));
    const GpPose<24> g = interpolatePose(x1, x2, t);
    Eigen::Matrix<double, 6, 24> fd;
    for (int k = 0; k < 24; ++k) {
      Vec12 d = Vec12::Zero();
      d(k % 12) = kStep;
      auto at = [&](const Vec12& dd) {
        return k < 12 ? interpolatePose(perturb(x1, dd), x2, t).T_world_robot
                      : interpolatePose(x1, perturb(x2, dd), t).T_world_robot;
      };
      // T(x + d) = T exp(J d): the column is log(T^-1 T(x + d)) / step.
      fd.col(k) =
          ((g.T_world_robot.inverse() * at(d)).log() - (g.T_world_robot.inverse() * at(-d)).log()) /
          (2 * kStep);
    }
    ASSERT_LT(relErr(g.J, fd), kTol) << s;

    const Time te = x2.stamp + Time::fromSeconds(rng.uniform(-0.125, 0.125));
    const GpPose<12> e = extrapolatePose(x2, te);
    Eigen::Matrix<double, 6, 12> fde;
    for (int k = 0; k < 12; ++k) {
      Vec12 d = Vec12::Zero();
      d(k) = kStep;
      fde.col(k) =
          ((e.T_world_robot.inverse() * extrapolatePose(perturb(x2, d), te).T_world_robot).log() -
           (e.T_world_robot.inverse() * extrapolatePose(perturb(x2, -d), te).T_world_robot).log()) /
          (2 * kStep);
    }
    ASSERT_LT(relErr(e.J, fde), kTol) << s;
  }
}

TEST(Jacobians, PointResidualThroughGpPose) {
  Rng rng = makeRng(13, "test/jac_point");
  for (int s = 0; s < kSamples; ++s) {
    auto [x1, x2] = randomPair(rng);
    const Vec3 p_robot(rng.uniform(-60, 60), rng.uniform(-60, 60), rng.uniform(0.5, 2.0));
    const Vec3 p_map(rng.uniform(-60, 60), rng.uniform(-60, 60), rng.uniform(-1, 1));
    // Before the state (interpolated) and after it (extrapolated).
    for (double dt : {-0.1, 0.1}) {
      const Time t = x2.stamp + Time::fromSeconds(dt);
      const GpPose<12> pose = poseAtPointTime(x2, &x1, t);
      Eigen::Matrix<double, 3, 6> Je;
      pointError(p_map, p_robot, pose.T_world_robot, &Je);
      // Point-to-point (P = I) and point-to-line (P = I - l l^T, l a random unit direction).
      const Vec3 l =
          Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-0.2, 0.2)).normalized();
      for (const Mat3& P : {Mat3(Mat3::Identity()), Mat3(Mat3::Identity() - l * l.transpose())}) {
        const Eigen::Matrix<double, 3, 12> J = P * Je * pose.J;
        Eigen::Matrix<double, 3, 12> fd;
        for (int k = 0; k < 12; ++k) {
          Vec12 d = Vec12::Zero();
          d(k) = kStep;
          auto err = [&](const Vec12& dd) {
            return Vec3(P * pointError(p_map, p_robot,
                                       poseAtPointTime(perturb(x2, dd), &x1, t).T_world_robot,
                                       nullptr));
          };
          fd.col(k) = (err(d) - err(-d)) / (2 * kStep);
        }
        ASSERT_LT(relErr(J, fd), kTol) << s << " dt " << dt;
      }
    }
  }
}

TEST(Jacobians, GyroYawIncrement) {
  Rng rng = makeRng(14, "test/jac_gyro");
  for (int s = 0; s < kSamples; ++s) {
    auto [x1, x2] = randomPair(rng);
    const double dpsi = rng.uniform(-0.3, 0.3);
    const YawIncrementError y = yawIncrementError(x1.T_world_robot, x2.T_world_robot, dpsi);
    Eigen::Matrix<double, 1, 6> fd1, fd2;
    for (int k = 0; k < 6; ++k) {
      Vec6 d = Vec6::Zero();
      d(k) = kStep;
      fd1(k) = (yawIncrementError(x1.T_world_robot * SE3::exp(d), x2.T_world_robot, dpsi).error -
                yawIncrementError(x1.T_world_robot * SE3::exp(-d), x2.T_world_robot, dpsi).error) /
               (2 * kStep);
      fd2(k) = (yawIncrementError(x1.T_world_robot, x2.T_world_robot * SE3::exp(d), dpsi).error -
                yawIncrementError(x1.T_world_robot, x2.T_world_robot * SE3::exp(-d), dpsi).error) /
               (2 * kStep);
    }
    const double fd_dpsi =
        (yawIncrementError(x1.T_world_robot, x2.T_world_robot, dpsi + kStep).error -
         yawIncrementError(x1.T_world_robot, x2.T_world_robot, dpsi - kStep).error) /
        (2 * kStep);
    ASSERT_LT(relErr(y.J_T1, fd1), kTol) << s;
    ASSERT_LT(relErr(y.J_T2, fd2), kTol) << s;
    ASSERT_NEAR(y.J_dpsi, fd_dpsi, kTol) << s;
  }
}

TEST(WnoaTrajectory, ConstantVelocityIsExact) {
  // On a constant-velocity path the prior error vanishes and interpolation is the exact pose.
  Rng rng = makeRng(15, "test/cv");
  for (int s = 0; s < 50; ++s) {
    const TrajectoryState x1{Time::fromSeconds(1.0), SE3::exp(randomVec6(rng, 10, 2)),
                             randomVec6(rng, 2, 1)};
    const TrajectoryState x2 = extrapolateState(x1, Time::fromSeconds(1.25));
    EXPECT_LT(wnoaPriorError(x1, x2).error.norm(), 1e-3 * x1.w_robot.squaredNorm() + 1e-12);
    const Time t = Time::fromSeconds(1.0 + rng.uniform(0, 0.25));
    const SE3 exact = extrapolateState(x1, t).T_world_robot;
    const SE3 interp = interpolatePose(x1, x2, t).T_world_robot;
    EXPECT_LT((exact.inverse() * interp).log().norm(), 1e-3 * x1.w_robot.squaredNorm() + 1e-9);
    // Ends reproduce the states.
    EXPECT_LT(
        (interpolatePose(x1, x2, x1.stamp).T_world_robot.inverse() * x1.T_world_robot).log().norm(),
        1e-12);
    EXPECT_LT(
        (interpolatePose(x1, x2, x2.stamp).T_world_robot.inverse() * x2.T_world_robot).log().norm(),
        1e-9);
  }
}

TEST(WnoaTrajectory, CovarianceBlocks) {
  const Vec6 qc = (Vec6() << 1, 2, 3, 4, 5, 6).finished();
  const Mat12 Q = wnoaCovariance(0.5, qc);
  EXPECT_DOUBLE_EQ(Q(0, 0), 0.125 / 3.0);
  EXPECT_DOUBLE_EQ(Q(5, 11), 0.125 * 6);
  EXPECT_DOUBLE_EQ(Q(11, 11), 3.0);
  EXPECT_DOUBLE_EQ(Q(0, 1), 0.0);
}

}  // namespace
}  // namespace rtr::odometry
