// The transform scenario's plan (transform.yaml): wheel mode, the two transformations through
// the rim segments, the legged gait in between, and its refusal of bad parameters.
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "gait_test_util.hpp"
#include "legwheel/config_reader.hpp"
#include "legwheel/gaits/command_source.hpp"
#include "legwheel/gaits/transform_plan.hpp"

namespace legwheel::gaits {
namespace {

constexpr double kDeg = M_PI / 180.0;

using test::Robot;

TransformPlan Plan() {
  const Gait g = LoadGait(GaitFilePath("transform"));
  return MakeTransformPlan(Robot(), g, LoadGait(GaitFilePath(g.transform.legged_gait)));
}

// Wheel mode (theta at the stop) at the start and the end, the legged stance theta in between,
// and the commands continuous throughout (no jump of a motor target between 1 ms ticks).
TEST(TransformPlanTest, PassesFromWheelThroughLegsBackToWheelContinuously) {
  const TransformPlan plan = Plan();
  const double theta_w = plan.gait.wheel_theta_rad;
  EXPECT_NEAR(TransformLegAngles(plan, 0, 0.0).theta_rad, theta_w, 1e-9);
  EXPECT_NEAR(TransformLegAngles(plan, 0, plan.end_time_s).theta_rad, theta_w, 1e-9);
  const double t_mid = 0.5 * (plan.open.EndS() + plan.close.t_begin_s);
  EXPECT_GT(TransformLegAngles(plan, 0, t_mid).theta_rad, 60.0 * kDeg);
  for (int leg = 0; leg < kNumLegs; ++leg) {
    LegAngles prev = TransformLegAngles(plan, leg, 0.0);
    double worst = 0.0;
    for (double t = 1e-3; t <= plan.end_time_s; t += 1e-3) {
      const LegAngles a = TransformLegAngles(plan, leg, t);
      worst = std::max(
          {worst, std::abs(a.theta_rad - prev.theta_rad), std::abs(a.beta_rad - prev.beta_rad)});
      prev = a;
    }
    EXPECT_LT(worst, 1.0 * kDeg) << kLegNames[leg];
  }
  ASSERT_EQ(plan.windows.size(), 2u);
  EXPECT_EQ(plan.windows[0].name, "wheel_to_legs");
  EXPECT_EQ(plan.windows[1].name, "legs_to_wheel");
  EXPECT_LT(plan.windows[0].t_end_s, plan.windows[1].t_begin_s);
}

// The planned contact runs upper R -> lower R -> toe on the way into legs and toe -> lower L ->
// upper L on the way back: together every rim segment, and the body keeps moving forward.
TEST(TransformPlanTest, TransformationsRollOverEveryRimSegmentWhileMoving) {
  const TransformPlan plan = Plan();
  auto order = [](const TransformPath& p) {
    std::vector<RimSegment> seq;
    for (RimSegment s : p.contact_segment) {
      if (seq.empty() || seq.back() != s) seq.push_back(s);
    }
    return seq;
  };
  EXPECT_EQ(order(plan.open),
            (std::vector<RimSegment>{RimSegment::kUpperR, RimSegment::kLowerR, RimSegment::kToe}));
  EXPECT_EQ(order(plan.close),
            (std::vector<RimSegment>{RimSegment::kToe, RimSegment::kLowerL, RimSegment::kUpperL}));
  EXPECT_GT(plan.open.distance_m, 0.05);
  EXPECT_GT(plan.close.distance_m, 0.05);
}

std::string ErrorOf(const GaitOptions& opt) {
  try {
    CreateCommandSource("transform", Robot(), opt);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

// A wheel speed outside the transform's range is refused naming the option and the range.
TEST(TransformPlanTest, BadSpeedRefusedNamingOptionAndRange) {
  GaitOptions opt;
  opt.speed_mps = 0.9;
  const std::string e = ErrorOf(opt);
  EXPECT_NE(e.find("--speed"), std::string::npos) << e;
  EXPECT_NE(e.find("[0.15, 0.6]"), std::string::npos) << e;
}

}  // namespace
}  // namespace legwheel::gaits
