// The stair climb run closed-loop on proprioception (climb.closed_loop): the planned climb
// (climb_plan.cpp) gives the body path and every leg's footholds and swings in the world; at
// 1 kHz this controller estimates where the body really is from the sensors a real robot has
// (encoders, motor torques, IMU attitude), re-anchors every stance at the point where the leg
// really touched down, aims every swing at its planned world foothold from the estimated body,
// and slows the plan's clock while the body lags or a leg has not touched down yet.
//
// - Contact: from the motor torques, F = -J^-T tau (the leg's static balance at its planned
//   contact point), with hysteresis on the vertical component.
// - Body position: leg odometry. Each anchored stance leg in contact gives the body position
//   from its anchor minus the measured leg vector (encoders) turned by the IMU pitch; the mean
//   over those legs is the estimate. The world of the estimate starts as the plan's.
// - Stance: the leg keeps its anchor (toe centre, or the tyre point on a nosing) fixed while
//   the hip follows the planned body, so every stance leg drives the body to the same pose.
// - Swing: the planned world path of the toe, from where the leg lifted off to the planned
//   foothold, in the hip frame of the estimated body (blended from the planned body's at the
//   lift-off, so the command does not jump).
// - Waiting: a leg the plan has in stance that has not touched down keeps descending slowly;
//   the plan's clock stops until it touches down (or a time-out) and runs slower when the
//   estimated body lags the planned one.
#pragma once

#include <array>
#include <vector>

#include "legwheel/gaits/command_source.hpp"
#include "legwheel/gaits/gait_plan.hpp"

namespace legwheel::gaits {

/// Closed-loop runner of a planned climb (see the file comment). Allocates only when built.
class ClimbFeedback {
 public:
  /// Needs a climb plan (MakeGaitPlan of a kClimb gait) and the robot it was planned for.
  ClimbFeedback(const RobotDescription& robot, GaitPlan plan);

  /// Writes the motor targets for sim time t_s from the newest sensor sample. Needs t_s to
  /// grow from call to call. Does not allocate.
  void Command(double t_s, const SensorSample& latest, std::array<double, kNumMotors>* motor);

  /// Plan time reached at sim time t_s (s; the last value for t_s after the newest call).
  double PlanTimeAt(double t_s) const;
  const GaitPlan& plan() const { return plan_; }
  /// Estimated body COM (x, z) in the plan's world, m, and pitch, rad (for tests).
  Vec2 BodyEstimate() const { return body_W_; }
  double PitchEstimate() const { return pitch_; }
  /// True when the torque-based detector has `leg` in contact (for tests).
  bool InContact(int leg) const { return legs_[leg].contact; }

 private:
  struct LegState {
    bool anchored = false;              // stance with its anchor set
    bool contact = false;               // torque-based contact
    bool was_stance = false;            // planned stance at the previous tick
    Vec2 anchor_W = Vec2::Zero();       // stance: toe centre G, or the rim point on the nosing
    Vec2 lift_W = Vec2::Zero();         // where the last swing started (toe centre G)
    double t_lo_plan = 0.0;             // plan time of that lift-off
    Vec2 lift_offset_W = Vec2::Zero();  // lift_W minus the planned toe at the lift-off
    Vec2 td_W = Vec2::Zero();  // planned touch-down point (toe centre, or rim on the nosing)
    double wait_s = 0.0;       // time in planned stance without a touch-down
    int mode = 2;              // 0 swing, 1 waiting for the touch-down, 2 anchored stance
    double blend_s = 0.0;      // time since the mode changed
    LegAngles from = {};       // anchored stance: the step at its start (decays), rad
    LegAngles last = {};       // last target (before the blend)
    LegAngles cmd = {};        // last command (after the blend)
  };
  struct PlanPoint {
    Vec2 hip_W;
    double pitch = 0.0;
    const LegSample* s = nullptr;
  };
  PlanPoint PlanAt(int leg, double tau) const;
  Vec2 MeasuredPoint(int leg, const LegAngles& a, const LegSample& s) const;
  double VerticalForce(int leg, const LegAngles& a, const LegSample& s,
                       const SensorSample& z) const;
  LegAngles StanceAngles(int leg, const PlanPoint& p, const Vec2& target_W);

  const RobotDescription& robot_;
  GaitPlan plan_;
  double tau_ = 0.0;      // plan time
  double t_last_ = -1.0;  // sim time of the previous call
  Vec2 body_W_ = Vec2::Zero();
  double pitch_ = 0.0;
  std::array<LegState, kNumLegs> legs_{};
  std::array<double, kNumLegs> alpha_{};  // upper-rim stance: the rim point on the nosing, rad
  std::vector<float> tau_log_;            // plan time every 10 ms of sim time (preallocated)
};

/// The command source of a closed-loop climb.
std::unique_ptr<CommandSource> MakeClimbFeedbackSource(const RobotDescription& robot,
                                                       GaitPlan plan);

}  // namespace legwheel::gaits
