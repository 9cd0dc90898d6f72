// The wheel-mode fallback's share of the body wrench per leg at the theta0 stop
// (StopLegVerticalForces, stop_fallback.hpp).
#include "stop_fallback.hpp"

#include <gtest/gtest.h>

#include "test_common.hpp"

namespace legwheel {
namespace {

// Body rows of the robot level on its four wheels at the stop, carried by the legs `carrying`
// with equal vertical forces (the weight), nothing else.
VecQ BodyWrenchCarriedBy(const DynamicsModel& model, const std::array<bool, kNumLegs>& carrying) {
  int n = 0;
  for (bool c : carrying) n += c ? 1 : 0;
  const double f = model.m_total * model.gravity / n;
  VecQ tau = VecQ::Zero();
  for (int leg = 0; leg < kNumLegs; ++leg) {
    if (!carrying[leg]) continue;
    const Eigen::Vector3d& h = model.p_BoH_B[leg];
    tau[kIdxZ] += f;
    tau[kIdxRoll] += h.y() * f;   // contact below the hip: moment arm y about x
    tau[kIdxPitch] -= h.x() * f;  // and -x about y
  }
  return tau;
}

TEST(StopLegVerticalForces, FrontPairOffTheGroundGetsNoShare) {
  const RobotDescription robot = test::TestRobot();
  const DynamicsModel model = MakeDynamicsModel(robot);
  VecQ q = VecQ::Zero();
  for (int leg = 0; leg < kNumLegs; ++leg) q[ThetaIndex(leg)] = model.theta0;
  StopLegs stop;
  FindStopLegs(robot.linkage, model, q, DegToRad(1.0), DegToRad(0.15), &stop);
  ASSERT_TRUE(stop.any);
  const double w = model.m_total * model.gravity;
  // All four carry: a quarter each.
  std::array<double, kNumLegs> fz = StopLegVerticalForces(
      model, stop, BodyWrenchCarriedBy(model, {true, true, true, true}), 0, 0);
  for (int leg = 0; leg < kNumLegs; ++leg) EXPECT_NEAR(fz[leg], 0.25 * w, 0.02 * w) << leg;
  // The hind pair carries (the front wheels dropped off an edge): the front legs get nothing.
  fz = StopLegVerticalForces(model, stop, BodyWrenchCarriedBy(model, {false, false, true, true}), 0,
                             0);
  EXPECT_NEAR(fz[kLF], 0.0, 0.02 * w);
  EXPECT_NEAR(fz[kRF], 0.0, 0.02 * w);
  EXPECT_NEAR(fz[kRH], 0.5 * w, 0.02 * w);
  EXPECT_NEAR(fz[kLH], 0.5 * w, 0.02 * w);
}

}  // namespace
}  // namespace legwheel
