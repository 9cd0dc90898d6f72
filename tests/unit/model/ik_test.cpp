// Inverse kinematics: round trips and clean failures.
#include <gtest/gtest.h>

#include <random>

#include "legwheel/leg_ik.hpp"
#include "test_util.hpp"

namespace legwheel {
namespace {

using test::DefaultRobot;
using test::kDeg;

TEST(LegIk, ToeRoundTripOverWorkspace) {
  const RobotDescription& robot = DefaultRobot();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  for (int n = 0; n < 300; ++n) {
    const double d = 0.101 + (0.342 - 0.101) * u01(rng);
    const double ang = (-80.0 + 160.0 * u01(rng)) * kDeg;
    const Vec2 target = d * DirectionFromDown(ang);
    const IkResult ik = SolveToeIk(robot, target);
    ASSERT_TRUE(ik.ok()) << ToString(ik.status) << " d=" << d;
    const Vec2 G =
        ComputeLegPoints(robot.linkage, ik.angles.theta_rad, ik.angles.beta_rad).side[0].G;
    EXPECT_LT((G - target).norm(), 1e-6);
  }
}

TEST(LegIk, RimPointRoundTripOverWorkspace) {
  const RobotDescription& robot = DefaultRobot();
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  int solved = 0;
  for (int n = 0; n < 300; ++n) {
    // Make reachable targets from random configurations, then solve back.
    const auto seg = static_cast<RimSegment>(n % kNumSegments);
    const double theta = (18.0 + 140.0 * u01(rng)) * kDeg, beta = (-70.0 + 140.0 * u01(rng)) * kDeg;
    const RimGeometry geom = ComputeRimGeometry(robot.linkage, theta);
    const SegmentFrame& f = geom[seg];
    const double alpha =
        seg == RimSegment::kToe ? 0.0 : f.alpha_min + (f.alpha_max - f.alpha_min) * u01(rng);
    const Vec2 target = EvaluateRimPoint(geom, seg, alpha, beta).p_H;
    const IkResult ik = SolveRimPointIk(robot, seg, alpha, target, theta);
    ASSERT_TRUE(ik.ok()) << ToString(ik.status);
    const Vec2 p =
        ComputeRimPoint(robot.linkage, seg, alpha, ik.angles.theta_rad, ik.angles.beta_rad).p_H;
    EXPECT_LT((p - target).norm(), 1e-6);
    ++solved;
  }
  EXPECT_EQ(solved, 300);
}

TEST(LegIk, TargetsOutsideWorkspaceFailCleanly) {
  const RobotDescription& robot = DefaultRobot();
  EXPECT_EQ(SolveToeIk(robot, Vec2(0.0, -0.40)).status, IkStatus::kTooFar);
  EXPECT_EQ(SolveToeIk(robot, Vec2(0.0, -0.05)).status, IkStatus::kTooClose);
  EXPECT_EQ(SolveRimPointIk(robot, RimSegment::kLowerL, 0.2, Vec2(0.5, -0.5), 1.0).status,
            IkStatus::kTooFar);
  RobotDescription narrow = robot;
  narrow.beta_min = -0.1;
  narrow.beta_max = 0.1;
  EXPECT_EQ(SolveToeIk(narrow, Vec2(0.2, -0.2)).status, IkStatus::kBetaOutOfRange);
  EXPECT_STRNE(ToString(IkStatus::kTooFar), "ok");
}

}  // namespace
}  // namespace legwheel
