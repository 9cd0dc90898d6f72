#include "legwheel/gaits/attitude_feedback.hpp"

#include <algorithm>
#include <cmath>

#include "legwheel/attitude.hpp"
#include "legwheel/gaits/gait_plan.hpp"
#include "legwheel/leg_ik.hpp"
#include "legwheel/rim.hpp"

namespace legwheel::gaits {

AttitudeFeedbackLoop::AttitudeFeedbackLoop(const RobotDescription& robot, const Gait& gait)
    : robot_(robot), fb_(gait.feedback), stand_height_m_(gait.stand_height_m) {
  active_ =
      gait.kind == GaitKind::kLegged && (fb_.foothold_pitch_gain > 0.0 || fb_.heading_gain > 0.0);
  heading_ = gait.kind == GaitKind::kLegged && fb_.heading_gain > 0.0;
  foot_x_m_ = gait.foot_x_m;
  for (int leg = 0; leg < kNumLegs; ++leg) segment_[leg] = StanceSegment(gait, leg);
}

void AttitudeFeedbackLoop::Update(double t_s, const SensorSample& sample) {
  if (!active_) return;
  double roll, pitch;
  RollPitchOf(sample.q_WB, &roll, &pitch);
  const double yaw = YawOf(sample.q_WB);
  if (!started_) {
    started_ = true;
    pitch_lp_rad_ = pitch;
    yaw_ref_rad_ = yaw;
    yaw_err_rad_ = 0.0;
  } else {
    const double dt = std::clamp(t_s - t_last_s_, 0.0, 0.1);
    pitch_lp_rad_ += dt / (fb_.filter_s + dt) * (pitch - pitch_lp_rad_);
    const double err = std::remainder(yaw - yaw_ref_rad_, 2.0 * M_PI);
    yaw_err_rad_ += dt / (fb_.heading_filter_s + dt) * (err - yaw_err_rad_);
  }
  t_last_s_ = t_s;
  if (heading_) {
    // Turned right (yaw < 0): the right legs' strides lengthen, the left legs' shorten.
    const double beyond = std::copysign(
        std::max(0.0, std::abs(yaw_err_rad_) - fb_.heading_deadband_rad), yaw_err_rad_);
    const double k =
        std::clamp(fb_.heading_gain * beyond, -fb_.heading_max_scale, fb_.heading_max_scale);
    for (int leg = 0; leg < kNumLegs; ++leg) {
      stride_delta_[leg] = robot_.p_BoH_B[leg].y() > 0.0 ? k : -k;
    }
  }
  if (fb_.foothold_pitch_gain <= 0.0) return;
  // The line of gravity through the COM meets the ground h tan(pitch) ahead of the point below
  // the body centre (pitch > 0: nose down, it falls forward); the stance points follow it. The
  // pitch inside the dead band (a level body's own pitching) is left to the plan.
  const double lean_rad =
      std::copysign(std::max(0.0, std::abs(pitch_lp_rad_) - fb_.pitch_deadband_rad), pitch_lp_rad_);
  shift_x_m_ = std::clamp(fb_.foothold_pitch_gain * stand_height_m_ * std::tan(lean_rad),
                          -fb_.max_shift_m, fb_.max_shift_m);
}

LegAngles AttitudeFeedbackLoop::MoveRimCentre(int leg, const LegAngles& planned, double shift_x_m,
                                              bool* ok) const {
  // The lower rim's centre moved by the shift, Newton from the planned angles.
  const Vec2 target =
      ComputeSegmentPose(robot_, segment_[leg], planned).p_HoC_H + Vec2(shift_x_m, 0.0);
  LegAngles a = planned;
  *ok = false;
  for (int it = 0; it < 8; ++it) {
    const SegmentPose s = ComputeSegmentPose(robot_, segment_[leg], a);
    const Vec2 f = s.p_HoC_H - target;
    if (f.norm() < 1e-9) break;
    const Mat2& j = s.dC_deta;
    const double det = j(0, 0) * j(1, 1) - j(0, 1) * j(1, 0);
    if (!(std::abs(det) > 1e-12)) return planned;
    a.theta_rad -= (j(1, 1) * f(0) - j(0, 1) * f(1)) / det;
    a.beta_rad -= (-j(1, 0) * f(0) + j(0, 0) * f(1)) / det;
  }
  if (!std::isfinite(a.theta_rad) || a.theta_rad < robot_.theta_min ||
      a.theta_rad > robot_.theta_max) {
    return planned;
  }
  *ok = true;
  return a;
}

double AttitudeFeedbackLoop::LegShiftXM(int leg, const LegAngles& planned) const {
  if (stride_delta_[leg] == 0.0) return shift_x_m_;
  const double x = ComputeSegmentPose(robot_, segment_[leg], planned).p_HoC_H.x();
  return shift_x_m_ + (x - foot_x_m_) * stride_delta_[leg];
}

LegAngles AttitudeFeedbackLoop::Adjust(int leg, const LegAngles& planned) const {
  if (!active_) return planned;
  const double shift_x_m = LegShiftXM(leg, planned);
  if (shift_x_m == 0.0) return planned;
  if (segment_[leg] == RimSegment::kToe) {
    const Vec2 g = ComputeSegmentPose(robot_, RimSegment::kToe, planned).p_HoC_H;
    const IkResult ik = SolveToeIk(robot_, g + Vec2(shift_x_m, 0.0));
    return ik.ok() ? ik.angles : planned;
  }
  bool ok = false;
  const LegAngles full = MoveRimCentre(leg, planned, shift_x_m, &ok);
  if (!ok || fb_.min_rim_clearance_m <= 0.0) return full;
  // Opening the leg far enough brings the upper rim of the same side down to the ground: the
  // rim then rocks between two points ~0.1 m apart. Keep its clearance (or the plan's own,
  // where that is less) by reducing this leg's shift (bisection on the shift's fraction).
  const double need =
      std::min(fb_.min_rim_clearance_m, UpperRimClearanceM(robot_, segment_[leg], planned));
  if (UpperRimClearanceM(robot_, segment_[leg], full) >= need) return full;
  double lo = 0.0, hi = 1.0;
  LegAngles best = planned;
  for (int it = 0; it < 6; ++it) {
    const double mid = 0.5 * (lo + hi);
    const LegAngles a = MoveRimCentre(leg, planned, mid * shift_x_m, &ok);
    if (ok && UpperRimClearanceM(robot_, segment_[leg], a) >= need) {
      lo = mid;
      best = a;
    } else {
      hi = mid;
    }
  }
  return best;
}

double UpperRimClearanceM(const RobotDescription& robot, RimSegment lower_rim,
                          const LegAngles& angles) {
  const RimSegment upper =
      lower_rim == RimSegment::kLowerL ? RimSegment::kUpperL : RimSegment::kUpperR;
  const RimGeometry g = ComputeRimGeometry(
      robot.linkage, std::clamp(angles.theta_rad, robot.linkage.theta0, robot.theta_max));
  // Lowest points along the body's vertical: the points nearest a far point below the hip.
  const Vec2 far_below(0.0, -100.0);
  const RimProjection pl = ProjectOntoSegment(g, lower_rim, angles.beta_rad, far_below);
  const RimProjection pu = ProjectOntoSegment(g, upper, angles.beta_rad, far_below);
  return EvaluateRimPoint(g, upper, pu.alpha_rad, angles.beta_rad).p_H.y() -
         EvaluateRimPoint(g, lower_rim, pl.alpha_rad, angles.beta_rad).p_H.y();
}

}  // namespace legwheel::gaits
