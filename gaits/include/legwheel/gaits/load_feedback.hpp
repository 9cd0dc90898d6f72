// Per-leg load feedback of the legged gaits (walk, hybrid, trot): what a position-controlled
// legged robot does with its proprioception on uneven ground. Every leg's vertical ground force
// comes from its motor torques and encoders (the static balance F = -J^-T tau at the stance
// segment's lowest point along the gravity the IMU measures); never the terrain or the
// simulator's truth. On top of the planned joint trajectories, each leg's stance point (toe G
// or the lower rim's centre) moves along the body's vertical by an offset:
// - planned stance (between stance_from and stance_to; the hind legs between stance_from_hind
//   and stance_to_hind): a leg carrying less than low_share of the stance legs' mean force
//   extends until it carries target_share of it (rate proportional to the shortfall, bounded),
//   a leg carrying more than high_share times the mean shortens; in between the offset is held;
// - late swing: a leg already carrying more than early_contact_n stops descending (it met the
//   ground early);
// - swing: the offset returns to 0 over the first fade_fraction of the swing;
// - mid-swing (swing_from .. swing_to): a leg carrying more than swing_contact_n drags over the
//   ground and lifts (at swing_lift_rate_mps, at most max_shorten_m) for the rest of the swing;
//   the lift carries into the stance;
// - swing strike (from strike_from of the swing): a leg whose ground force's magnitude exceeds
//   strike_contact_n has
//   met the ground in its path; its stance point stops where it is in the world (moving back
//   in the hip frame at the gait's speed, at most strike_max_shift_m behind the plan) and stops
//   descending, so the swing does not push the leg through the bump; the fore-aft shift
//   carries into the stance and fades in the next swing;
// - levelling (level_roll_gain or level_pitch_gain > 0): every leg's offset also raises the low
//   side of the body by the attitude's fast deviation from its slow mean (the ground's slope
//   stays the attitude feedback's), beyond a dead band.
// Inside the dead band (low_share .. high_share) nothing starts moving, so level ground runs
// the plan.
#pragma once

#include <algorithm>
#include <array>

#include "legwheel/gaits/gait.hpp"
#include "legwheel/robot_description.hpp"
#include "legwheel/types.hpp"

namespace legwheel::gaits {

/// The feedback's state: per leg the filtered vertical force and the offset. Does not allocate
/// after construction.
class LoadFeedbackLoop {
 public:
  /// Any gait; only a legged one (kind legged) with load_feedback.extend_rate_mps > 0 moves
  /// the plan.
  LoadFeedbackLoop(const RobotDescription& robot, const Gait& gait);
  /// Estimates every leg's vertical force from `sample` (encoders, motor torques, attitude) and
  /// updates the offsets at sim time t_s (s, growing from call to call). `commanded`: every
  /// leg's (theta, beta) target before this feedback, rad (the late-swing hold keeps the stance
  /// point of that target where it was at the early contact). No allocation.
  void Update(double t_s, const SensorSample& sample,
              const std::array<LegAngles, kNumLegs>& commanded);
  /// `commanded` (the target of `leg` before this feedback) with its stance point moved
  /// ExtensionM(leg) down along the hip frame's -z and ShiftM(leg) along its x, through the toe IK
  /// or Newton on the rim centre. Returns `commanded` when inactive, at offset 0 or when the moved
  /// point is out of reach. No allocation.
  LegAngles Adjust(int leg, const LegAngles& commanded) const;
  /// Fore-aft shift of `leg`'s stance point now (hip frame x), m: < 0 behind the plan (a swing
  /// strike).
  double ShiftM(int leg) const { return legs_[leg].dx_m * weight_; }
  /// Offset of `leg` now, m: > 0 extended (stance point lower), < 0 shortened.
  double ExtensionM(int leg) const {
    return std::clamp(legs_[leg].ext_m + level_m_[leg], -fb_.max_shorten_m, fb_.max_extend_m) *
           weight_;
  }
  /// Filtered vertical ground force on `leg` from its torques, N (> 0: the ground pushes up).
  double VerticalForceN(int leg) const { return legs_[leg].fz_n; }
  /// True when the feedback can move the plan.
  bool Active() const { return active_; }

 private:
  struct LegState {
    double fz_n = 0.0;        // filtered vertical force, N
    double f_norm_n = 0.0;    // filtered magnitude of the ground force, N (any direction)
    double ext_m = 0.0;       // offset, m (> 0: extended)
    double ext_lo_m = 0.0;    // offset at the last lift-off, m
    double lift_m = 0.0;      // swing: lift after a mid-swing contact, m (>= 0)
    bool was_swing = false;   // in swing at the previous tick
    bool holding = false;     // late swing: met the ground early, stance point held
    bool extending = false;   // stance: fell below low_share, extends up to target_share
    double z_hold_m = 0.0;    // ... at this height in the hip frame, m
    double dx_m = 0.0;        // fore-aft shift, hip frame, m (< 0: behind the plan)
    double dx_lo_m = 0.0;     // shift at the last lift-off, m
    bool striking = false;    // swing: met the ground in its path, world-stationary
    double x_strike_m = 0.0;  // ... stance point x in the hip frame now, m
  };
  /// Vertical ground force on `leg` (N) at measured angles `a` and body pitch (nose up > 0);
  /// *norm_n: the magnitude of the whole force (N).
  double VerticalForce(int leg, const LegAngles& a, double pitch_up_rad, const SensorSample& z,
                       double* norm_n) const;

  RobotDescription robot_;
  Gait gait_;
  LoadFeedback fb_;
  bool active_ = false;
  bool level_ = false;  // levelling on (a roll or pitch gain > 0)
  bool started_ = false;
  double t_last_s_ = 0.0;
  double weight_ = 0.0;  // gait blend weight (the offsets apply in full while the gait runs)
  std::array<RimSegment, kNumLegs> segment_{};
  std::array<LegState, kNumLegs> legs_{};
  // Levelling: fast and slow low-passed roll and pitch (rad), the levelling offsets (m).
  double roll_fast_ = 0.0, pitch_fast_ = 0.0, roll_slow_ = 0.0, pitch_slow_ = 0.0;
  std::array<double, kNumLegs> level_m_{};
};

/// `angles` with the centre of `segment` (toe G, or a lower rim's centre) moved by d_H in the
/// hip frame (m): toe IK for the toe, Newton on the centre for a rim. *ok = false (and `angles`
/// returned) when out of reach or the theta range. No allocation.
LegAngles MoveSegmentCentre(const RobotDescription& robot, RimSegment segment,
                            const LegAngles& angles, const Vec2& d_H, bool* ok);

}  // namespace legwheel::gaits
