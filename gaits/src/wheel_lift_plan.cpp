// Wheel-lift plan (wheel_lift_plan.hpp).
#include "legwheel/gaits/wheel_lift_plan.hpp"

#include <cmath>

#include "legwheel/gaits/gait_plan.hpp"
#include "plan_internal.hpp"

namespace legwheel::gaits {
namespace {

// Distance rolled t_s after the start of a trapezoidal profile: accelerate at a to v, cruise
// for cruise_s, decelerate to a stop (cruise_s < 0: no stop, cruise on).
double TrapezoidDistance(double t_s, double v, double a, double cruise_s) {
  if (t_s <= 0.0) return 0.0;
  const double ta = v / a;
  if (t_s < ta) return 0.5 * a * t_s * t_s;
  const double x_a = 0.5 * v * ta;
  if (cruise_s < 0.0 || t_s < ta + cruise_s) return x_a + v * (t_s - ta);
  const double u = std::min(t_s - ta - cruise_s, ta);
  return x_a + v * cruise_s + v * u - 0.5 * a * u * u;
}

// (theta, beta) of a support leg whose lowest tyre point lies at (x_H, -hip_height_m) in its
// hip frame: bisection on theta (the leg lengthens as it opens) inside bisection on beta (the
// point moves fore-aft as the leg turns).
LegAngles SolveSupportPose(const RobotDescription& robot, const Gait& g, double x_H,
                           double hip_height_m) {
  const double th_lo = robot.linkage.theta0 + 0.5 * M_PI / 180.0, th_hi = 100.0 * M_PI / 180.0;
  auto theta_for = [&](double beta) {
    double lo = th_lo, hi = th_hi;
    if (-LowestLegPoint(robot, {hi, beta}).y() < hip_height_m)
      PlanFail(g, "lift.height_m", "the other legs cannot raise the body that high");
    for (int k = 0; k < 40; ++k) {
      const double mid = 0.5 * (lo + hi);
      (-LowestLegPoint(robot, {mid, beta}).y() < hip_height_m ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
  };
  const double b_max = 40.0 * M_PI / 180.0;
  auto x_at = [&](double beta) { return LowestLegPoint(robot, {theta_for(beta), beta}).x(); };
  double lo = -b_max, hi = b_max;
  const double x_lo = x_at(lo), x_hi = x_at(hi);
  if ((x_H - x_lo) * (x_H - x_hi) > 0.0)
    PlanFail(g, "lift.shift_m", "out of the fore-aft reach of the legs at this height");
  const bool rising = x_hi > x_lo;
  for (int k = 0; k < 40; ++k) {
    const double mid = 0.5 * (lo + hi);
    ((x_at(mid) < x_H) == rising ? lo : hi) = mid;
  }
  const double beta = 0.5 * (lo + hi);
  return {theta_for(beta), beta};
}

}  // namespace

WheelLiftPlan MakeWheelLiftPlan(const RobotDescription& robot, const Gait& gait) {
  if (gait.kind != GaitKind::kWheelLift) PlanFail(gait, "kind", "must be wheel_lift");
  const LiftParams& l = gait.lift;
  if (gait.speed_mps < 0.05)
    PlanFail(gait, "motion.speed_mps", "wheel_lift rolls: at least 0.05 m/s");
  WheelLiftPlan p;
  p.gait = gait;
  p.theta0_rad = robot.linkage.theta0;
  p.rho_m = robot.linkage.R + robot.linkage.r;
  const LegAngles wheel{gait.wheel_theta_rad, 0.0};
  p.body_height_m = -LowestLegPointZ(robot, wheel) - robot.p_BoH_B[0].z();
  // Stop after whole wheel turns: every leg is back at its start pose, toe down.
  const double v = gait.speed_mps, a = l.accel_mps2;
  const double x_ramps = v * v / a;
  const double turn = 2.0 * M_PI * p.rho_m;
  const double turns = std::ceil((x_ramps + v * l.roll_time_s) / turn - 1e-9);
  p.x_stop_m = turns * turn;
  p.cruise_s = (p.x_stop_m - x_ramps) / v;
  p.t_roll_s = gait.start_delay_s;
  p.t_stop_s = p.t_roll_s + 2.0 * v / a + p.cruise_s;
  p.t_open_s = p.t_stop_s + 0.5;
  p.t_close_s = p.t_open_s + l.open_s + l.hold_s;
  p.t_down_s = p.t_close_s + l.open_s;
  p.t_roll_on_s = p.t_down_s + 0.5;
  p.end_time_s = p.t_roll_on_s + v / a + l.roll_after_s;
  p.windows.push_back({"lift", p.t_open_s, p.t_down_s});
  // The lifted leg keeps its wheel; its diagonal partner stands below its hip; the two legs
  // beside the lifted one move their contacts shift_m towards its end of the body, so that the
  // COM (between the hips) lies inside the triangle of the three support points.
  const double hip_height = p.body_height_m + robot.p_BoH_B[0].z() + l.height_m;
  const double toward = robot.p_BoH_B[l.leg].x() >= 0.0 ? 1.0 : -1.0;
  const int partner = (l.leg + 2) % kNumLegs;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    if (leg == l.leg) {
      p.lifted_pose[leg] = wheel;
      continue;
    }
    const double x_H = leg == partner ? 0.0 : toward * l.shift_m;
    p.lifted_pose[leg] = SolveSupportPose(robot, gait, x_H, hip_height);
  }
  return p;
}

LegAngles WheelLiftLegAngles(const WheelLiftPlan& p, int leg, double t_s) {
  const Gait& g = p.gait;
  const double v = g.speed_mps, a = g.lift.accel_mps2;
  double x = TrapezoidDistance(t_s - p.t_roll_s, v, a, p.cruise_s);
  if (t_s >= p.t_roll_on_s) x += TrapezoidDistance(t_s - p.t_roll_on_s, v, a, -1.0);
  const double beta_roll = -x / p.rho_m;
  // Opening and closing blend the pose relative to the stop (beta_roll is then -2 pi k). In
  // the closing, beta is back at the rolling phase after beta_return_fraction of it: the
  // support legs' theta sags under the load, so the lifted wheel touches before the closing
  // ends, and a beta still short of the rolling phase then stays short (held by friction
  // with four wheels down), the diagonals out of phase while rolling on.
  double u = 0.0, u_beta = 0.0;
  if (t_s > p.t_open_s && t_s < p.t_down_s) {
    const double open_s = g.lift.open_s;
    if (t_s < p.t_close_s) {
      u = u_beta = SmoothStep((t_s - p.t_open_s) / open_s);
    } else {
      u = 1.0 - SmoothStep((t_s - p.t_close_s) / open_s);
      u_beta = 1.0 - SmoothStep((t_s - p.t_close_s) / (g.lift.beta_return_fraction * open_s));
    }
  }
  const LegAngles& to = p.lifted_pose[leg];
  return {g.wheel_theta_rad + u * (to.theta_rad - g.wheel_theta_rad),
          beta_roll + u_beta * to.beta_rad};
}

bool WheelLiftPlannedStance(const WheelLiftPlan& p, int leg, double t_s) {
  if (leg != p.gait.lift.leg) return true;
  const double half = 0.5 * p.gait.lift.open_s;
  return t_s < p.t_open_s + half || t_s >= p.t_close_s + half;
}

}  // namespace legwheel::gaits
