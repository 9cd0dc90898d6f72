// The ground conditions of the simulator: a slope, rough ground (the seeded heightfield) and the
// ground friction. Real simulation, no mocks: the rims' smooth contact is checked against the
// weight (standing on the slope) and against the ground's height (rolling over the heightfield).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <memory>

#include "legwheel/rim.hpp"
#include "legwheel/sim/ground_height.hpp"
#include "legwheel/sim/simulation.hpp"
#include "sim_test_util.hpp"

namespace legwheel::sim {
namespace {

using test::Config;
using test::kDeg;
using test::Robot;

// Mean over the ticks [from, to) of a standing run: total contact force along z and the sum
// of the legs' normal forces, N; body COM positions at `from` and at the end, m.
struct StandStats {
  double fz_n = 0.0, normal_n = 0.0;
  std::array<double, 3> p_from{}, p_end{};
  double weight_n = 0.0;
};

StandStats Stand(const SimConfig& cfg, int from, int to) {
  SimRunner runner(Robot(), cfg, gaits::CreateCommandSource("stand", Robot()));
  StandStats s;
  s.weight_n = runner.simulation().TotalWeightN();
  for (int k = 0; k < to; ++k) {
    const GroundTruth& t = runner.Tick().truth;
    if (k == from) s.p_from = t.p_WB;
    if (k < from) continue;
    for (const LegTruth& l : t.legs) {
      s.fz_n += l.f_contact_W[2];
      s.normal_n += l.normal_force_n;
    }
  }
  s.fz_n /= (to - from);
  s.normal_n /= (to - from);
  const GroundTruth& last = runner.Tick().truth;
  s.p_end = last.p_WB;
  return s;
}

double DistanceM(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  return std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
}

TEST(SimSlope, StandingOnEightDegreesUpOrDownForceBalancesWeightAndNormalIsWeightCos) {
  for (double deg : {8.0, -8.0}) {
    SimConfig cfg = Config();
    cfg.terrain.slope_rad = deg * kDeg;
    cfg.terrain.friction = 1.0;
    const StandStats s = Stand(cfg, 1000, 2000);
    EXPECT_NEAR(s.fz_n / s.weight_n, 1.0, 0.01) << deg << " deg: vertical contact force / weight";
    EXPECT_NEAR(s.normal_n / (s.weight_n * std::cos(deg * kDeg)), 1.0, 0.01)
        << deg << " deg: normal force / (weight cos slope)";
    RecordProperty(deg > 0 ? "up_fz_over_weight_ppm" : "down_fz_over_weight_ppm",
                   static_cast<int>(1e6 * s.fz_n / s.weight_n));
  }
}

TEST(SimSlope, BodyDoesNotSlideAtFrictionOneOnEightDegrees) {
  SimConfig cfg = Config();
  cfg.terrain.slope_rad = 8.0 * kDeg;
  cfg.terrain.friction = 1.0;
  const StandStats s = Stand(cfg, 1000, 3000);
  EXPECT_LT(DistanceM(s.p_from, s.p_end), 1e-3) << "the body moved over 2 s standing";
  RecordProperty("moved_um", static_cast<int>(DistanceM(s.p_from, s.p_end) * 1e6));
}

TEST(SimFriction, FrictionBelowTheSlopesTangentLetsTheRobotSlide) {
  // tan(8 deg) = 0.14: at friction 0.1 the stance cannot hold (the key reaches the contacts).
  SimConfig cfg = Config();
  cfg.terrain.slope_rad = 8.0 * kDeg;
  cfg.terrain.friction = 0.1;
  const StandStats s = Stand(cfg, 1000, 2000);
  EXPECT_GT(DistanceM(s.p_from, s.p_end), 0.05) << "no slide at friction 0.1 on 8 deg";
}

TEST(SimGroundHeight, RoughHeightsHaveTheirRmsCorrelationAndSeed) {
  TerrainConfig t;
  t.rough.rms_m = 0.02;
  t.rough.correlation_m = 0.2;
  const GroundHeight a(t, 1), b(t, 1), c(t, 3);
  EXPECT_EQ(a.heights(), b.heights()) << "same seed, other heights";
  EXPECT_NE(a.heights(), c.heights()) << "the seed does not change the heights";
  // RMS and the correlation at correlation_m along x over the fully rough part.
  const double x_full = t.rough.flat_until_x_m + t.rough.blend_m;
  const int lag = static_cast<int>(std::lround(t.rough.correlation_m / a.grid()));
  double s2 = 0.0, s_lag = 0.0;
  long n = 0;
  for (int j = 0; j < a.ny(); ++j) {
    for (int i = 0; i + lag < a.nx(); ++i) {
      if (a.x0() + i * a.grid() < x_full) continue;
      const double h = a.heights()[j * a.nx() + i];
      s2 += h * h;
      s_lag += h * a.heights()[j * a.nx() + i + lag];
      ++n;
    }
  }
  EXPECT_NEAR(std::sqrt(s2 / n), 0.02, 0.001);
  EXPECT_NEAR(s_lag / s2, std::exp(-1.0), 0.08) << "correlation at correlation_m";
  EXPECT_EQ(a.At(0.0, 0.0), 0.0) << "the spawn area is not flat";
  EXPECT_EQ(a.At(t.rough.flat_until_x_m - 0.05, 0.3), 0.0);
}

// Largest depth, m, by which a leg's tyre (the surface at r around its rims' pitch arcs and the
// toe pin, over the tyre's width) lies below the ground `g`, from the true pose in `t`.
double TyreDepthM(const RobotDescription& robot, const GroundHeight& g, const GroundTruth& t,
                  int leg) {
  const LinkageGeometry& lg = robot.linkage;
  const RimGeometry geom = ComputeRimGeometry(lg, t.theta_rad[leg]);
  const Eigen::Quaterniond q(t.q_WB[0], t.q_WB[1], t.q_WB[2], t.q_WB[3]);
  const Eigen::Vector3d p_WB(t.p_WB[0], t.p_WB[1], t.p_WB[2]);
  const double hw = std::max(0.0, 0.5 * lg.rim_width - lg.r);
  double depth = -1.0;
  for (int s = 0; s < kNumSegments; ++s) {
    const SegmentFrame& f = geom.seg[s];
    for (int k = 0; k <= 40; ++k) {
      const double alpha = f.alpha_min + (f.alpha_max - f.alpha_min) * k / 40.0;
      const RimPoint p = EvaluateRimPoint(geom, static_cast<RimSegment>(s), alpha, t.beta_rad[leg]);
      const Vec2 core_H = p.p_H - lg.r * p.n_H;  // on the pitch arc (the toe: the pin G)
      for (double y : {-hw, 0.0, hw}) {
        const Eigen::Vector3d p_B = robot.p_BoH_B[leg] + Eigen::Vector3d(core_H.x(), y, core_H.y());
        const Eigen::Vector3d p_W = p_WB + q * p_B;
        // Distance to the local tangent plane of the ground (its gradient by differences).
        const double e = 1e-3;
        const double h = g.At(p_W.x(), p_W.y());
        const double gx = (g.At(p_W.x() + e, p_W.y()) - g.At(p_W.x() - e, p_W.y())) / (2 * e);
        const double gy = (g.At(p_W.x(), p_W.y() + e) - g.At(p_W.x(), p_W.y() - e)) / (2 * e);
        const double d = (p_W.z() - h) / std::sqrt(1.0 + gx * gx + gy * gy);
        depth = std::max(depth, lg.r - d);
      }
    }
  }
  return depth;
}

// Smallest height of the body box's bottom face (9 x 5 points, body taken level) above the
// ground under it, m.
double BodyClearanceM(const RobotDescription& robot, const GroundHeight& g, const GroundTruth& t) {
  const Eigen::Vector3d& size = robot.body.size_m;
  double c = 1e9;
  for (int i = 0; i <= 8; ++i) {
    for (int j = 0; j <= 4; ++j) {
      const double x = t.p_WB[0] + size.x() * (i / 8.0 - 0.5);
      const double y = t.p_WB[1] + size.y() * (j / 4.0 - 0.5);
      c = std::min(c, t.p_WB[2] - 0.5 * size.z() - g.At(x, y));
    }
  }
  return c;
}

struct RollStats {
  double min_body_clearance_m = 1e9;
  double max_depth_m = -1.0, mean_normal_over_weight = 0.0, x_travelled_m = 0.0;
  bool fell = false;
};

// Runs `scenario` for `ticks` and checks every leg's tyre depth every 10 ticks.
RollStats RunOver(const SimConfig& cfg, const char* scenario, int ticks) {
  const RobotDescription& robot = Robot();
  const GroundHeight g(cfg.terrain, cfg.noise.seed);
  SimRunner runner(robot, cfg, gaits::CreateCommandSource(scenario, robot));
  RollStats r;
  double sum_n = 0.0;
  double x0 = 0.0;
  for (int k = 0; k < ticks; ++k) {
    const GroundTruth& t = runner.Tick().truth;
    if (k == 0) x0 = t.p_WB[0];
    for (const LegTruth& l : t.legs) sum_n += l.normal_force_n;
    if (k % 10 == 0) {
      for (int leg = 0; leg < kNumLegs; ++leg) {
        r.max_depth_m = std::max(r.max_depth_m, TyreDepthM(robot, g, t, leg));
      }
      r.min_body_clearance_m = std::min(r.min_body_clearance_m, BodyClearanceM(robot, g, t));
    }
    r.x_travelled_m = t.p_WB[0] - x0;
    if (t.p_WB[2] < 0.05) r.fell = true;
  }
  r.mean_normal_over_weight = sum_n / ticks / runner.simulation().TotalWeightN();
  return r;
}

TEST(SimRoughGround, TyreDepthCheckReadsZeroOnSmoothGround) {
  // The check itself: on the level plane the tyres touch it with Bullet's contact depth only.
  const RollStats r = RunOver(Config(), "wheel", 2000);
  EXPECT_LT(r.max_depth_m, 5e-4);
  EXPECT_GT(r.max_depth_m, -5e-4) << "no tyre touches the ground";
  RecordProperty("max_depth_um", static_cast<int>(r.max_depth_m * 1e6));
}

TEST(SimRoughGround, RimsRollOverTwoCentimetreHeightfieldWithoutSinkingTwoMillimetres) {
  SimConfig cfg = Config();
  cfg.terrain.rough.rms_m = 0.02;
  const RollStats r = RunOver(cfg, "wheel", 8000);  // 0.3 m/s: about 2 m, 1.4 m of it rough
  EXPECT_GT(r.x_travelled_m, 1.5) << "the wheels did not roll onto the rough ground";
  EXPECT_FALSE(r.fell);
  EXPECT_LT(r.max_depth_m, 2e-3) << "a tyre sank into the heightfield";
  RecordProperty("max_depth_um", static_cast<int>(r.max_depth_m * 1e6));
  // (The mean rim normal force is ~0.92 x weight here: the low wheel-mode body also scrapes
  // the 2 cm bumps; the trot below checks that the heightfield carries the legs.)
  RecordProperty("min_body_clearance_um", static_cast<int>(r.min_body_clearance_m * 1e6));
}

TEST(SimRoughGround, WalkingLegsOnOneCentimetreHeightfieldDoNotSinkTwoMillimetres) {
  SimConfig cfg = Config();
  cfg.terrain.rough.rms_m = 0.01;
  const RollStats r = RunOver(cfg, "trot", 6000);
  EXPECT_GT(r.x_travelled_m, 1.0) << "the trot did not reach the rough ground";
  EXPECT_FALSE(r.fell);
  EXPECT_LT(r.max_depth_m, 2e-3) << "a tyre sank into the heightfield";
  RecordProperty("max_depth_um", static_cast<int>(r.max_depth_m * 1e6));
  EXPECT_NEAR(r.mean_normal_over_weight, 1.0, 0.05) << "the heightfield does not carry the robot";
}

}  // namespace
}  // namespace legwheel::sim
