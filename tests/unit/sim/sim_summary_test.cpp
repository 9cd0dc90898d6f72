#include <gtest/gtest.h>

#include <cmath>

#include "legwheel/sim/run_summary.hpp"
#include "sim_test_util.hpp"

namespace legwheel::sim {
namespace {

TickOutput Tick(double t, double x, double z, double pitch, double step_top_z, bool contact) {
  TickOutput out;
  out.truth.stamp_s = t;
  out.truth.p_WB = {x, 0.0, z};
  out.truth.q_WB = {std::cos(pitch / 2), 0.0, std::sin(pitch / 2), 0.0};
  for (LegTruth& l : out.truth.legs) {
    l.contact = contact;
    l.normal_force_n = contact ? 50.0 : 0.0;
    l.segment = contact ? RimSegment::kToe : RimSegment::kNone;
    l.p_contact_W = {x, 0.0, step_top_z};
  }
  return out;
}

TEST(RunSummary, SpeedFallAndStepsFromTruth) {
  SimConfig cfg = test::Config();
  cfg.terrain.type = TerrainType::kStairs;
  cfg.terrain.stairs.height_m = 0.12;
  RunSummary s(cfg, 200.0, 0.3);
  for (int k = 1; k <= 1000; ++k) s.Add(Tick(k * 1e-3, 0.3 * k * 1e-3, 0.3, 0.0, 0.24, true), 1e-5);
  EXPECT_NEAR(s.MeanForwardSpeedMps(), 0.3, 1e-9);
  EXPECT_NEAR(s.MeanTotalNormalForceN(), 200.0, 1e-9);
  EXPECT_FALSE(s.Fell());
  EXPECT_EQ(s.StepsClimbed(), 2);
  EXPECT_DOUBLE_EQ(s.StanceFraction(0), 1.0);
  s.Add(Tick(1.001, 0.3, 0.3, 0.6, 0.24, false), 1e-5);  // pitch 34 deg
  EXPECT_TRUE(s.Fell());
  EXPECT_NEAR(s.MaxPitchRad(), 0.6, 1e-9);
}

}  // namespace
}  // namespace legwheel::sim
