// From gait data to joint trajectories: free functions that plan, once at start-up, the
// (theta, beta) of every leg through the model's kinematics (leg_ik.hpp, rim.hpp), and then turn
// time into the eight motor position commands by table look-up (no allocation at 1 kHz).
//
// Legged gaits. In stance the leg rolls without slipping on its stance segment (the toe tyre of
// radius r about G, or a lower rim of radius R + r about L) while the hip moves forward at the
// commanded speed at constant height: with phi = beta + ref(theta) the segment's orientation,
// the segment centre C obeys, in the hip frame,
//     C_x(theta, beta) = X_mid - (rho) (phi - phi_mid) - v tau,   C_z = -(h - rho),
// tau the time from mid-stance, rho the segment's contact radius. So the hip advances v tau
// relative to the ground contact, including the roll of the segment. In swing C follows a
// cycloid from lift-off to the next touch-down, swing_height above the stance level.
// Wheel mode: theta fixed, beta = -x / (R + r) with x the distance rolled.
// Climb: see climb_plan.cpp (footholds on the step tops, body pose following the stair).
#pragma once

#include <array>
#include <vector>

#include "legwheel/gaits/gait.hpp"
#include "legwheel/leg_ik.hpp"

namespace legwheel::gaits {

/// One planned sample of a leg.
struct LegSample {
  LegAngles angles;                                ///< (theta, beta), rad
  bool stance = false;                             ///< planned stance
  double contact_alpha_rad = 0.0;                  ///< planned contact alpha on the stance segment
  RimSegment contact_segment = RimSegment::kNone;  ///< planned contact segment (kNone: swing)
  Vec2 p_HoC_H = Vec2::Zero();                     ///< stance-segment centre in the hip frame, m
};

/// Everything the 1 kHz path needs, computed once (immutable afterwards).
struct GaitPlan {
  Gait gait;
  double theta0_rad = 0.0;                    ///< from the robot description
  double rho_m = 0.0;                         ///< contact radius of the stance segment
  std::array<LegAngles, kNumLegs> neutral{};  ///< standing pose (mid-stance), rad
  double body_height_m = 0.0;                 ///< body COM height above the ground at t = 0
  /// Legged gaits: one cycle per leg, sample k at the leg's phase k / size (legs differ only
  /// through the body sway, which follows global time).
  std::array<std::vector<LegSample>, kNumLegs> cycles;
  /// Climb: every leg's trajectory on a uniform time grid of step timeline_dt_s from t = 0.
  double timeline_dt_s = 0.0;
  std::array<std::vector<LegSample>, kNumLegs> timeline;
  std::vector<std::array<double, 3>> body_timeline;  ///< climb: planned body (x, z, pitch)
  double end_time_s = 0.0;                           ///< climb: time the plan ends (on top)
};

/// Plans a gait for a robot. Throws ConfigError naming the gait's source and the parameter
/// when the plan is infeasible (out of reach, contact leaving the stance segment, ...).
GaitPlan MakeGaitPlan(const RobotDescription& robot, const Gait& gait);

/// Planned (theta, beta) of `leg` at time t_s (s since the start), including the start-up
/// blend from the neutral pose and the stop. Does not allocate.
LegAngles PlannedLegAngles(const GaitPlan& plan, int leg, double t_s);

/// Planned stance flag of `leg` at t_s (the schedule; false before the gait has started).
bool PlannedStance(const GaitPlan& plan, int leg, double t_s);

/// True in the first ToeSwingProfile::load_fraction of a planned stance of a legged gait with a
/// raised touch-down (soft loading): the toe is still being lowered, so it may not touch yet.
bool PlannedLoading(const GaitPlan& plan, int leg, double t_s);

/// The eight motor position targets at t_s ([phi_R, phi_L] per leg, rad). Does not allocate.
void PlannedMotorAngles(const GaitPlan& plan, double t_s,
                        std::array<double, kNumMotors>* motor_angle_rad);

/// Fore-aft body sway of a four-beat walk at time t_s, m (0 when gait.body_sway_m is 0): the
/// body is furthest back (-body_sway_m) at the middle of each front leg's swing and furthest
/// forward at the middle of each hind leg's swing, moving the COM away from the diagonal of
/// the support triangle. Added to the body's forward motion in the stance trajectories.
double BodySwayX(const Gait& gait, double t_s);

/// Planned forward distance of the body from t = 0 to t_s, m (legged and wheel gaits).
double PlannedDistance(const GaitPlan& plan, double t_s);

/// Lowest point of the whole leg (all five segments) in the hip frame at (theta, beta), for
/// clearance checks: returns its z, m.
double LowestLegPointZ(const RobotDescription& robot, const LegAngles& angles);
/// The same lowest point (x, z) in the hip frame, m.
Vec2 LowestLegPoint(const RobotDescription& robot, const LegAngles& angles);

/// Stance-segment frame helper: centre C in the hip frame and orientation phi = beta + ref.
struct SegmentPose {
  Vec2 p_HoC_H;  ///< centre, m
  double phi_rad = 0.0;
  Mat2 dC_deta;  ///< dC/d(theta, beta)
  Vec2 dphi_deta;
  double alpha_min = 0.0, alpha_max = 0.0;  ///< segment's alpha range at this theta
};
/// Pose of `segment`'s centre at (theta, beta). Segment: toe, lower or upper rim.
SegmentPose ComputeSegmentPose(const RobotDescription& robot, RimSegment segment,
                               const LegAngles& angles);

}  // namespace legwheel::gaits
