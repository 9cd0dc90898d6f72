// The robot's own moves in the Bullet simulation: the transform scenario, wheel mode over the
// obstacle course, the stair climb, and the run summary's warnings.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "legwheel/gaits/command_source.hpp"
#include "legwheel/gaits/wheel_lift_plan.hpp"
#include "legwheel/sim/obstacle_layout.hpp"
#include "legwheel/sim/run_summary.hpp"
#include "legwheel/sim/simulation.hpp"

namespace legwheel::sim {
namespace {

constexpr double kDeg = M_PI / 180.0;

const RobotDescription& Robot() {
  static const RobotDescription robot = LoadRobotDescription(DefaultConfigPath("robot.yaml"));
  return robot;
}

// Runs a scenario until the source is done (or max_s); the summary of the run.
RunSummary RunScenario(const std::string& scenario, SimConfig cfg, gaits::GaitOptions opt,
                       double max_s, std::vector<std::array<double, kNumLegs>>* theta = nullptr) {
  if (cfg.terrain.type == TerrainType::kStairs) {
    opt.stair_height_m = cfg.terrain.stairs.height_m;
    opt.stair_depth_m = cfg.terrain.stairs.depth_m;
    opt.stair_start_x_m = cfg.terrain.stairs.start_x_m;
  }
  SimRunner runner(Robot(), cfg, gaits::CreateCommandSource(scenario, Robot(), opt));
  RunSummary summary(cfg, runner.simulation().TotalWeightN(), runner.source().CommandedSpeed());
  const long ticks = std::lround(max_s * cfg.physics.control_rate_hz);
  for (long k = 0; k < ticks; ++k) {
    const TickOutput& out = runner.Tick();
    summary.Add(out, runner.simulation().ClosureErrorM());
    if (theta && k % 10 == 0) theta->push_back(out.truth.theta_rad);
    if (runner.source().Done(out.truth.stamp_s)) break;
  }
  return summary;
}

// The transform scenario starts in wheel mode, opens every leg to the legged stance, walks and
// closes back onto the theta0 stop, without falling, and lists its two transformations.
TEST(TransformSim, PassesFromTheta0ToLegsAndBack) {
  std::vector<std::array<double, kNumLegs>> theta;
  SimConfig cfg = LoadSimConfig(DefaultConfigPath("sim.yaml"));
  const RunSummary s = RunScenario("transform", cfg, {}, 60.0, &theta);
  EXPECT_FALSE(s.Fell());
  ASSERT_GT(theta.size(), 100u);
  const double theta0 = Robot().linkage.theta0;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    double top = 0.0;
    for (const auto& t : theta) top = std::max(top, t[leg]);
    EXPECT_NEAR(theta.front()[leg], theta0, 1.0 * kDeg) << kLegNames[leg];
    EXPECT_GT(top, 80.0 * kDeg) << kLegNames[leg];
    EXPECT_NEAR(theta.back()[leg], theta0, 1.0 * kDeg) << kLegNames[leg];
  }
  EXPECT_GT(s.MeanForwardSpeedMps(), 0.05);
}

// Wheel mode over the obstacle course (the seed's draw): past the drop of the 4 cm bump, under
// one wheel track, the wheels really leave the ground (a true lift-off of at least 20 ms with
// the leg's hip just past the drop), and the robot gets over it.
TEST(WheelObstaclesSim, WheelLeavesTheGroundOffTheFourCentimetreBump) {
  SimConfig cfg = LoadSimConfig(DefaultConfigPath("sim.yaml"));
  cfg.terrain.type = TerrainType::kObstacles;
  const ObstaclesConfig o = DrawObstacles(cfg.terrain.obstacles, cfg.noise.seed);
  ASSERT_NEAR(o.bump_heights_m[1], 0.04, 0.005);
  const double drop_x = o.BumpX(1) + o.bump_length_m;
  SimRunner runner(Robot(), cfg, gaits::CreateCommandSource("wheel_obstacles", Robot()));
  std::array<double, kNumLegs> t_off{};
  t_off.fill(-1.0);
  double longest = 0.0, body_x = 0.0;
  for (int k = 0; k < 20000 && body_x < drop_x + 0.6; ++k) {
    const TickOutput& out = runner.Tick();
    body_x = out.truth.p_WB[0];
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const double hip_x = body_x + Robot().p_BoH_B[leg].x();
      const bool near_drop = hip_x > drop_x - 0.05 && hip_x < drop_x + 0.4;
      if (!out.truth.legs[leg].contact && t_off[leg] < 0.0 && near_drop) {
        t_off[leg] = out.truth.stamp_s;
      } else if (out.truth.legs[leg].contact && t_off[leg] >= 0.0) {
        longest = std::max(longest, out.truth.stamp_s - t_off[leg]);
        t_off[leg] = -1.0;
      }
    }
  }
  EXPECT_GT(body_x, drop_x + 0.5) << "the robot did not get over the 4 cm bump";
  EXPECT_GE(longest, 0.02) << "no wheel left the ground for 20 ms off the 4 cm bump";
}

