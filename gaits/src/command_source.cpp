#include "legwheel/gaits/command_source.hpp"

#include <cmath>

#include "climb_feedback.hpp"
#include "legwheel/config_reader.hpp"
#include "legwheel/gaits/attitude_feedback.hpp"
#include "legwheel/gaits/gait_plan.hpp"
#include "legwheel/gaits/load_feedback.hpp"
#include "legwheel/gaits/transform_plan.hpp"
#include "legwheel/gaits/wheel_lift_plan.hpp"

namespace legwheel::gaits {
namespace {

/// Holds every leg at one (theta, beta): the standing robot.
class FixedPoseSource final : public CommandSource {
 public:
  FixedPoseSource(std::string name, const RobotDescription& robot, const InitialPose& pose)
      : name_(std::move(name)), pose_(pose) {
    for (int i = 0; i < kNumLegs; ++i) {
      const MotorAngles m = ToMotorAngles(pose.legs[i], robot.linkage.theta0);
      target_[2 * i] = m.phi_R_rad;
      target_[2 * i + 1] = m.phi_L_rad;
    }
  }
  const std::string& Name() const override { return name_; }
  InitialPose Initial() const override { return pose_; }
  void Command(double, const SensorSample&, MotorCommand* out) override {
    out->motor_angle_rad = target_;
  }

 private:
  std::string name_;
  InitialPose pose_;
  std::array<double, kNumMotors> target_{};
};

/// Runs a planned gait: table look-up of the plan at every tick (no allocation).
class GaitSource final : public CommandSource {
 public:
  GaitSource(const RobotDescription& robot, GaitPlan plan)
      : plan_(std::move(plan)),
        feedback_(robot, plan_.gait),
        load_(robot, plan_.gait),
        theta0_rad_(robot.linkage.theta0) {
    pose_.legs = plan_.neutral;
    pose_.body_height_m = plan_.body_height_m;
  }
  const std::string& Name() const override { return plan_.gait.name; }
  InitialPose Initial() const override { return pose_; }
  void Command(double t_s, const SensorSample& latest, MotorCommand* out) override {
    if (plan_.gait.kind != GaitKind::kLegged) {
      PlannedMotorAngles(plan_, t_s, &out->motor_angle_rad);
      return;
    }
    feedback_.Update(t_s, latest);
    for (int i = 0; i < kNumLegs; ++i) {
      target_[i] = feedback_.Adjust(i, PlannedLegAngles(plan_, i, t_s));
    }
    load_.Update(t_s, latest, target_);
    for (int i = 0; i < kNumLegs; ++i) {
      const MotorAngles m = ToMotorAngles(load_.Adjust(i, target_[i]), theta0_rad_);
      out->motor_angle_rad[2 * i] = m.phi_R_rad;
      out->motor_angle_rad[2 * i + 1] = m.phi_L_rad;
    }
  }
  bool Done(double t_s) const override {
    const Gait& g = plan_.gait;
    if (g.kind == GaitKind::kClimb) return t_s >= plan_.end_time_s;
    return g.stop_time_s > 0.0 && t_s >= g.stop_time_s + g.ramp_s;
  }
  double CommandedSpeed() const override { return plan_.gait.speed_mps; }
  bool PlannedStance(int leg, double t_s) const override {
    return gaits::PlannedStance(plan_, leg, t_s);
  }
  bool PlannedLoading(int leg, double t_s) const override {
    return gaits::PlannedLoading(plan_, leg, t_s);
  }

 private:
  GaitPlan plan_;
  AttitudeFeedbackLoop feedback_;
  LoadFeedbackLoop load_;
  std::array<LegAngles, kNumLegs> target_{};  // after the attitude feedback, before the load's
  double theta0_rad_;
  InitialPose pose_;
};

/// The transform scenario: table look-up of its plan at every tick (no allocation).
class TransformSource final : public CommandSource {
 public:
  explicit TransformSource(TransformPlan plan) : plan_(std::move(plan)) {
    for (int i = 0; i < kNumLegs; ++i) pose_.legs[i] = TransformLegAngles(plan_, i, 0.0);
    pose_.body_height_m = plan_.body_height_m;
  }
  const std::string& Name() const override { return plan_.gait.name; }
  InitialPose Initial() const override { return pose_; }
  void Command(double t_s, const SensorSample&, MotorCommand* out) override {
    for (int i = 0; i < kNumLegs; ++i) {
      const MotorAngles m = ToMotorAngles(TransformLegAngles(plan_, i, t_s), plan_.theta0_rad);
      out->motor_angle_rad[2 * i] = m.phi_R_rad;
      out->motor_angle_rad[2 * i + 1] = m.phi_L_rad;
    }
  }
  bool Done(double t_s) const override { return t_s >= plan_.end_time_s; }
  double CommandedSpeed() const override { return plan_.mean_speed_mps; }
  bool PlannedStance(int leg, double t_s) const override {
    if (t_s < plan_.t_legged_s || t_s >= plan_.close.t_begin_s) return true;
    return gaits::PlannedStance(plan_.legged, leg, t_s - plan_.t_legged_s);
  }
  bool PlannedLoading(int leg, double t_s) const override {
    if (t_s < plan_.t_legged_s || t_s >= plan_.close.t_begin_s) return false;
    return gaits::PlannedLoading(plan_.legged, leg, t_s - plan_.t_legged_s);
  }
  std::vector<PhaseWindow> Windows() const override { return plan_.windows; }

