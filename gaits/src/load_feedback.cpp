// Per-leg load feedback: see load_feedback.hpp.
#include "legwheel/gaits/load_feedback.hpp"

#include <algorithm>
#include <cmath>

#include "legwheel/attitude.hpp"
#include "legwheel/gaits/gait_plan.hpp"
#include "legwheel/leg_ik.hpp"
#include "legwheel/rim.hpp"
#include "plan_internal.hpp"

namespace legwheel::gaits {

LoadFeedbackLoop::LoadFeedbackLoop(const RobotDescription& robot, const Gait& gait)
    : robot_(robot), gait_(gait), fb_(gait.load_feedback) {
  active_ = gait.kind == GaitKind::kLegged && fb_.extend_rate_mps > 0.0;
  level_ = fb_.level_roll_gain > 0.0 || fb_.level_pitch_gain > 0.0;
  for (int leg = 0; leg < kNumLegs; ++leg) segment_[leg] = StanceSegment(gait, leg);
}

double LoadFeedbackLoop::VerticalForce(int leg, const LegAngles& a, double pitch_up_rad,
                                       const SensorSample& z, double* norm_n) const {
  // The stance segment's lowest point along gravity: its rim coordinate is minus the segment's
  // orientation in the world's vertical plane.
  const SegmentPose s = ComputeSegmentPose(robot_, segment_[leg], a);
  const double alpha = -(s.phi_rad + pitch_up_rad);
  const RimPoint p = ComputeRimPoint(robot_.linkage, segment_[leg], alpha, a.theta_rad, a.beta_rad);
  const Vec2 tau = MotorToLegTorques(z.motor_torque_nm[2 * leg], z.motor_torque_nm[2 * leg + 1]);
  Vec2 f_H;
  *norm_n = 0.0;
  if (!StaticGroundForceH(p.J_eta, tau, &f_H)) return 0.0;
  *norm_n = f_H.norm();
  return (RotBeta(pitch_up_rad) * f_H).y();
}

void LoadFeedbackLoop::Update(double t_s, const SensorSample& z,
                              const std::array<LegAngles, kNumLegs>& commanded) {
  if (!active_) return;
  const double dt = started_ ? std::clamp(t_s - t_last_s_, 0.0, 0.1) : 0.0;
  t_last_s_ = t_s;
  double roll_rad, pitch_rad;
  RollPitchOf(z.q_WB, &roll_rad, &pitch_rad);
  const double pitch_up_rad = -pitch_rad;  // RollPitchOf: > 0 nose down
  const double k = started_ ? dt / (fb_.filter_s + dt) : 1.0;
  if (level_) {
    const double kf = started_ ? dt / (fb_.level_filter_s + dt) : 1.0;
    const double ks = started_ ? dt / (fb_.level_mean_s + dt) : 1.0;
    roll_fast_ += kf * (roll_rad - roll_fast_);
    pitch_fast_ += kf * (pitch_rad - pitch_fast_);
    roll_slow_ += ks * (roll_rad - roll_slow_);
    pitch_slow_ += ks * (pitch_rad - pitch_slow_);
  }
  started_ = true;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const LegAngles a = ToLegAngles({z.motor_angle_rad[2 * leg], z.motor_angle_rad[2 * leg + 1]},
                                    robot_.linkage.theta0);
    double norm_n = 0.0;
    legs_[leg].fz_n += k * (VerticalForce(leg, a, pitch_up_rad, z, &norm_n) - legs_[leg].fz_n);
    legs_[leg].f_norm_n += k * (norm_n - legs_[leg].f_norm_n);
  }
  weight_ = GaitWeight(gait_, t_s);
  if (weight_ < 1.0) return;  // start-up and stop: the offsets are held (and blended out)
  // The first cycle after the start-up blend is a transient of its own: no feedback yet.
  if (t_s < gait_.start_delay_s + gait_.ramp_s + gait_.period_s) return;
  if (level_) {
    // Beyond the dead band, a body pitched nose down (pitch > 0) extends the front legs, one
    // rolled left side up (roll > 0) shortens the left legs.
    const auto beyond = [&](double x) {
      return std::copysign(std::max(0.0, std::abs(x) - fb_.level_deadband_rad), x);
    };
    const double d_pitch = beyond(pitch_fast_ - pitch_slow_);
    const double d_roll = beyond(roll_fast_ - roll_slow_);
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const Eigen::Vector3d& hip = robot_.p_BoH_B[leg];
      level_m_[leg] = fb_.level_pitch_gain * hip.x() * std::sin(d_pitch) -
                      fb_.level_roll_gain * hip.y() * std::sin(d_roll);
    }
  }

  // The share: the mean vertical force of the legs the plan has in stance.
  double sum_n = 0.0;
  int n = 0;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    if (!ScheduledStance(gait_, leg, t_s)) continue;
    sum_n += legs_[leg].fz_n;
    ++n;
  }
  const double mean_n = n > 0 ? sum_n / n : 0.0;
  const double duty = gait_.duty_factor;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    LegState& L = legs_[leg];
    const double phase = LegPhase(gait_, leg, t_s);
    if (phase >= duty) {
      // Swing: fade the offset out, and hold the stance point where a late swing met the ground.
      const double s = (phase - duty) / (1.0 - duty);
      if (!L.was_swing) {
        L.was_swing = true;
        L.holding = false;
        L.ext_lo_m = L.ext_m;
        L.lift_m = 0.0;
        L.dx_lo_m = L.dx_m;
        L.striking = false;
      }
      if (fb_.swing_contact_n > 0.0 && s >= fb_.swing_from && s < fb_.swing_to &&
          L.fz_n > fb_.swing_contact_n) {
        L.lift_m = std::min(fb_.max_shorten_m, L.lift_m + fb_.swing_lift_rate_mps * dt);
      }
      L.ext_m = L.ext_lo_m * (1.0 - SmoothStep(s / fb_.fade_fraction)) - L.lift_m;
      const Vec2 c_H = ComputeSegmentPose(robot_, segment_[leg], commanded[leg]).p_HoC_H;
      const double z_m = c_H.y();
      if (L.striking) {
        L.x_strike_m -= gait_.speed_mps * dt;  // world-stationary: back at the body's speed
      } else {
        L.dx_m = L.dx_lo_m * (1.0 - SmoothStep(s / fb_.fade_fraction));
        if (fb_.strike_contact_n > 0.0 && s >= fb_.strike_from &&
            L.f_norm_n > fb_.strike_contact_n) {
          L.striking = true;
          L.x_strike_m = c_H.x() + L.dx_m;
          if (!L.holding) {
            L.holding = true;
            L.z_hold_m = z_m - L.ext_m;
          }
        }
      }
      if (L.striking) L.dx_m = std::clamp(L.x_strike_m - c_H.x(), -fb_.strike_max_shift_m, 0.0);
      if (!L.holding && fb_.early_contact_n > 0.0 && s >= fb_.early_from &&
          L.fz_n > fb_.early_contact_n) {
        L.holding = true;
        L.z_hold_m = z_m - L.ext_m;
      }
      if (L.holding) {
        L.ext_m =
            std::clamp(std::min(L.ext_m, z_m - L.z_hold_m), -fb_.max_shorten_m, fb_.max_extend_m);
      }
      continue;
    }
    if (L.was_swing) L.extending = false;
    L.was_swing = false;
    L.holding = false;
    L.striking = false;
    const double u = phase / duty;
    const bool hind = leg == kRH || leg == kLH;
    const double from = hind ? fb_.stance_from_hind : fb_.stance_from;
    const double to = hind ? fb_.stance_to_hind : fb_.stance_to;
    if (u < from || u > to || mean_n <= 0.0) continue;
    // Stance: extend while under-loaded, shorten while over-loaded, hold in between.
    double rate = 0.0;
    const double target_n = fb_.target_share * mean_n;
    if (L.fz_n < fb_.low_share * mean_n) L.extending = true;
    if (L.fz_n >= target_n) L.extending = false;
    if (L.extending) {
      rate = fb_.extend_rate_mps * std::min(1.0, (target_n - L.fz_n) / target_n);
    } else if (fb_.high_share > 0.0 && L.fz_n > fb_.high_share * mean_n) {
      const double high_n = fb_.high_share * mean_n;
      rate = -fb_.extend_rate_mps * std::min(1.0, (L.fz_n - high_n) / high_n);
    }
    L.ext_m = std::clamp(L.ext_m + rate * dt, -fb_.max_shorten_m, fb_.max_extend_m);
  }
}