// Wheel mode with one leg lifted on purpose: the lifted wheel leaves the ground during the
// hold, and once it is put down every wheel stays on the ground while the robot rolls on (no
// wheel off it for 10 ms or more: the legs beside the lifted one are back at the rolling phase,
// so no diagonal rocks).
TEST(WheelLiftSim, EveryWheelStaysDownAfterThePutDown) {
  SimConfig cfg = LoadSimConfig(DefaultConfigPath("sim.yaml"));
  const gaits::Gait g = gaits::LoadGait(gaits::GaitFilePath("wheel_lift"));
  const gaits::WheelLiftPlan plan = gaits::MakeWheelLiftPlan(Robot(), g);
  SimRunner runner(Robot(), cfg, gaits::CreateCommandSource("wheel_lift", Robot()));
  std::array<double, kNumLegs> off_s{}, longest_after_s{};
  double lifted_off_s = 0.0, t = 0.0;
  for (int k = 0; k < 30000 && !runner.source().Done(t); ++k) {
    const TickOutput& out = runner.Tick();
    t = out.truth.stamp_s;
    for (int leg = 0; leg < kNumLegs; ++leg) {
      off_s[leg] =
          out.truth.legs[leg].contact ? 0.0 : off_s[leg] + 1.0 / cfg.physics.control_rate_hz;
      if (t > plan.t_down_s) longest_after_s[leg] = std::max(longest_after_s[leg], off_s[leg]);
      if (leg == g.lift.leg && t < plan.t_close_s)
        lifted_off_s = std::max(lifted_off_s, off_s[leg]);
    }
  }
  EXPECT_GT(t, plan.t_roll_on_s + 1.0);
  EXPECT_GT(lifted_off_s, g.lift.hold_s) << "the lifted wheel did not leave the ground";
  for (int leg = 0; leg < kNumLegs; ++leg)
    EXPECT_LT(longest_after_s[leg], 0.01)
        << kLegNames[leg] << " left the ground after the put-down";
}

// The shipped sim config on a stair of the given rise and run, m.
SimConfig StairConfig(double rise_m, double run_m) {
  SimConfig cfg = LoadSimConfig(DefaultConfigPath("sim.yaml"));
  cfg.terrain.type = TerrainType::kStairs;
  cfg.terrain.stairs.height_m = rise_m;
  cfg.terrain.stairs.depth_m = run_m;
  return cfg;
}

// The highest stair the climb was measured to climb (0.12 m rise, 0.30 m run): all three steps,
// without a fall.
TEST(ClimbSim, ClimbsThreeStepsOfTheHighestMeasuredRise) {
  const RunSummary s = RunScenario("climb_toe", StairConfig(0.12, 0.30), {}, 40.0);
  EXPECT_FALSE(s.Fell());
  EXPECT_EQ(s.StepsClimbed(), 3);
}

// The rim-on-edge climb on the default stair (3 x 0.12 m, run 0.30 m), run once for the tests
// below (about 107 s simulated).
const RunSummary& RimClimbOnTheDefaultStair() {
  static const RunSummary s = [] {
    return RunScenario("climb", StairConfig(0.12, 0.30), {}, 150.0);
  }();
  return s;
}

// The rim-on-edge climb gets all four legs onto the top tread without a fall.
TEST(ClimbRimSim, ClimbsThreeStepsOfTheDefaultStair) {
  const RunSummary& s = RimClimbOnTheDefaultStair();
  EXPECT_FALSE(s.Fell());
  EXPECT_EQ(s.StepsClimbed(), 3);
}

