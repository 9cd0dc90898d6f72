// The closed-loop climb (climb_feedback.hpp) fed with synthetic sensor samples: a robot that
// follows the plan gets the plan back; a body that lags slows the plan's clock; a leg that has
// not touched down stops it.
#include "climb_feedback.hpp"  // gaits/src: the controller is internal to legwheel_gaits

#include <gtest/gtest.h>

#include <cmath>

#include "gait_test_util.hpp"
#include "legwheel/gaits/gait.hpp"
#include "legwheel/rim.hpp"

namespace legwheel::gaits {
namespace {

using test::Robot;

// The toe climb's plan (the rim climb's rims meet their nosings in stance, which the
// controller's re-anchoring does not follow).
GaitPlan ClimbPlan() { return MakeGaitPlan(Robot(), LoadGait(GaitFilePath("climb_toe"))); }

// The sensor sample of a robot exactly on the plan at plan time t: encoders at the planned
// angles, IMU pitch of the planned body, each stance leg carrying `load_n` vertically at its
// planned contact point (motor torques of the static balance), swing legs unloaded.
SensorSample OnPlan(const GaitPlan& plan, double t, double load_n,
                    const std::array<bool, kNumLegs>& loaded = {true, true, true, true}) {
  SensorSample z;
  const double theta0 = Robot().linkage.theta0;
  const size_t k =
      std::min(static_cast<size_t>(t / plan.timeline_dt_s + 0.5), plan.body_timeline.size() - 1);
  const double pitch = plan.body_timeline[k][2];
  // Rotation about +y by -pitch (nose up positive in x-z).
  z.q_WB = {std::cos(-pitch / 2), 0.0, std::sin(-pitch / 2), 0.0};
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const LegAngles a = PlannedLegAngles(plan, leg, t);
    const MotorAngles m = ToMotorAngles(a, theta0);
    z.motor_angle_rad[2 * leg] = m.phi_R_rad;
    z.motor_angle_rad[2 * leg + 1] = m.phi_L_rad;
    const LegSample& s = plan.timeline[leg][k];
    if (!s.stance || !loaded[leg]) continue;
    const RimSegment seg =
        s.contact_segment == RimSegment::kNone ? RimSegment::kToe : s.contact_segment;
    const RimPoint p =
        ComputeRimPoint(Robot().linkage, seg, s.contact_alpha_rad, a.theta_rad, a.beta_rad);
    const Vec2 f_H = RotBeta(-pitch) * Vec2(0.0, load_n);
    const Vec2 tau_eta = -p.J_eta.transpose() * f_H;  // (tau_theta, tau_beta)
    // tau_theta = tau_R - tau_L, tau_beta = tau_R + tau_L.
    z.motor_torque_nm[2 * leg] = 0.5 * (tau_eta(1) + tau_eta(0));
    z.motor_torque_nm[2 * leg + 1] = 0.5 * (tau_eta(1) - tau_eta(0));
  }
  return z;
}

LegAngles Commanded(const std::array<double, kNumMotors>& m, int leg) {
  return ToLegAngles({m[2 * leg], m[2 * leg + 1]}, Robot().linkage.theta0);
}

// Fed the sensors of a robot on the plan, the controller commands the plan (RMS under 1 deg)
// and its clock keeps the plan's time, over the whole climb.
TEST(ClimbFeedback, RobotOnThePlanGetsThePlanBack) {
  const GaitPlan plan = ClimbPlan();
  ClimbFeedback fb(Robot(), plan);
  std::array<double, kNumMotors> cmd{};
  double worst = 0.0, worst_t = 0.0, sum_sq = 0.0;
  long count = 0;
  const double dt = 1e-3;
  for (double t = 0.0; t < plan.end_time_s; t += dt) {
    fb.Command(t, OnPlan(plan, std::max(0.0, t - dt), 60.0), &cmd);
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const LegAngles a = Commanded(cmd, leg), p = PlannedLegAngles(plan, leg, t);
      const double e =
          std::max(std::abs(a.theta_rad - p.theta_rad), std::abs(a.beta_rad - p.beta_rad));
      if (e > worst) worst = e, worst_t = t;
      sum_sq += e * e;
      ++count;
    }
  }
  // Leg odometry drifts by ~2 mm over the climb (each touch-down anchors on the estimate one
  // sample late), which near the stretched edge stances (theta ~150 deg) is a few degrees.
  EXPECT_LT(std::sqrt(sum_sq / count) * 180.0 / M_PI, 1.0);
  EXPECT_LT(worst * 180.0 / M_PI, 4.0) << "at t = " << worst_t;
  EXPECT_NEAR(fb.PlanTimeAt(plan.end_time_s - 0.1), plan.end_time_s - 0.1, 0.05);
}

// When the robot stays where it was at t = 5 s while the plan moves on, the estimated body
// lags and the plan's clock slows to a fifth.
TEST(ClimbFeedback, LaggingBodySlowsThePlan) {
  const GaitPlan plan = ClimbPlan();
  ClimbFeedback fb(Robot(), plan);
  std::array<double, kNumMotors> cmd{};
  for (double t = 0.0; t < 5.0; t += 1e-3) fb.Command(t, OnPlan(plan, t, 60.0), &cmd);
  const double tau0 = fb.PlanTimeAt(5.0);
  // Frozen sensors: the legs do not move, so the body does not either.
  const SensorSample frozen = OnPlan(plan, 5.0, 60.0);
  for (double t = 5.0; t < 8.0; t += 1e-3) fb.Command(t, frozen, &cmd);
  EXPECT_LT(fb.PlanTimeAt(8.0) - tau0, 1.5);
}

// A leg the plan puts in stance that carries no load stops the plan's clock (after a short
// grace) while it descends.
TEST(ClimbFeedback, LegWithoutTouchDownStopsTheClock) {
  const GaitPlan plan = ClimbPlan();
  // First touch-down of LH after the start.
  const auto& tl = plan.timeline[kLH];
  size_t k = 1;
  while (k < tl.size() && tl[k].stance) ++k;
  while (k < tl.size() && !tl[k].stance) ++k;
  const double t_td = k * plan.timeline_dt_s;
  ClimbFeedback fb(Robot(), plan);
  std::array<double, kNumMotors> cmd{};
  std::array<bool, kNumLegs> loaded = {true, true, true, true};
  double t = 0.0;
  for (; t < t_td + 0.5; t += 1e-3) {
    if (t >= t_td - 0.05) loaded[kLH] = false;
    fb.Command(t, OnPlan(plan, std::min(t, t_td), 60.0, loaded), &cmd);
  }
  EXPECT_LT(fb.PlanTimeAt(t) - t_td, 0.1);
  EXPECT_FALSE(fb.InContact(kLH));
}

}  // namespace
}  // namespace legwheel::gaits
