// The ground plane through the stance legs' tyre points and the tyre point lowest along its
// normal (ground_plane.hpp).
#include "ground_plane.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "test_common.hpp"

namespace legwheel {
namespace {

// Four tyre points on the plane z = -0.3 + tan(slope) x + tan(bank) y, {W'}, m.
std::array<Eigen::Vector3d, kNumLegs> PointsOnPlane(double slope_rad, double bank_rad) {
  std::array<Eigen::Vector3d, kNumLegs> p;
  const double xs[kNumLegs] = {0.25, 0.25, -0.2, -0.2}, ys[kNumLegs] = {0.19, -0.19, -0.19, 0.19};
  for (int k = 0; k < kNumLegs; ++k)
    p[k] = Eigen::Vector3d(xs[k], ys[k],
                           -0.3 + std::tan(slope_rad) * xs[k] + std::tan(bank_rad) * ys[k]);
  return p;
}

TEST(GroundPlaneEstimator, FindsTheNormalOfASlopeFromTheStanceLegs) {
  GroundPlaneEstimator g(0.5, 0.004, DegToRad(30.0));
  const auto p = PointsOnPlane(DegToRad(8.0), DegToRad(-3.0));
  for (int i = 0; i < 2000; ++i) g.Update(p, {true, true, true, true});
  const Eigen::Vector3d n_true =
      Eigen::Vector3d(-std::tan(DegToRad(8.0)), -std::tan(DegToRad(-3.0)), 1.0).normalized();
  EXPECT_LT((g.normal_W() - n_true).norm(), 1e-3);
}

TEST(GroundPlaneEstimator, DiagonalPairsAloneStillGiveTheSlope) {
  // A trot: only one diagonal at a time, each a rank-one row; together they span the plane.
  GroundPlaneEstimator g(0.5, 0.004, DegToRad(30.0));
  const auto p = PointsOnPlane(DegToRad(-8.0), 0.0);
  for (int i = 0; i < 2000; ++i) {
    const bool a = (i / 50) % 2 == 0;
    g.Update(p, {a, !a, a, !a});
  }
  EXPECT_NEAR(std::atan2(-g.normal_W().x(), g.normal_W().z()), DegToRad(-8.0), 1e-3);
  EXPECT_NEAR(g.normal_W().y(), 0.0, 1e-3);
}

TEST(GroundPlaneEstimator, OffOrWithOneLegTheNormalStaysVertical) {
  const auto p = PointsOnPlane(DegToRad(8.0), 0.0);
  GroundPlaneEstimator off(0.0, 0.004, DegToRad(30.0));
  GroundPlaneEstimator one(0.5, 0.004, DegToRad(30.0));
  for (int i = 0; i < 500; ++i) {
    off.Update(p, {true, true, true, true});
    one.Update(p, {true, false, false, false});
  }
  EXPECT_EQ(off.normal_W(), Eigen::Vector3d::UnitZ());
  EXPECT_LT((one.normal_W() - Eigen::Vector3d::UnitZ()).norm(), 1e-12);
}

TEST(GroundPlaneEstimator, SlopeIsClampedToItsLimit) {
  GroundPlaneEstimator g(0.5, 0.004, DegToRad(10.0));
  const auto p = PointsOnPlane(DegToRad(40.0), 0.0);
  for (int i = 0; i < 2000; ++i) g.Update(p, {true, true, true, true});
  EXPECT_NEAR(std::atan2(-g.normal_W().x(), g.normal_W().z()), DegToRad(10.0), 1e-9);
}

TEST(TyrePointAlongNormal, WorldVerticalEqualsTheLowestTyrePoint) {
  const RobotDescription robot = test::TestRobot();
  const DynamicsModel model = MakeDynamicsModel(robot);
  const double roll = 0.05, pitch = -0.12, theta = DegToRad(70.0), beta = 0.3;
  const Eigen::Vector3d n_B = BaseRotation(roll, pitch).transpose() * Eigen::Vector3d::UnitZ();
  const TyrePoint a = TyrePointAlongNormal(robot.linkage, model.p_BoH_B[kLH], theta, beta, n_B);
  const TyrePoint b = LowestTyrePoint(robot.linkage, model.p_BoH_B[kLH], theta, beta, roll, pitch);
  // The same point up to the far point's distance (100 m here, 10 m there: 0.2 deg).
  EXPECT_EQ(a.segment, b.segment);
  EXPECT_NEAR(a.alpha_rad, b.alpha_rad, DegToRad(0.5));
  EXPECT_NEAR(a.z_W, b.z_W, 1e-4);
}

TEST(TyrePointAlongNormal, OnASlopeThePointMovesAlongTheRim) {
  // The body level, the ground tilted 8 deg: the point lowest along the ground normal is the
  // one whose surface normal is the ground normal (a rim arc: 8 deg round its centre).
  const RobotDescription robot = test::TestRobot();
  const DynamicsModel model = MakeDynamicsModel(robot);
  const double theta = DegToRad(100.0), beta = 0.0;
  const double s = DegToRad(8.0);
  const Eigen::Vector3d n_B(-std::sin(s), 0.0, std::cos(s));
  const TyrePoint tp = TyrePointAlongNormal(robot.linkage, model.p_BoH_B[kLF], theta, beta, n_B);
  const Vec2 n_surface = tp.rp.n_H;  // outward surface normal, hip frame
  EXPECT_NEAR(n_surface.x(), std::sin(s), 1e-3);
  EXPECT_NEAR(n_surface.y(), -std::cos(s), 1e-3);
}

}  // namespace
}  // namespace legwheel
