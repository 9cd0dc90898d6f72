// Contact segments, surface points and their Jacobians (paper eqs. 14-16).
#include "legwheel/rim.hpp"

#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <random>

#include "test_util.hpp"

namespace legwheel {
namespace {

using test::DefaultRobot;
using test::kDeg;

TEST(Rim, WheelModePutsAllRimSurfacesOnOneCircle) {
  const LinkageGeometry& g = DefaultRobot().linkage;
  const RimGeometry geom = ComputeRimGeometry(g, g.theta0);
  for (int s = 0; s < kNumSegments; ++s) {
    const SegmentFrame& f = geom.seg[s];
    for (int k = 0; k <= 20; ++k) {
      const double alpha = f.alpha_min + (f.alpha_max - f.alpha_min) * k / 20.0;
      const RimPoint p = EvaluateRimPoint(geom, static_cast<RimSegment>(s), alpha, 0.4);
      EXPECT_NEAR(p.p_H.norm(), g.R + g.r, 1e-9) << kSegmentNames[s] << " alpha " << alpha;
    }
  }
  // In wheel mode alpha is the wheel's polar angle from down.
  const RimPoint p = EvaluateRimPoint(geom, RimSegment::kLowerR, -30.0 * kDeg, 0.0);
  EXPECT_NEAR(AngleFromDown(p.p_H), -30.0 * kDeg, 1e-9);
  EXPECT_NEAR(geom[RimSegment::kToe].alpha_max - geom[RimSegment::kToe].alpha_min, 0.0, 1e-9);
}

TEST(Rim, SegmentsJoinContinuouslyAtToeAndArcEnds) {
  const LinkageGeometry& g = DefaultRobot().linkage;
  for (double t : {40.0, 100.0, 150.0}) {
    const RimGeometry geom = ComputeRimGeometry(g, t * kDeg);
    const auto& toe = geom[RimSegment::kToe];
    // Toe ends coincide with the lower rims' G ends (alpha = 0), all at the tyre surface.
    const Vec2 toe_r = EvaluateRimPoint(geom, RimSegment::kToe, toe.alpha_min, 0.0).p_H;
    const Vec2 low_r = EvaluateRimPoint(geom, RimSegment::kLowerR, 0.0, 0.0).p_H;
    EXPECT_LT((toe_r - low_r).norm(), 1e-9) << t;
    const Vec2 toe_l = EvaluateRimPoint(geom, RimSegment::kToe, toe.alpha_max, 0.0).p_H;
    const Vec2 low_l = EvaluateRimPoint(geom, RimSegment::kLowerL, 0.0, 0.0).p_H;
    EXPECT_LT((toe_l - low_l).norm(), 1e-9) << t;
    // Upper rim ends at H (alpha = -180 deg for side R) at R + r from U along U->H.
    const LegPoints lp_p = ComputeLegPoints(g, t * kDeg, 0.0);
    const SidePoints& p = lp_p.side[0];
    const Vec2 h = EvaluateRimPoint(geom, RimSegment::kUpperR, -M_PI, 0.0).p_H;
    EXPECT_LT((h - (p.U + (g.R + g.r) / g.R * (p.H - p.U))).norm(), 1e-9) << t;
    const Vec2 f = EvaluateRimPoint(geom, RimSegment::kUpperR, -M_PI + g.arc_HF, 0.0).p_H;
    EXPECT_LT((f - (p.U + (g.R + g.r) / g.R * (p.F - p.U))).norm(), 1e-9) << t;
  }
}

TEST(Rim, RimAlphaIsAMaterialPointOfTheRimBody) {
  // A fixed alpha keeps its distances to the rim body's pins as theta changes.
  const LinkageGeometry& g = DefaultRobot().linkage;
  double d_ref_u = 0, d_ref_l = 0;
  for (double t = 20.0; t <= 160.0; t += 10.0) {
    const LegPoints lp_p = ComputeLegPoints(g, t * kDeg, 0.0);
    const SidePoints& p = lp_p.side[0];
    const RimGeometry geom = ComputeRimGeometry(g, t * kDeg);
    const double du = (EvaluateRimPoint(geom, RimSegment::kUpperR, -1.2, 0.0).p_H - p.C).norm();
    const double dl = (EvaluateRimPoint(geom, RimSegment::kLowerR, -0.4, 0.0).p_H - p.F).norm();
    if (t == 20.0) {
      d_ref_u = du;
      d_ref_l = dl;
    }
    EXPECT_NEAR(du, d_ref_u, 1e-12);
    EXPECT_NEAR(dl, d_ref_l, 1e-12);
  }
}

TEST(Rim, JacobianMatchesCentralDifferencesAt200RandomConfigurations) {
  const LinkageGeometry& g = DefaultRobot().linkage;
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  int checked = 0;
  while (checked < 200) {
    const double theta = (20.0 + 138.0 * u01(rng)) * kDeg;
    const double beta = (-60.0 + 120.0 * u01(rng)) * kDeg;
    const auto seg = static_cast<RimSegment>(checked % kNumSegments);
    const RimGeometry geom = ComputeRimGeometry(g, theta);
    const SegmentFrame& f = geom[seg];
    const double alpha = f.alpha_min + (f.alpha_max - f.alpha_min) * u01(rng);
    const RimPoint p = EvaluateRimPoint(geom, seg, alpha, beta);
    // Away from singularities: skip near-singular J_phi (its FD is ill-conditioned too).
    Eigen::JacobiSVD<Mat2> svd(p.J_phi);
    if (svd.singularValues()(1) < 1e-3 * svd.singularValues()(0)) continue;
    const MotorAngles m = ToMotorAngles({theta, beta}, g.theta0);
    Mat2 fd;
    const double h = 1e-6;
    for (int col = 0; col < 2; ++col) {
      MotorAngles mp = m, mm = m;
      (col == 0 ? mp.phi_R_rad : mp.phi_L_rad) += h;
      (col == 0 ? mm.phi_R_rad : mm.phi_L_rad) -= h;
      const LegAngles ap = ToLegAngles(mp, g.theta0), am = ToLegAngles(mm, g.theta0);
      fd.col(col) = (ComputeRimPoint(g, seg, alpha, ap.theta_rad, ap.beta_rad).p_H -
                     ComputeRimPoint(g, seg, alpha, am.theta_rad, am.beta_rad).p_H) /
                    (2.0 * h);
    }
    const double rel = (p.J_phi - fd).norm() / p.J_phi.norm();
    EXPECT_LT(rel, 1e-6) << kSegmentNames[static_cast<int>(seg)] << " theta " << theta / kDeg
                         << " alpha " << alpha / kDeg;
    ++checked;
  }
}

TEST(Rim, ProjectionRecoversSegmentAndAlphaOfSurfacePoint) {
  const LinkageGeometry& g = DefaultRobot().linkage;
  const RimGeometry geom = ComputeRimGeometry(g, 110.0 * kDeg);
  for (int s = 0; s < kNumSegments; ++s) {
    const auto seg = static_cast<RimSegment>(s);
    const SegmentFrame& f = geom[seg];
    const double alpha = 0.3 * f.alpha_min + 0.7 * f.alpha_max;
    const Vec2 p = EvaluateRimPoint(geom, seg, alpha, 0.25).p_H;
    const RimProjection proj = ProjectOntoSegment(geom, seg, 0.25, p);
    EXPECT_NEAR(proj.alpha_rad, alpha, 1e-9) << kSegmentNames[s];
    EXPECT_NEAR(proj.distance_m, 0.0, 1e-9);
  }
  // The lowest point of a standing toe leg is on the toe.
  const RimProjection low = ProjectOntoRim(geom, 0.0, Vec2(0.0, -10.0));
  EXPECT_EQ(low.segment, RimSegment::kToe);
  EXPECT_NEAR(low.alpha_rad, 0.0, 1e-9);
}

TEST(Rim, GridCoversEverySegmentOnFiveDegreeLattice) {
  const LinkageGeometry& g = DefaultRobot().linkage;
  const RimGeometry geom = ComputeRimGeometry(g, 100.0 * kDeg);
  RimGrid grid;
  MakeRimGrid(geom, 5.0 * kDeg, 135.0 * kDeg, &grid);
  int per_seg[kNumSegments] = {};
  for (int k = 0; k < grid.size; ++k) {
    const RimCandidate& c = grid.c[k];
    ++per_seg[static_cast<int>(c.segment)];
    const double lattice = c.alpha_rad / (5.0 * kDeg);
    EXPECT_NEAR(lattice, std::round(lattice), 1e-9);
  }
  EXPECT_EQ(per_seg[static_cast<int>(RimSegment::kLowerR)], 11);  // -50..0
  EXPECT_EQ(per_seg[static_cast<int>(RimSegment::kLowerL)], 11);
  EXPECT_EQ(per_seg[static_cast<int>(RimSegment::kUpperR)], 18);  // -135..-50
  EXPECT_EQ(per_seg[static_cast<int>(RimSegment::kUpperL)], 18);
  EXPECT_EQ(per_seg[static_cast<int>(RimSegment::kToe)], 15);  // -35..35 at 100 deg
}

}  // namespace
}  // namespace legwheel
