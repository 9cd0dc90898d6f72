// The body and motion conditions of the simulator: payload, joint friction in the motors, the
// seeded motion variation, and the range checks of their keys and of the ground's. Real
// simulation, no mocks.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>

#include "legwheel/config_reader.hpp"
#include "legwheel/sim/command_variation.hpp"
#include "legwheel/sim/scripted_source.hpp"
#include "legwheel/sim/simulation.hpp"
#include "sim_test_util.hpp"

namespace legwheel::sim {
namespace {

using test::Config;
using test::kDeg;
using test::Robot;

// Mean over ticks 1000..2000 of the standing robot: total normal force and the front legs'
// share of it, N.
struct Loads {
  double total_n = 0.0, front_n = 0.0, weight_n = 0.0;
};

Loads StandLoads(const SimConfig& cfg) {
  SimRunner runner(Robot(), cfg, gaits::CreateCommandSource("stand", Robot()));
  Loads l;
  l.weight_n = runner.simulation().TotalWeightN();
  const int from = 1000, to = 2000;
  for (int k = 0; k < to; ++k) {
    const GroundTruth& t = runner.Tick().truth;
    if (k < from) continue;
    for (int leg = 0; leg < kNumLegs; ++leg) {
      l.total_n += t.legs[leg].normal_force_n;
      if (Robot().p_BoH_B[leg].x() > 0.0) l.front_n += t.legs[leg].normal_force_n;
    }
  }
  l.total_n /= (to - from);
  l.front_n /= (to - from);
  return l;
}

TEST(SimPayload, FourKilogramsAreSeenInTheNormalForcesAndItsOffsetShiftsTheLoadForward) {
  const Loads none = StandLoads(Config());
  SimConfig cfg = Config();
  cfg.payload.mass_kg = 4.0;
  cfg.payload.com_offset_m = {0.1, 0.0, 0.05};
  const Loads with = StandLoads(cfg);
  const double g = Robot().gravity_mps2;
  EXPECT_NEAR(with.weight_n - none.weight_n, 4.0 * g, 1e-9) << "TotalWeightN without the payload";
  EXPECT_NEAR(with.total_n / with.weight_n, 1.0, 0.01);
  EXPECT_NEAR((with.total_n - none.total_n) / (4.0 * g), 1.0, 0.03)
      << "the normal forces do not carry the payload";
  // 4 kg at x = 0.1 m: the front legs carry more than half of the added weight.
  EXPECT_GT(with.front_n - none.front_n, 0.6 * 4.0 * g);
}

TEST(SimPayload, HeavierThanTheRobotIsRefusedNamingTheKey) {
  SimConfig cfg = Config();
  cfg.payload.mass_kg = Robot().TotalMass() + 1.0;
  try {
    Simulation sim(Robot(), cfg, gaits::CreateCommandSource("stand", Robot())->Initial());
    FAIL() << "no exception";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("payload.mass_kg"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("heavier than the robot"), std::string::npos);
  }
}

// Mean applied motor torque over 1 s while every leg's beta turns at 2 rad/s (both cranks at
// +2 rad/s), body held in the air.
double MeanTurningTorqueNm(const SimConfig& base, int motor) {
  SimConfig cfg = base;
  cfg.physics.fixed_body = true;
  gaits::InitialPose pose;
  for (auto& l : pose.legs) l = {60.0 * kDeg, 0.0};
  pose.body_height_m = 1.0;
  auto src = std::make_unique<ScriptedSource>("turn", Robot(), pose,
                                              [](double t, std::array<LegAngles, kNumLegs>* legs) {
                                                for (auto& l : *legs) l = {60.0 * kDeg, 2.0 * t};
                                              });
  SimRunner runner(Robot(), cfg, std::move(src));
  double sum = 0.0;
  for (int k = 0; k < 2000; ++k) {
    const TickOutput& out = runner.Tick();
    if (k >= 1000) sum += out.sensors.motor_torque_nm[motor];
  }
  return sum / 1000.0;
}

TEST(SimJointFriction, MotorsPayCoulombPlusViscousWhileTurning) {
  SimConfig ideal = Config();
  ideal.noise.torque_sigma = 0.0;
  SimConfig friction = ideal;
  friction.motor.joint_coulomb_nm = 0.3;
  friction.motor.joint_viscous_nms = 0.05;
  const double omega = 2.0;
  const double expected =
      0.3 * std::tanh(omega / friction.motor.joint_coulomb_smoothing_radps) + 0.05 * omega;
  for (int motor : {0, 1}) {
    // The friction opposes the crank's velocity, whose sign follows the joint axis (0, -1, 0).
    const double extra = MeanTurningTorqueNm(friction, motor) - MeanTurningTorqueNm(ideal, motor);
    EXPECT_NEAR(std::abs(extra), expected, 0.1 * expected) << "motor " << motor;
  }
}

TEST(SimMotionVariation, ClockStartsAtZeroStaysWithinItsRateAndInverts) {
  MotionVariationConfig c;
  c.rate_amplitude = 0.1;
  const VariedClock clock(c, 5);
  EXPECT_NEAR(clock.At(0.0), 0.0, 1e-12);
  double lo = 2.0, hi = 0.0;
  for (double t = 0.0; t < 60.0; t += 0.01) {
    lo = std::min(lo, clock.Rate(t));
    hi = std::max(hi, clock.Rate(t));
    ASSERT_NEAR(clock.Inverse(clock.At(t)), t, 1e-9);
  }
  EXPECT_GE(lo, 0.9 - 1e-12);
  EXPECT_LE(hi, 1.1 + 1e-12);
  EXPECT_LT(lo, 0.97) << "the rate hardly varies";
  EXPECT_NEAR(clock.At(600.0) / 600.0, 1.0, 1e-3) << "the mean rate is not 1";
  const VariedClock off(MotionVariationConfig{}, 5);
  EXPECT_EQ(off.At(12.345), 12.345);
}

// The body's x after 3 s of trot with motion variation `amplitude` and seed `seed`.
double TrotX(double amplitude, uint64_t seed) {
  SimConfig cfg = Config();
  cfg.motion_variation.rate_amplitude = amplitude;
  cfg.noise.seed = seed;
  SimRunner runner(
      Robot(), cfg,
      WithMotionVariation(gaits::CreateCommandSource("trot", Robot()), cfg.motion_variation, seed));
  double x = 0.0;
  for (int k = 0; k < 3000; ++k) x = runner.Tick().truth.p_WB[0];
  return x;
}

TEST(SimMotionVariation, TwoSeedsGiveDifferentMotionOnlyWithTheVariation) {
  EXPECT_EQ(TrotX(0.0, 1), TrotX(0.0, 3)) << "without variation the seed moves the body";
  const double a = TrotX(0.05, 1), b = TrotX(0.05, 3);
  EXPECT_GT(std::abs(a - b), 1e-3) << "seeds 1 and 3 give the same motion";
}

// LoadSimConfigFromString of `yaml` throws a ConfigError naming `key` and `range`.
void ExpectRefused(const std::string& yaml, const std::string& key, const std::string& range) {
  try {
    LoadSimConfigFromString(yaml, "inline");
    FAIL() << "accepted: " << yaml;
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(range), std::string::npos) << e.what();
  }
}

TEST(SimConditionKeys, FrictionZeroIsRefused) {
  ExpectRefused("terrain:\n  friction: 0\n", "terrain.friction", "[0.05, 3]");
}
TEST(SimConditionKeys, SlopeSixtyDegreesIsRefused) {
  ExpectRefused("terrain:\n  slope_deg: 60\n", "terrain.slope_deg", "[-20, 20]");
}
TEST(SimConditionKeys, PayloadOverTheKeysRangeIsRefused) {
  ExpectRefused("payload:\n  mass_kg: 500\n", "payload.mass_kg", "[0, 100]");
}
TEST(SimConditionKeys, PayloadOffsetOutsideTheBodyRangeIsRefused) {
  ExpectRefused("payload:\n  com_offset_m: [0, 0, 2]\n", "payload.com_offset_m", "[-0.5, 0.5]");
}
TEST(SimConditionKeys, NegativeJointFrictionIsRefused) {
  ExpectRefused("motor:\n  joint_friction:\n    coulomb_nm: -0.1\n",
                "motor.joint_friction.coulomb_nm", "[0, 2]");
}
TEST(SimConditionKeys, RoughRmsAboveFiveCentimetresIsRefused) {
  ExpectRefused("terrain:\n  rough:\n    rms_m: 0.2\n", "terrain.rough.rms_m", "[0, 0.05]");
}
TEST(SimConditionKeys, MotionVariationAboveTwentyPercentIsRefused) {
  ExpectRefused("motion_variation:\n  rate_amplitude: 0.5\n", "motion_variation.rate_amplitude",
                "[0, 0.2]");
}
TEST(SimConditionKeys, SlopeOnStairsIsRefused) {
  ExpectRefused("terrain:\n  type: stairs\n  slope_deg: 5\n", "terrain.slope_deg", "flat");
}
TEST(SimConditionKeys, SlopeAndRoughTogetherAreRefused) {
  ExpectRefused("terrain:\n  slope_deg: 5\n  rough:\n    rms_m: 0.01\n", "terrain.rough.rms_m",
                "both");
}
TEST(SimConditionKeys, ProgrammaticSlopeIsRangeCheckedToo) {
  SimConfig cfg = Config();
  cfg.terrain.slope_rad = 60.0 * kDeg;
  EXPECT_THROW(ValidateSimConfig(cfg), ConfigError);
}

}  // namespace
}  // namespace legwheel::sim
