// Mass properties from the per-bar model and the fitted polynomials (paper eqs. 2-3).
#include "legwheel/mass_properties.hpp"

#include <gtest/gtest.h>

#include "test_util.hpp"

namespace legwheel {
namespace {

using test::DefaultRobot;
using test::kDeg;

TEST(MassProperties, LegMassIsSumOfBars) {
  const LegMassProperties mp = ComputeLegMassProperties(DefaultRobot(), 90.0 * kDeg);
  EXPECT_NEAR(mp.mass_kg, 0.68, 1e-12);
  EXPECT_NEAR(mp.com_H.x(), 0.0, 1e-12);  // on the leg axis by symmetry
}

TEST(MassProperties, MatchesDesignCurvesOfLegGeometry) {
  // leg_geometry.md: R_m and I_c at 17, 60, 100, 160 deg.
  const double theta[] = {17, 60, 100, 160};
  const double R_m[] = {-0.0047, 0.0452, 0.1057, 0.1793};
  const double I_c[] = {0.00526, 0.00730, 0.00744, 0.00584};
  for (int k = 0; k < 4; ++k) {
    const LegMassProperties mp = ComputeLegMassProperties(DefaultRobot(), theta[k] * kDeg);
    EXPECT_NEAR(mp.R_m, R_m[k], 5e-5) << theta[k];
    EXPECT_NEAR(mp.I_c, I_c[k], 5e-6) << theta[k];
  }
}

TEST(MassProperties, FitsAgreeWithDirectValuesWithinReportedError) {
  const RobotDescription& robot = DefaultRobot();
  const MassFits fits = FitMassProperties(robot);
  EXPECT_GT(fits.R_m_max_error, 0.0);
  EXPECT_LT(fits.R_m_max_error, 1e-3);  // 1 mm over the whole range
  EXPECT_LT(fits.I_c_max_error, 1e-4);
  for (double t = robot.theta_min; t <= robot.theta_max; t += 0.013) {
    const LegMassProperties mp = ComputeLegMassProperties(robot, t);
    EXPECT_LE(std::abs(fits.R_m.Eval(t) - mp.R_m), fits.R_m_max_error * 1.05 + 1e-12);
    EXPECT_LE(std::abs(fits.I_c.Eval(t) - mp.I_c), fits.I_c_max_error * 1.05 + 1e-12);
  }
}

TEST(MassProperties, PolynomialDerivativesMatchDifferences) {
  const MassFits fits = FitMassProperties(DefaultRobot());
  const double t = 1.4, h = 1e-6;
  EXPECT_NEAR(fits.R_m.Deriv(t), (fits.R_m.Eval(t + h) - fits.R_m.Eval(t - h)) / (2 * h), 1e-8);
  EXPECT_NEAR(fits.I_c.Deriv2(t), (fits.I_c.Deriv(t + h) - fits.I_c.Deriv(t - h)) / (2 * h), 1e-7);
}

TEST(MassProperties, ArcInertiaIsMRSquaredAboutItsCentre) {
  const RobotDescription& robot = DefaultRobot();
  const double theta = 75.0 * kDeg;
  const auto bars = ComputeBarMasses(robot, theta);
  const LegPoints lp_p = ComputeLegPoints(robot.linkage, theta, 0.0);
  const SidePoints& p = lp_p.side[0];
  int arcs = 0;
  for (const BarMass& b : bars) {
    if (b.side != Side::kR) continue;
    if (b.kind != BarKind::kUpperRim && b.kind != BarKind::kLowerRim) continue;
    const Vec2 centre = b.kind == BarKind::kUpperRim ? p.U : p.L;
    const double R = robot.linkage.R;
    EXPECT_NEAR(b.Iyy() + b.mass_kg * (b.com_H - centre).squaredNorm(), b.mass_kg * R * R, 1e-12);
    EXPECT_LT((b.com_H - centre).norm(), R);
    ++arcs;
  }
  EXPECT_EQ(arcs, 2);
}

}  // namespace
}  // namespace legwheel
