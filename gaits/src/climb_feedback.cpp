// Closed-loop climb on proprioception: see climb_feedback.hpp.
#include "climb_feedback.hpp"

#include <algorithm>
#include <cmath>

#include "legwheel/leg_ik.hpp"
#include "legwheel/rim.hpp"
#include "plan_internal.hpp"

namespace legwheel::gaits {
namespace {

// Torque-based contact: on above kContactOnN of vertical force on the leg, off below
// kContactOffN (the body weighs ~190 N over 3-4 legs; a swinging leg's own dynamics stay
// under ~5 N).
constexpr double kContactOnN = 30.0;
constexpr double kContactOffN = 12.0;
// Time warp: the plan runs at full speed while the estimated body lags the planned one by
// less than kLagStartM, slows linearly to kMinRate at kLagFullM.
constexpr double kLagStartM = 0.01;
constexpr double kLagFullM = 0.04;
constexpr double kMinRate = 0.2;
// A leg the plan has in stance without a touch-down: the plan waits after kWaitGraceS, for at
// most kWaitMaxS, while the leg descends at kDescendMps (at most kDescendMaxM).
constexpr double kWaitGraceS = 0.05;
constexpr double kWaitMaxS = 1.5;
constexpr double kDescendMps = 0.04;
constexpr double kDescendMaxM = 0.04;
// Body estimate: prediction with the plan's motion, corrected toward the leg odometry with
// this time constant.
constexpr double kOdometryTauS = 0.02;
// The anchored stance's command is blended in from the touch-down's over this time.
constexpr double kBlendS = 0.15;
constexpr double kLogDtS = 0.01;

double PitchFromQuaternion(const std::array<double, 4>& q) {
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  // Body x axis in {W}; pitch nose-up positive (counter-clockwise in the x-z plane).
  const double ax = 1.0 - 2.0 * (y * y + z * z);
  const double az = 2.0 * (x * z - w * y);
  return std::atan2(az, ax);
}

Vec2 ToeCentre(const RobotDescription& robot, const LegAngles& a) {
  return RotBeta(a.beta_rad) * ComputeLegPoints(robot.linkage, a.theta_rad, 0.0).side[0].G;
}

bool IsUpper(RimSegment s) { return s == RimSegment::kUpperL || s == RimSegment::kUpperR; }

class ClimbFeedbackSource final : public CommandSource {
 public:
  ClimbFeedbackSource(const RobotDescription& robot, GaitPlan plan)
      : robot_(robot), fb_(robot_, std::move(plan)) {
    pose_.legs = fb_.plan().neutral;
    pose_.body_height_m = fb_.plan().body_height_m;
  }
  const std::string& Name() const override { return fb_.plan().gait.name; }
  InitialPose Initial() const override { return pose_; }
  void Command(double t_s, const SensorSample& latest, MotorCommand* out) override {
    fb_.Command(t_s, latest, &out->motor_angle_rad);
  }
  bool Done(double t_s) const override { return fb_.PlanTimeAt(t_s) >= fb_.plan().end_time_s; }
  double CommandedSpeed() const override { return fb_.plan().gait.speed_mps; }
  bool PlannedStance(int leg, double t_s) const override {
    return gaits::PlannedStance(fb_.plan(), leg, fb_.PlanTimeAt(t_s));
  }

