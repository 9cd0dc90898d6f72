// The wheel-lift scenario's plan (wheel_lift.yaml): the closing that puts the lifted wheel down.
#include <gtest/gtest.h>

#include <cmath>

#include "gait_test_util.hpp"
#include "legwheel/config_reader.hpp"
#include "legwheel/gaits/command_source.hpp"
#include "legwheel/gaits/wheel_lift_plan.hpp"

namespace legwheel::gaits {
namespace {

using test::Robot;

// In the closing, the legs beside the lifted one are back at the rolling phase in beta (the
// lifted leg's beta) after beta_return_fraction of it, while their theta still lowers the body.
TEST(WheelLiftPlanTest, SupportLegsAreBackAtTheRollingPhaseBeforeTheClosingEnds) {
  const Gait g = LoadGait(GaitFilePath("wheel_lift"));
  ASSERT_LT(g.lift.beta_return_fraction, 1.0);
  const WheelLiftPlan plan = MakeWheelLiftPlan(Robot(), g);
  const int lifted = g.lift.leg;
  const double t = plan.t_close_s + g.lift.beta_return_fraction * g.lift.open_s;
  const double beta_roll = WheelLiftLegAngles(plan, lifted, t).beta_rad;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    SCOPED_TRACE(kLegNames[leg]);
    EXPECT_NEAR(WheelLiftLegAngles(plan, leg, t).beta_rad, beta_roll, 1e-9);
    // Halfway through the closing, the legs beside the lifted one are still turned.
    if (leg != lifted && leg != (lifted + 2) % kNumLegs) {
      const double t_half = plan.t_close_s + 0.5 * g.lift.open_s;
      EXPECT_GT(std::abs(WheelLiftLegAngles(plan, leg, t_half).beta_rad - beta_roll), 0.05);
    }
  }
  // The support legs (theta) still lower the body there.
  EXPECT_GT(WheelLiftLegAngles(plan, (lifted + 2) % kNumLegs, t).theta_rad,
            g.wheel_theta_rad + 0.1 * M_PI / 180.0);
}

}  // namespace
}  // namespace legwheel::gaits
