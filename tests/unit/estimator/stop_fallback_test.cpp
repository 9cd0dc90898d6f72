// The wheel-mode fallback at the theta0 stop (stop_fallback.hpp): the share of the body wrench
// per leg (StopLegVerticalForces), the joint-row activity and the stance decision (StopStance).
#include "stop_fallback.hpp"

#include <gtest/gtest.h>

#include <algorithm>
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

TEST(JointRowActivity, SettlesAtTheNormOfTheLegsJointRows) {
  JointRowActivity activity(25);
  VecQ tau = VecQ::Zero();
  tau[ThetaIndex(kRF)] = 0.3;
  tau[BetaIndex(kRF)] = -0.4;
  for (int i = 0; i < 1000; ++i) activity.Update(tau);
  EXPECT_NEAR(activity.nm(kRF), 0.5, 1e-9);
  EXPECT_EQ(activity.nm(kLF), 0.0);
  EXPECT_EQ(activity.nm(kRH), 0.0);
  EXPECT_EQ(activity.nm(kLH), 0.0);
}

// A wheel in the air: its joint rows carry only zero-mean noise (here +-1 N m on both rows,
// sign flipping every sample). Each row is averaged with its sign, so the noise averages out
// instead of leaving its mean magnitude (1.4 N m) as activity.
TEST(JointRowActivity, ZeroMeanNoiseAveragesOut) {
  JointRowActivity activity(25);
  VecQ tau = VecQ::Zero();
  for (int i = 0; i < 1000; ++i) {
    const double n = i % 2 == 0 ? 1.0 : -1.0;
    tau[ThetaIndex(kLH)] = n;
    tau[BetaIndex(kLH)] = -n;
    activity.Update(tau);
  }
  EXPECT_LT(activity.nm(kLH), 0.1);  // at most one unpaired sample in 25: 0.057
}

// After a lift-off the load leaves the window in one window's length, not exponentially.
TEST(JointRowActivity, LoadLeavesTheAverageOneWindowAfterTheLiftOff) {
  JointRowActivity activity(25);
  VecQ tau = VecQ::Zero();
  tau[ThetaIndex(kLF)] = -2.0;
  tau[BetaIndex(kLF)] = 1.0;
  for (int i = 0; i < 300; ++i) activity.Update(tau);
  tau.setZero();
  for (int i = 0; i < 24; ++i) activity.Update(tau);
  EXPECT_GT(activity.nm(kLF), 0.05);  // one loaded sample left: sqrt(5) / 25
  activity.Update(tau);
  EXPECT_NEAR(activity.nm(kLF), 0.0, 1e-12);
}

// Four wheels held 0.3 deg off the stop by their motors, the robot rolled by roll_rad, the body
// rows those of four equal loads.
struct HeldOffTheStop {
  RobotDescription robot = test::TestRobot();
  DynamicsModel model = MakeDynamicsModel(robot);
  StopLegs stop;
  VecQ tau;
  explicit HeldOffTheStop(double roll_rad) {
    VecQ q = VecQ::Zero();
    for (int leg = 0; leg < kNumLegs; ++leg) q[ThetaIndex(leg)] = model.theta0 + DegToRad(0.3);
    q[kIdxRoll] = roll_rad;
    FindStopLegs(robot.linkage, model, q, DegToRad(1.0), DegToRad(0.15), &stop);
    tau = BodyWrenchCarriedBy(model, {true, true, true, true});
    // Each leg's own rows see its quarter of the weight (vertical at its lowest tyre point).
    const double f = 0.25 * model.m_total * model.gravity;
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const RimPoint& rp = stop.lowest[leg].rp;
      tau[ThetaIndex(leg)] = rp.J_eta(1, 0) * f;
      tau[BetaIndex(leg)] = rp.p_H.x() * f;
    }
  }
};

