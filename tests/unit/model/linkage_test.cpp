// Forward kinematics of the 11-bar linkage against leg_geometry.md.
#include "legwheel/linkage.hpp"

#include <gtest/gtest.h>

#include <random>

#include "test_util.hpp"

namespace legwheel {
namespace {

using test::DefaultRobot;
using test::kDeg;

double Dist(const Vec2& a, const Vec2& b) { return (a - b).norm(); }

TEST(Linkage, BarLengthsStayConstantOverThetaRange) {
  const LinkageGeometry& g = DefaultRobot().linkage;
  const LegPoints ref = ComputeLegPoints(g, 17.0 * kDeg, 0.0);
  for (double t = 17.0; t <= 160.0; t += 0.5) {
    const LegPoints lp = ComputeLegPoints(g, t * kDeg, 0.3);
    for (int s = 0; s < 2; ++s) {
      const SidePoints& p = lp.side[s];
      const SidePoints& q = ref.side[s];
      const Vec2 O = Vec2::Zero();
      // Crank O-A-B, bar A-D-E, bar D-C, upper rim {B, C, F, H, U}, lower rim {F, G, L}.
      const std::vector<std::pair<const Vec2*, const Vec2*>> pairs_now = {
          {&O, &p.A},   {&O, &p.B},   {&p.A, &p.B}, {&p.A, &p.D}, {&p.D, &p.E}, {&p.A, &p.E},
          {&p.D, &p.C}, {&p.B, &p.C}, {&p.B, &p.F}, {&p.C, &p.F}, {&p.U, &p.H}, {&p.U, &p.F},
          {&p.U, &p.B}, {&p.H, &p.F}, {&p.F, &p.G}, {&p.L, &p.F}, {&p.L, &p.G}};
      const Vec2 Oq = Vec2::Zero();
      const std::vector<std::pair<const Vec2*, const Vec2*>> pairs_ref = {
          {&Oq, &q.A},  {&Oq, &q.B},  {&q.A, &q.B}, {&q.A, &q.D}, {&q.D, &q.E}, {&q.A, &q.E},
          {&q.D, &q.C}, {&q.B, &q.C}, {&q.B, &q.F}, {&q.C, &q.F}, {&q.U, &q.H}, {&q.U, &q.F},
          {&q.U, &q.B}, {&q.H, &q.F}, {&q.F, &q.G}, {&q.L, &q.F}, {&q.L, &q.G}};
      for (size_t k = 0; k < pairs_now.size(); ++k) {
        EXPECT_NEAR(Dist(*pairs_now[k].first, *pairs_now[k].second),
                    Dist(*pairs_ref[k].first, *pairs_ref[k].second), 1e-9)
            << "pair " << k << " side " << s << " theta " << t;
      }
    }
  }
}

TEST(Linkage, RimRadiiEqualRAtEveryTheta) {
  const LinkageGeometry& g = DefaultRobot().linkage;
  for (double t = 17.0; t <= 160.0; t += 7.0) {
    const LegPoints lp_p = ComputeLegPoints(g, t * kDeg, 0.0);
    const SidePoints& p = lp_p.side[0];
    EXPECT_NEAR(Dist(p.U, p.H), g.R, 1e-12);
    EXPECT_NEAR(Dist(p.U, p.F), g.R, 1e-12);
    EXPECT_NEAR(Dist(p.L, p.F), g.R, 1e-12);
    EXPECT_NEAR(Dist(p.L, p.G), g.R, 1e-12);
  }
}

struct RefRow {
  double theta_deg;
  double pts[10][2];  // A B C D E F G H U L
};

// leg_geometry.md, "Reference positions (beta = 0, side R, hip frame)".
const RefRow kReference[] = {
    {17,
     {{-0.02339, 0.07650},
      {-0.02924, 0.09563},
      {-0.08829, -0.04695},
      {-0.00720, -0.01203},
      {0, -0.05137},
      {-0.07660, -0.06428},
      {0, -0.10000},
      {0, 0.10000},
      {0, 0},
      {0, 0}}},
    {60,
     {{-0.06928, 0.04000},
      {-0.08660, 0.05000},
      {-0.07774, -0.10407},
      {-0.02132, -0.03615},
      {0, -0.07000},
      {-0.05967, -0.11459},
      {0, -0.17445},
      {-0.06218, 0.06666},
      {-0.01867, -0.02338},
      {0.03435, -0.08053}}},
    {90,
     {{-0.08000, 0},
      {-0.10000, 0},
      {-0.06386, -0.15003},
      {-0.02462, -0.07094},
      {0, -0.10247},
      {-0.04421, -0.15717},
      {0, -0.22921},
      {-0.07893, 0.02074},
      {-0.02009, -0.06012},
      {0.05514, -0.14578}}},
    {120,
     {{-0.06928, -0.04000},
      {-0.08660, -0.05000},
      {-0.04956, -0.19981},
      {-0.02132, -0.11615},
      {0, -0.15000},
      {-0.02986, -0.20683},
      {0, -0.28590},
      {-0.06566, -0.02914},
      {-0.00633, -0.10964},
      {0.06985, -0.21434}}},
    {160,
     {{-0.02736, -0.07518},
      {-0.03420, -0.09397},
      {-0.03190, -0.24828},
      {-0.00842, -0.16316},
      {0, -0.20226},
      {-0.01430, -0.25955},
      {0, -0.34286},
      {-0.00909, -0.07837},
      {0.03055, -0.17017},
      {0.08218, -0.28588}}},
};

TEST(Linkage, ReproducesReferencePositionTable) {
  const LinkageGeometry& g = DefaultRobot().linkage;
  const char* names = "ABCDEFGHUL";
  for (const RefRow& row : kReference) {
    const LegPoints lp_p = ComputeLegPoints(g, row.theta_deg * kDeg, 0.0);
    const SidePoints& p = lp_p.side[0];
    const Vec2* pts[] = {&p.A, &p.B, &p.C, &p.D, &p.E, &p.F, &p.G, &p.H, &p.U, &p.L};
    for (int k = 0; k < 10; ++k) {
      EXPECT_NEAR(pts[k]->x(), row.pts[k][0], 1e-4) << names[k] << " at " << row.theta_deg;
      EXPECT_NEAR(pts[k]->y(), row.pts[k][1], 1e-4) << names[k] << " at " << row.theta_deg;
    }
  }
}

TEST(Linkage, SideLMirrorsSideRInX) {
  const LinkageGeometry& g = DefaultRobot().linkage;
  const LegPoints lp = ComputeLegPoints(g, 77.0 * kDeg, 0.0);
  const SidePoints& r = lp.side[0];
  const SidePoints& l = lp.side[1];
  const Vec2* pr[] = {&r.A, &r.B, &r.C, &r.D, &r.E, &r.F, &r.G, &r.H, &r.U, &r.L};
  const Vec2* pl[] = {&l.A, &l.B, &l.C, &l.D, &l.E, &l.F, &l.G, &l.H, &l.U, &l.L};
  for (int k = 0; k < 10; ++k) {
    EXPECT_NEAR(pl[k]->x(), -pr[k]->x(), 1e-15);
    EXPECT_NEAR(pl[k]->y(), pr[k]->y(), 1e-15);
  }
}

TEST(Linkage, BetaRotatesEveryPointAboutHip) {
  const LinkageGeometry& g = DefaultRobot().linkage;
  const double beta = 0.7;
  const LegPoints a = ComputeLegPoints(g, 110.0 * kDeg, 0.0);
  const LegPoints b = ComputeLegPoints(g, 110.0 * kDeg, beta);
  const Mat2 rot = RotBeta(beta);
  EXPECT_LT((b.side[0].G - rot * a.side[0].G).norm(), 1e-14);
  EXPECT_LT((b.side[1].H - rot * a.side[1].H).norm(), 1e-14);
  // Positive beta moves the toe forward (+x).
  EXPECT_GT(b.side[0].G.x(), 0.0);
}

TEST(Linkage, ToeDistanceIsTableIMaxExtensionAt160Deg) {
  const LinkageGeometry& g = DefaultRobot().linkage;
  EXPECT_NEAR(ComputeLegPoints(g, 160.0 * kDeg, 0.0).side[0].G.norm(), 0.3429, 1e-4);
  EXPECT_NEAR(ComputeLegPoints(g, 17.0 * kDeg, 0.0).side[0].G.norm(), 0.1000, 1e-4);
}

TEST(Linkage, ThetaRateMatchesCentralDifference) {
  const LinkageGeometry& g = DefaultRobot().linkage;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> th(18.0 * kDeg, 159.0 * kDeg);
  for (int n = 0; n < 50; ++n) {
    const double t = th(rng), h = 1e-6;
    const LegPointsRate r = ComputeLegPointsRate(g, t);
    const LegPoints p1 = ComputeLegPoints(g, t + h, 0.0), p0 = ComputeLegPoints(g, t - h, 0.0);
    for (int s = 0; s < 2; ++s) {
      const Vec2 fd_C = (p1.side[s].C - p0.side[s].C) / (2 * h);
      const Vec2 fd_H = (p1.side[s].H - p0.side[s].H) / (2 * h);
      EXPECT_LT((r.dp_dtheta.side[s].C - fd_C).norm(), 1e-7);
      EXPECT_LT((r.dp_dtheta.side[s].H - fd_H).norm(), 1e-7);
      EXPECT_LT((r.p.side[s].G - ComputeLegPoints(g, t, 0.0).side[s].G).norm(), 1e-15);
    }
  }
}

TEST(Linkage, MotorAnglesRoundTripAndReadZeroInWheelMode) {
  const double theta0 = DefaultRobot().linkage.theta0;
  const MotorAngles zero = ToMotorAngles({theta0, 0.0}, theta0);
  EXPECT_DOUBLE_EQ(zero.phi_R_rad, 0.0);
  EXPECT_DOUBLE_EQ(zero.phi_L_rad, 0.0);
  const LegAngles a{1.3, -0.4};
  const LegAngles b = ToLegAngles(ToMotorAngles(a, theta0), theta0);
  EXPECT_NEAR(b.theta_rad, a.theta_rad, 1e-15);
  EXPECT_NEAR(b.beta_rad, a.beta_rad, 1e-15);
}

TEST(Linkage, MotorTorquesMapByVirtualWork) {
  // tau_R dphi_R + tau_L dphi_L == tau_theta dtheta + tau_beta dbeta for any motion.
  const Vec2 tau_leg = MotorToLegTorques(1.7, -0.6);
  const Vec2 dphi(0.3, 0.8);
  const Vec2 deta = LegAnglesJacobian() * dphi;
  EXPECT_NEAR(1.7 * dphi(0) - 0.6 * dphi(1), tau_leg(0) * deta(0) + tau_leg(1) * deta(1), 1e-15);
}

}  // namespace
}  // namespace legwheel
