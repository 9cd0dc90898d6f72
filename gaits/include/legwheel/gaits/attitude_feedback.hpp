// Attitude feedback of the legged gaits (walk, hybrid, trot): what the gait's controller does
// with the IMU's attitude (the sensor sample's q_WB, as a real robot measures it), on top of the
// planned joint trajectories. It never reads the terrain or the simulator's condition.
#pragma once

#include <array>

#include "legwheel/gaits/gait.hpp"
#include "legwheel/robot_description.hpp"
#include "legwheel/types.hpp"

namespace legwheel::gaits {

/// Height of the upper rim of lower_rim's side (upper L for lower L, upper R for lower R) above
/// the lower rim, each at its lowest point along the body's vertical (hip frame -z), m, at
/// (theta, beta). Near 0 or below, the leg stands on both rims (two contacts ~0.1 m apart).
/// lower_rim: kLowerL or kLowerR. No allocation.
double UpperRimClearanceM(const RobotDescription& robot, RimSegment lower_rim,
                          const LegAngles& angles);

/// The feedback's state: the low-passed pitch, updated once per control tick. Does not allocate.
class AttitudeFeedbackLoop {
 public:
  /// Any gait; only a legged one (kind legged) with foothold_pitch_gain > 0 moves the plan.
  AttitudeFeedbackLoop(const RobotDescription& robot, const Gait& gait);
  /// Filters the measured pitch of `sample` at sim time t_s (s) and updates the shift.
  void Update(double t_s, const SensorSample& sample);
  /// The planned (theta, beta) of `leg` with its stance segment's centre (toe G, or the lower
  /// rim's centre) moved fore-aft by ToeShiftXM() in the hip frame (and, heading hold, its x
  /// about foot_x scaled by 1 + StrideScaleDelta(leg)), through the toe IK or Newton
  /// on the rim centre. Returns `planned` when inactive or the moved target is out of reach.
  /// Lower-rim legs with feedback.min_rim_clearance_m > 0: the leg's shift is reduced (bisection
  /// on its fraction, 6 steps) until UpperRimClearanceM is at least that, or the plan's own
  /// clearance where that is less.
  LegAngles Adjust(int leg, const LegAngles& planned) const;
  /// Fore-aft shift of the stance points now (hip frame x, m; < 0: backward).
  double ToeShiftXM() const { return shift_x_m_; }
  /// Heading hold: the scale of `leg`'s fore-aft excursion about foot_x minus 1 (> 0: a longer
  /// stride).
  double StrideScaleDelta(int leg) const { return stride_delta_[leg]; }

 private:
  RobotDescription robot_;
  AttitudeFeedback fb_;
  double stand_height_m_;
  std::array<RimSegment, kNumLegs> segment_{};
  /// `planned` with the lower rim's centre of `leg` moved fore-aft by shift_x_m (Newton);
  /// *ok = false (and `planned` returned) when it does not converge or leaves the theta range.
  LegAngles MoveRimCentre(int leg, const LegAngles& planned, double shift_x_m, bool* ok) const;

  /// The fore-aft shift of `leg`'s stance segment centre now (the lean's shift plus the heading
  /// hold's stride scaling of the planned centre's x about foot_x), m.
  double LegShiftXM(int leg, const LegAngles& planned) const;

  bool active_ = false;
  bool heading_ = false;  // heading hold on (heading_gain > 0)
  bool started_ = false;
  double t_last_s_ = 0.0;
  double pitch_lp_rad_ = 0.0;
  double shift_x_m_ = 0.0;
  double foot_x_m_ = 0.0;
  double yaw_ref_rad_ = 0.0;  // yaw at the first update
  double yaw_err_rad_ = 0.0;  // low-passed yaw minus yaw_ref (wrapped)
  std::array<double, kNumLegs> stride_delta_{};
};

}  // namespace legwheel::gaits