// A wheel in the air turns freely: a share of the body wrench (the diagonal mode hides which
// wheels carry) with quiet joint rows holds no leg off the stop in stance, at the lowest level
// or above it (rolled 1 deg, the higher side's tyre points 6 mm up, as beside a bump); moving
// joint rows hold every leg.
TEST(StopStance, WheelsOffTheStopNeedMovingJointRows) {
  const double roll = DegToRad(1.0);
  HeldOffTheStop s(roll);
  ASSERT_TRUE(s.stop.any);
  for (int leg = 0; leg < kNumLegs; ++leg) ASSERT_FALSE(s.stop.on_stop[leg]);
  const DetectorConfig config;
  JointRowActivity quiet(25);
  std::array<bool, kNumLegs> stance = StopStance(config, s.model, s.stop, s.tau, roll, 0, quiet);
  for (int leg = 0; leg < kNumLegs; ++leg) EXPECT_FALSE(stance[leg]) << leg;
  JointRowActivity moving(25);
  VecQ rows = VecQ::Zero();
  for (int leg = 0; leg < kNumLegs; ++leg) rows[BetaIndex(leg)] = 1.0;
  for (int i = 0; i < 200; ++i) moving.Update(rows);
  stance = StopStance(config, s.model, s.stop, s.tau, roll, 0, moving);
  for (int leg = 0; leg < kNumLegs; ++leg) EXPECT_TRUE(stance[leg]) << leg;
}

// At the lowest level less joint-row activity holds a leg than above it (rolled 1 deg: the
// higher side's tyre points 6 mm up): an activity between the two minimums holds only the
// lower side.
TEST(StopStance, TheLowestLevelNeedsLessActivity) {
  const double roll = DegToRad(1.0);
  HeldOffTheStop s(roll);
  DetectorConfig config;
  config.stop_activity_min_nm = 0.5;
  config.stop_low_activity_min_nm = 0.2;
  JointRowActivity some(25);
  VecQ rows = VecQ::Zero();
  for (int leg = 0; leg < kNumLegs; ++leg) rows[BetaIndex(leg)] = 0.3;
  for (int i = 0; i < 200; ++i) some.Update(rows);
  const std::array<bool, kNumLegs> stance =
      StopStance(config, s.model, s.stop, s.tau, roll, 0, some);
  double z_min = 1e9;
  for (int leg = 0; leg < kNumLegs; ++leg) z_min = std::min(z_min, s.stop.lowest[leg].z_W);
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const double dz = s.stop.lowest[leg].z_W - z_min;
    ASSERT_TRUE(dz < 1e-4 || dz > 0.005) << leg << " " << dz;
    EXPECT_EQ(stance[leg], dz < 1e-4) << leg;
  }
}

// Lightly loaded legs (shares below stop_min_force_n) are in stance only at the lowest level:
// rolled 1 deg, the higher side's tyre points are 6 mm above the other side's.
TEST(StopStance, LightlyLoadedLegsOnlyAtTheLowestLevel) {
  const double roll = DegToRad(1.0);
  HeldOffTheStop s(roll);
  DetectorConfig config;
  config.stop_min_force_n = 1000.0;  // no leg passes as loaded: the light rule decides alone
  JointRowActivity moving(25);
  VecQ rows = VecQ::Zero();
  for (int leg = 0; leg < kNumLegs; ++leg) rows[BetaIndex(leg)] = 1.0;
  for (int i = 0; i < 200; ++i) moving.Update(rows);
  const std::array<bool, kNumLegs> stance =
      StopStance(config, s.model, s.stop, s.tau, roll, 0, moving);
  double z_min = 1e9;
  for (int leg = 0; leg < kNumLegs; ++leg) z_min = std::min(z_min, s.stop.lowest[leg].z_W);
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const double dz = s.stop.lowest[leg].z_W - z_min;
    ASSERT_TRUE(dz < 1e-4 || dz > 0.005) << leg << " " << dz;
    EXPECT_EQ(stance[leg], dz < 1e-4) << leg;
  }
  config.stop_low_band_m = 0.0;  // off
  const std::array<bool, kNumLegs> off =
      StopStance(config, s.model, s.stop, s.tau, roll, 0, moving);
  for (int leg = 0; leg < kNumLegs; ++leg) EXPECT_FALSE(off[leg]) << leg;
}

}  // namespace
}  // namespace legwheel