 private:
  TransformPlan plan_;
  InitialPose pose_;
};

/// The wheel-lift scenario: closed-form profiles of its plan at every tick (no allocation).
class WheelLiftSource final : public CommandSource {
 public:
  explicit WheelLiftSource(WheelLiftPlan plan) : plan_(std::move(plan)) {
    for (int i = 0; i < kNumLegs; ++i) pose_.legs[i] = WheelLiftLegAngles(plan_, i, 0.0);
    pose_.body_height_m = plan_.body_height_m;
  }
  const std::string& Name() const override { return plan_.gait.name; }
  InitialPose Initial() const override { return pose_; }
  void Command(double t_s, const SensorSample&, MotorCommand* out) override {
    for (int i = 0; i < kNumLegs; ++i) {
      const MotorAngles m = ToMotorAngles(WheelLiftLegAngles(plan_, i, t_s), plan_.theta0_rad);
      out->motor_angle_rad[2 * i] = m.phi_R_rad;
      out->motor_angle_rad[2 * i + 1] = m.phi_L_rad;
    }
  }
  bool Done(double t_s) const override { return t_s >= plan_.end_time_s; }
  double CommandedSpeed() const override { return 0.0; }  // stops on purpose: no speed check
  bool PlannedStance(int leg, double t_s) const override {
    return WheelLiftPlannedStance(plan_, leg, t_s);
  }
  std::vector<PhaseWindow> Windows() const override { return plan_.windows; }

 private:
  WheelLiftPlan plan_;
  InitialPose pose_;
};

}  // namespace

std::vector<const char*> ScenarioNames() {
  return {"stand", "walk",  "hybrid",          "trot",      "climb_toe",
          "climb", "wheel", "wheel_obstacles", "transform", "wheel_lift"};
}

std::unique_ptr<CommandSource> CreateCommandSource(const std::string& scenario,
                                                   const RobotDescription& robot,
                                                   const GaitOptions& options) {
  if (scenario == "stand") {
    // Toe stance at theta = 100 deg: hip height = |OG| + r.
    InitialPose pose;
    const double theta = 100.0 * M_PI / 180.0;
    for (auto& leg : pose.legs) leg = {theta, 0.0};
    const LegPoints lp = ComputeLegPoints(robot.linkage, theta, 0.0);
    pose.body_height_m = lp.side[0].G.norm() + robot.linkage.r - robot.p_BoH_B[0].z();
    return std::make_unique<FixedPoseSource>("stand", robot, pose);
  }
  for (const char* n : ScenarioNames()) {
    if (scenario != n) continue;
    const Gait gait = LoadGait(GaitFilePath(scenario, options.gait_dir), options);
    if (gait.kind == GaitKind::kTransform) {
      // The legged part takes the height options; the speed option is the wheel speed.
      GaitOptions legged_options = options;
      legged_options.speed_mps = GaitOptions::kKeep;
      const Gait legged =
          LoadGait(GaitFilePath(gait.transform.legged_gait, options.gait_dir), legged_options);
      return std::make_unique<TransformSource>(MakeTransformPlan(robot, gait, legged));
    }
    if (gait.kind == GaitKind::kWheelLift)
      return std::make_unique<WheelLiftSource>(MakeWheelLiftPlan(robot, gait));
    if (gait.kind == GaitKind::kClimb && gait.climb.closed_loop)
      return MakeClimbFeedbackSource(robot, MakeGaitPlan(robot, gait));
    return std::make_unique<GaitSource>(robot, MakeGaitPlan(robot, gait));
  }
  std::string names;
  for (const char* n : ScenarioNames()) names += std::string(names.empty() ? "" : ", ") + n;
  throw ConfigError("scenario '" + scenario + "' is not implemented; known: " + names);
}

}  // namespace legwheel::gaits