 private:
  RobotDescription robot_;
  ClimbFeedback fb_;
  InitialPose pose_;
};

}  // namespace

ClimbFeedback::ClimbFeedback(const RobotDescription& robot, GaitPlan plan)
    : robot_(robot), plan_(std::move(plan)) {
  // The clock can run slower than the plan: room for three times its duration.
  tau_log_.reserve(static_cast<size_t>(3.0 * plan_.end_time_s / kLogDtS) + 16);
}

double ClimbFeedback::PlanTimeAt(double t_s) const {
  if (tau_log_.empty()) return t_s;
  const double x = t_s / kLogDtS;
  const size_t i = static_cast<size_t>(std::max(0.0, x));
  if (i + 1 >= tau_log_.size()) return tau_;
  return tau_log_[i] + (tau_log_[i + 1] - tau_log_[i]) * (x - static_cast<double>(i));
}

ClimbFeedback::PlanPoint ClimbFeedback::PlanAt(int leg, double tau) const {
  const auto& tl = plan_.timeline[leg];
  const double x = std::clamp(tau / plan_.timeline_dt_s, 0.0, static_cast<double>(tl.size() - 1));
  const size_t i = std::min(static_cast<size_t>(x), tl.size() - 1);
  const size_t j = std::min(i + 1, tl.size() - 1);
  const double u = x - static_cast<double>(i);
  const auto& bi = plan_.body_timeline[i];
  const auto& bj = plan_.body_timeline[j];
  PlanPoint p;
  p.pitch = bi[2] + (bj[2] - bi[2]) * u;
  const Vec2 body(bi[0] + (bj[0] - bi[0]) * u, bi[1] + (bj[1] - bi[1]) * u);
  const Vec2 hip(robot_.p_BoH_B[leg].x(), robot_.p_BoH_B[leg].z());
  p.hip_W = body + RotBeta(p.pitch) * hip;
  p.s = &tl[u < 0.5 ? i : j];
  return p;
}

// The leg's stance point at measured angles a, hip frame: the rim point on the nosing for an
// upper-rim stance, else the toe centre.
Vec2 ClimbFeedback::MeasuredPoint(int leg, const LegAngles& a, const LegSample& s) const {
  if (s.stance && IsUpper(s.contact_segment)) {
    const double alpha = legs_[leg].anchored ? alpha_[leg] : s.contact_alpha_rad;
    return ComputeRimPoint(robot_.linkage, s.contact_segment, alpha, a.theta_rad, a.beta_rad).p_H;
  }
  return ToeCentre(robot_, a);
}

// Vertical ground force on the leg from its motor torques: the static balance
// tau_eta + J_eta^T F = 0 at the planned contact point (the toe's lowest point in swing).
double ClimbFeedback::VerticalForce(int leg, const LegAngles& a, const LegSample& s,
                                    const SensorSample& z) const {
  RimSegment seg = RimSegment::kToe;
  double alpha = -(a.beta_rad + pitch_);
  if (s.stance && IsUpper(s.contact_segment)) {
    seg = s.contact_segment;
    alpha = legs_[leg].anchored ? alpha_[leg] : s.contact_alpha_rad;
  }
  const RimPoint p = ComputeRimPoint(robot_.linkage, seg, alpha, a.theta_rad, a.beta_rad);
  const Vec2 tau = MotorToLegTorques(z.motor_torque_nm[2 * leg], z.motor_torque_nm[2 * leg + 1]);
  Vec2 f_H;
  if (!StaticGroundForceH(p.J_eta, tau, &f_H)) return 0.0;
  return (RotBeta(pitch_) * f_H).y();
}

LegAngles ClimbFeedback::StanceAngles(int leg, const PlanPoint& p, const Vec2& target_W) {
  const Vec2 p_H = RotBeta(-p.pitch) * (target_W - p.hip_W);
  LegAngles a = legs_[leg].last;
  if (IsUpper(p.s->contact_segment)) {
    if (TrackRimPoint(robot_, p.s->contact_segment, alpha_[leg], p_H, &a)) return a;
    return p.s->angles;
  }
  const IkResult ik = SolveToeIk(robot_, p_H);
  return ik.ok() ? ik.angles : p.s->angles;
}

void ClimbFeedback::Command(double t_s, const SensorSample& z,
                            std::array<double, kNumMotors>* motor) {
  const double theta0 = robot_.linkage.theta0;
  if (t_last_ < 0.0) {
    tau_ = 0.0;
    const auto& b = plan_.body_timeline[0];
    body_W_ = Vec2(b[0], b[1]);
    pitch_ = b[2];
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const PlanPoint p = PlanAt(leg, 0.0);
      LegState& L = legs_[leg];
      L.anchored = L.contact = L.was_stance = true;
      L.anchor_W = p.hip_W + RotBeta(p.pitch) * p.s->p_HoC_H;
      L.last = L.from = L.cmd = p.s->angles;
      L.blend_s = kBlendS;
    }
    t_last_ = t_s;
  }
  const double dt = std::max(0.0, t_s - t_last_);
  t_last_ = t_s;
  pitch_ = PitchFromQuaternion(z.q_WB);
  std::array<LegAngles, kNumLegs> meas;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    meas[leg] = ToLegAngles({z.motor_angle_rad[2 * leg], z.motor_angle_rad[2 * leg + 1]}, theta0);
  }
  // Contacts and the body from the anchored stance legs in contact.
  Vec2 sum = Vec2::Zero();
  int n = 0;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    LegState& L = legs_[leg];
    const PlanPoint p = PlanAt(leg, tau_);
    const double fz = VerticalForce(leg, meas[leg], *p.s, z);
    L.contact = L.contact ? fz > kContactOffN : fz > kContactOnN;
    if (!L.anchored || !L.contact || !p.s->stance) continue;
    const Vec2 hip(robot_.p_BoH_B[leg].x(), robot_.p_BoH_B[leg].z());
    sum += L.anchor_W - RotBeta(pitch_) * (hip + MeasuredPoint(leg, meas[leg], *p.s));
    ++n;
  }
  const auto body_at = [&](double tau) {
    const double x = std::clamp(tau / plan_.timeline_dt_s, 0.0,
                                static_cast<double>(plan_.body_timeline.size() - 1));
    const auto& b = plan_.body_timeline[static_cast<size_t>(x)];
    return Vec2(b[0], b[1]);
  };
  // Plan clock: slower while the body lags, stopped while a leg waits for its touch-down.
  const double lag = body_at(tau_).x() - body_W_.x();
  double rate = std::clamp(1.0 - (lag - kLagStartM) / (kLagFullM - kLagStartM), kMinRate, 1.0);
  for (const LegState& L : legs_) {
    if (L.was_stance && !L.anchored && L.wait_s > kWaitGraceS && L.wait_s < kWaitMaxS) rate = 0.0;
  }
  const double tau_prev = tau_;
  tau_ += rate * dt;
  const Vec2 predicted = body_W_ + body_at(tau_) - body_at(tau_prev);
  body_W_ =
      n > 0 ? predicted + std::min(1.0, dt / kOdometryTauS) * (sum / n - predicted) : predicted;
  const size_t log_i = static_cast<size_t>(t_s / kLogDtS);
  while (tau_log_.size() <= log_i && tau_log_.size() < tau_log_.capacity()) {
    tau_log_.push_back(static_cast<float>(tau_));
  }

  const double t_swing = (1.0 - plan_.gait.duty_factor) * plan_.gait.period_s;
  const double d_lo = ToeCentre(robot_, {robot_.theta_min + 2.0 * M_PI / 180.0, 0.0}).norm();
  for (int leg = 0; leg < kNumLegs; ++leg) {
    LegState& L = legs_[leg];
    const PlanPoint p = PlanAt(leg, tau_);
    const Vec2 hip_B(robot_.p_BoH_B[leg].x(), robot_.p_BoH_B[leg].z());
    const Vec2 hip_est = body_W_ + RotBeta(pitch_) * hip_B;
    const Vec2 plan_W = p.hip_W + RotBeta(p.pitch) * p.s->p_HoC_H;
    int mode;  // 0 swing, 1 waiting for touch-down, 2 anchored stance
    if (p.s->stance && !L.was_stance) {
      L.anchored = false;
      L.wait_s = 0.0;
      L.td_W = plan_W;
    } else if (!p.s->stance && L.was_stance) {
      L.anchored = false;
      L.lift_W = p.hip_W + RotBeta(p.pitch) * ToeCentre(robot_, L.last);
      L.lift_offset_W = L.lift_W - plan_W;
      L.t_lo_plan = tau_;
    }
    L.was_stance = p.s->stance;
    LegAngles a;
    if (!p.s->stance) {
      mode = 0;
      const double u = SmoothStep((tau_ - L.t_lo_plan) / (0.3 * t_swing));
      const Vec2 target_W = plan_W + (1.0 - u) * L.lift_offset_W;
      const Vec2 hip = p.hip_W + u * (hip_est - p.hip_W);
      const double pitch = p.pitch + u * (pitch_ - p.pitch);
      Vec2 p_H = RotBeta(-pitch) * (target_W - hip);
      if (p_H.norm() < d_lo + 0.005) p_H *= (d_lo + 0.005) / p_H.norm();
      const IkResult ik = SolveToeIk(robot_, p_H);
      a = ik.ok() ? ik.angles : L.last;
    } else if (!L.anchored) {
      mode = 1;
      L.wait_s += dt;
      const Vec2 target_W = L.td_W - Vec2(0.0, std::min(kDescendMaxM, kDescendMps * L.wait_s));
      const Vec2 p_H = RotBeta(-pitch_) * (target_W - hip_est);
      const bool upper = IsUpper(p.s->contact_segment);
      if (upper) alpha_[leg] = p.s->contact_alpha_rad;
      a = L.last;
      if (upper) {
        if (!TrackRimPoint(robot_, p.s->contact_segment, alpha_[leg], p_H, &a)) a = L.last;
      } else {
        const IkResult ik = SolveToeIk(robot_, p_H);
        if (ik.ok()) a = ik.angles;
      }
      if (L.contact || L.wait_s >= kWaitMaxS) {
        // Touch-down: anchor where the leg really is (upper rim: the rim point nearest to the
        // nosing it was sent to).
        L.anchored = true;
        if (upper) {
          const RimGeometry geom = ComputeRimGeometry(robot_.linkage, meas[leg].theta_rad);
          const RimProjection pr =
              ProjectOntoSegment(geom, p.s->contact_segment, meas[leg].beta_rad,
                                 RotBeta(-pitch_) * (L.td_W - hip_est));
          alpha_[leg] = pr.alpha_rad;
        }
        L.anchor_W = hip_est + RotBeta(pitch_) * MeasuredPoint(leg, meas[leg], *p.s);
      }
    } else {
      mode = 2;
      a = StanceAngles(leg, p, L.anchor_W);
    }
    if (mode == 2 && L.mode != 2) {
      // The anchored stance starts from the touch-down command: the step between them decays.
      L.from = {L.cmd.theta_rad - a.theta_rad, L.cmd.beta_rad - a.beta_rad};
      L.blend_s = 0.0;
    }
    L.mode = mode;
    L.blend_s += dt;
    LegAngles cmd = a;
    if (L.blend_s < kBlendS) {
      const double w = 1.0 - SmoothStep(L.blend_s / kBlendS);
      cmd = {a.theta_rad + w * L.from.theta_rad, a.beta_rad + w * L.from.beta_rad};
    }
    L.last = a;
    L.cmd = cmd;
    const MotorAngles m = ToMotorAngles(cmd, theta0);
    (*motor)[2 * leg] = m.phi_R_rad;
    (*motor)[2 * leg + 1] = m.phi_L_rad;
  }
}

std::unique_ptr<CommandSource> MakeClimbFeedbackSource(const RobotDescription& robot,
                                                       GaitPlan plan) {
  return std::make_unique<ClimbFeedbackSource>(robot, std::move(plan));
}

}  // namespace legwheel::gaits