// Upper rims carry a share of the climb's stance samples (the rims on the nosings; measured
// 13.0 %, the toe climb has 6.9 % on upper_L only).
TEST(ClimbRimSim, UpperRimsCarryATenthOfTheStanceOnTheDefaultStair) {
  const RunSummary& s = RimClimbOnTheDefaultStair();
  const double upper =
      s.SegmentFraction(RimSegment::kUpperL) + s.SegmentFraction(RimSegment::kUpperR);
  std::printf("[ info ] climb: upper-rim share of stance samples %.3f\n", upper);
  EXPECT_GT(upper, 0.09);
}

// The steepest stair the rim-on-edge climb was measured on (rise 0.12 m, run 0.25 m: 25.6 deg,
// the body pitched 22 deg): all three steps without a fall (with the body following the stair
// it tipped backwards after 1 step).
TEST(ClimbRimSim, ClimbsThreeStepsOfTheSteepestMeasuredStair) {
  const RunSummary s = RunScenario("climb", StairConfig(0.12, 0.25), {}, 150.0);
  EXPECT_FALSE(s.Fell());
  EXPECT_EQ(s.StepsClimbed(), 3);
}

// A run far slower than commanded, or with a leg in stance far longer than planned, is named.
TEST(RunSummaryWarnings, SlowRunAndOffPlanStanceAreNamed) {
  SimConfig cfg = LoadSimConfig(DefaultConfigPath("sim.yaml"));
  RunSummary s(cfg, 200.0, 0.4);
  for (int k = 1; k <= 1000; ++k) {
    TickOutput out;
    out.truth.stamp_s = k * 1e-3;
    out.truth.p_WB = {0.2 * k * 1e-3, 0.0, 0.3};
    out.truth.q_WB = {1.0, 0.0, 0.0, 0.0};
    for (int leg = 0; leg < kNumLegs; ++leg) {
      out.truth.legs[leg].contact = leg != kRH || k % 3 == 0;  // RH in stance a third
      out.truth.legs[leg].segment = RimSegment::kToe;
    }
    s.Add(out, 0.0);
  }
  // Without a plan only the speed is checked: 0.2 of 0.4 m/s.
  ASSERT_EQ(s.Warnings().size(), 1u);
  EXPECT_NE(s.Warnings()[0].find("under 80 %"), std::string::npos) << s.Warnings()[0];
  // RH was in stance 0.33 of the run, planned 0.65; the others as planned.
  s.SetPlan({1.0, 1.0, 0.65, 1.0}, {1.0, 1.0, 0.65, 1.0}, {});
  const std::vector<std::string> w = s.Warnings();
  ASSERT_EQ(w.size(), 2u);
  EXPECT_EQ(w[1].rfind("RH was in stance 0.33", 0), 0u) << w[1];
}

// A stance fraction inside the planned range (a soft-loading leg may touch anywhere in its
// loading window) is not named; one below the range's lower end by more than 0.15 is.
TEST(RunSummaryWarnings, StanceInsideThePlannedRangeIsNotNamed) {
  SimConfig cfg = LoadSimConfig(DefaultConfigPath("sim.yaml"));
  RunSummary s(cfg, 200.0, 0.0);
  for (int k = 1; k <= 1000; ++k) {
    TickOutput out;
    out.truth.stamp_s = k * 1e-3;
    out.truth.p_WB = {0.0, 0.0, 0.3};
    out.truth.q_WB = {1.0, 0.0, 0.0, 0.0};
    for (int leg = 0; leg < kNumLegs; ++leg) {
      out.truth.legs[leg].contact = leg != kRH || k % 3 == 0;  // RH in stance a third
      out.truth.legs[leg].segment = RimSegment::kToe;
    }
    s.Add(out, 0.0);
  }
  s.SetPlan({1.0, 1.0, 0.45, 1.0}, {1.0, 1.0, 0.65, 1.0}, {});
  EXPECT_TRUE(s.Warnings().empty());
  s.SetPlan({1.0, 1.0, 0.50, 1.0}, {1.0, 1.0, 0.65, 1.0}, {});
  ASSERT_EQ(s.Warnings().size(), 1u);
  EXPECT_NE(s.Warnings()[0].find("planned 0.50-0.65"), std::string::npos) << s.Warnings()[0];
}

}  // namespace
}  // namespace legwheel::sim
