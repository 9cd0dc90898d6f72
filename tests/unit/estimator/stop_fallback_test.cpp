// The wheel-mode fallback's share of the body wrench per leg at the theta0 stop
// (StopLegVerticalForces, stop_fallback.hpp).
#include "stop_fallback.hpp"

#include <gtest/gtest.h>

#include <cmath>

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
      model, stop, BodyWrenchCarriedBy(model, {true, true, true, true}), 0, 0, 0.0, 15.0);
  for (int leg = 0; leg < kNumLegs; ++leg) EXPECT_NEAR(fz[leg], 0.25 * w, 0.02 * w) << leg;
  // The hind pair carries (the front wheels dropped off an edge): the front legs get nothing.
  fz = StopLegVerticalForces(model, stop, BodyWrenchCarriedBy(model, {false, false, true, true}), 0,
                             0, 0.0, 15.0);
  EXPECT_NEAR(fz[kLF], 0.0, 0.02 * w);
  EXPECT_NEAR(fz[kRF], 0.0, 0.02 * w);
  EXPECT_NEAR(fz[kRH], 0.5 * w, 0.02 * w);
  EXPECT_NEAR(fz[kLH], 0.5 * w, 0.02 * w);
}

// Legs held 0.3 deg off the stop by their motors at a wheel angle where the lowest tyre point
// moves vertically with theta; the robot carried by the LF-RH diagonal, RF and LH in the air.
// The body rows alone cannot tell this from four equal loads (the diagonal mode); the theta
// rows (each leg's own load through dp/dtheta) can.
TEST(StopLegVerticalForces, ThetaRowsSeeTheDiagonalInTheAir) {
  const RobotDescription robot = test::TestRobot();
  const DynamicsModel model = MakeDynamicsModel(robot);
  VecQ q = VecQ::Zero();
  const double theta = model.theta0 + DegToRad(0.3);
  // The wheel angle (of 72 tried) where the lowest tyre point's dz/dtheta is largest.
  double beta_best = 0.0, dz_best = 0.0;
  for (int i = 0; i < 72; ++i) {
    const double beta = DegToRad(5.0 * i);
    const TyrePoint tp = LowestTyrePoint(robot.linkage, model.p_BoH_B[kLF], theta, beta, 0, 0);
    if (std::abs(tp.rp.J_eta(1, 0)) > std::abs(dz_best)) {
      dz_best = tp.rp.J_eta(1, 0);
      beta_best = beta;
    }
  }
  ASSERT_GT(std::abs(dz_best), 0.02);
  for (int leg = 0; leg < kNumLegs; ++leg) {
    q[ThetaIndex(leg)] = theta;
    q[BetaIndex(leg)] = beta_best;
  }
  StopLegs stop;
  FindStopLegs(robot.linkage, model, q, DegToRad(1.0), DegToRad(0.15), &stop);
  ASSERT_TRUE(stop.any);
  for (int leg = 0; leg < kNumLegs; ++leg) ASSERT_FALSE(stop.on_stop[leg]);
  const double w = model.m_total * model.gravity;
  VecQ tau = BodyWrenchCarriedBy(model, {true, false, true, false});
  for (int leg : {kLF, kRH}) {
    const Vec2& J_theta = stop.lowest[leg].rp.J_eta.col(0);
    tau[ThetaIndex(leg)] = J_theta.y() * 0.5 * w;  // the vertical load through dp/dtheta
    tau[BetaIndex(leg)] = stop.lowest[leg].rp.p_H.x() * 0.5 * w;
  }
  const std::array<double, kNumLegs> with_rows =
      StopLegVerticalForces(model, stop, tau, 0, 0, 1.0, 15.0);
  EXPECT_NEAR(with_rows[kLF], 0.5 * w, 0.05 * w);
  EXPECT_NEAR(with_rows[kRH], 0.5 * w, 0.05 * w);
  EXPECT_NEAR(with_rows[kRF], 0.0, 0.05 * w);
  EXPECT_NEAR(with_rows[kLH], 0.0, 0.05 * w);
}

}  // namespace
}  // namespace legwheel