LegAngles LoadFeedbackLoop::Adjust(int leg, const LegAngles& commanded) const {
  const double ext_m = ExtensionM(leg);
  const double dx_m = ShiftM(leg);
  if (!active_ || (ext_m == 0.0 && dx_m == 0.0)) return commanded;
  bool ok = false;
  return MoveSegmentCentre(robot_, segment_[leg], commanded, Vec2(dx_m, -ext_m), &ok);
}

LegAngles MoveSegmentCentre(const RobotDescription& robot, RimSegment segment,
                            const LegAngles& angles, const Vec2& d_H, bool* ok) {
  *ok = false;
  const Vec2 target = ComputeSegmentPose(robot, segment, angles).p_HoC_H + d_H;
  if (segment == RimSegment::kToe) {
    const IkResult ik = SolveToeIk(robot, target);
    if (!ik.ok()) return angles;
    *ok = true;
    return ik.angles;
  }
  LegAngles a = angles;
  for (int it = 0; it < 8; ++it) {
    const SegmentPose s = ComputeSegmentPose(robot, segment, a);
    const Vec2 f = s.p_HoC_H - target;
    if (f.norm() < 1e-9) break;
    const Mat2& j = s.dC_deta;
    const double det = j(0, 0) * j(1, 1) - j(0, 1) * j(1, 0);
    if (!(std::abs(det) > 1e-12)) return angles;
    a.theta_rad -= (j(1, 1) * f(0) - j(0, 1) * f(1)) / det;
    a.beta_rad -= (-j(1, 0) * f(0) + j(0, 0) * f(1)) / det;
  }
  if (!std::isfinite(a.theta_rad) || a.theta_rad < robot.theta_min ||
      a.theta_rad > robot.theta_max) {
    return angles;
  }
  *ok = true;
  return a;
}

}  // namespace legwheel::gaits
