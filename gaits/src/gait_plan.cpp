#include "legwheel/gaits/gait_plan.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "legwheel/config_reader.hpp"
#include "legwheel/rim.hpp"
#include "plan_internal.hpp"

namespace legwheel::gaits {
namespace {

constexpr double kThetaMargin = 2.0 * M_PI / 180.0;  // keep away from the mechanism limits

double Lerp(double a, double b, double u) { return a + (b - a) * u; }

// Solves the 2x2 system J d = F (Cramer); a singular J gives a non-finite d.
Vec2 Solve2(const Mat2& J, const Vec2& F) {
  const double det = J(0, 0) * J(1, 1) - J(0, 1) * J(1, 0);
  return Vec2(J(1, 1) * F(0) - J(0, 1) * F(1), -J(1, 0) * F(0) + J(0, 0) * F(1)) / det;
}

// Lift profile of the swing, s in [0, 1]: up over the first 30 %, held, down over the last
// 30 % (C1, zero vertical speed at lift-off and touch-down).
double SwingLift(double s) {
  auto smooth = [](double u) {
    u = std::clamp(u, 0.0, 1.0);
    return u * u * (3.0 - 2.0 * u);
  };
  return s < 0.5 ? smooth(s / 0.3) : smooth((1.0 - s) / 0.3);
}

// Mid-stance pose: toe under the hip (plus foot_x) or a lower rim touching with the leg tilted.
LegAngles MidStancePose(const RobotDescription& robot, const Gait& g, double rho) {
  const double z_c = -(g.stand_height_m - rho);
  if (g.stance_segment == RimSegment::kToe) {
    const IkResult ik = SolveToeIk(robot, Vec2(g.foot_x_m, z_c));
    if (!ik.ok()) {
      PlanFail(g, "stand_height_m", std::string("toe stance out of reach: ") + ToString(ik.status));
    }
    return ik.angles;
  }
  const RimGeometry geom = ComputeRimGeometry(robot.linkage, g.stance_theta_rad);
  const Vec2 c = geom[g.stance_segment].center;
  const double cos_tilt = (g.stand_height_m - rho) / c.norm();
  if (cos_tilt >= 1.0 || cos_tilt <= 0.0) {
    std::ostringstream os;
    os << "a lower-rim stance at theta " << g.stance_theta_rad * 180.0 / M_PI
       << " deg can hold the hip between " << rho << " and " << rho + c.norm()
       << " m above the ground";
    PlanFail(g, "stand_height_m", os.str());
  }
  // Rear-facing lower L rim needs the leg tilted back (beta < 0), lower R forward.
  const double tilt = std::acos(cos_tilt);
  const double psi_c = AngleFromDown(c);
  const double beta = (g.stance_segment == RimSegment::kLowerL ? -tilt : tilt) - psi_c;
  return {g.stance_theta_rad, beta};
}

void CheckTheta(const RobotDescription& robot, const Gait& g, const LegAngles& a,
                const char* where) {
  if (!(a.theta_rad >= robot.theta_min + 0.5 * kThetaMargin &&
        a.theta_rad <= robot.theta_max - kThetaMargin)) {
    std::ostringstream os;
    os << where << " needs theta = " << a.theta_rad * 180.0 / M_PI
       << " deg, outside the usable range of the linkage";
    PlanFail(g, "stand_height_m / speed_mps / swing_height_m", os.str());
  }
}

// Rolling stance: solves C(theta, beta) = (X_mid - rho (phi - phi_mid) - v tau, z_c) by Newton
// from `seed`.
LegAngles SolveStance(const RobotDescription& robot, const Gait& g, double rho, double z_c,
                      double x_mid, double phi_mid, double tau, LegAngles seed) {
  LegAngles a = seed;
  for (int it = 0; it < 40; ++it) {
    const SegmentPose s = ComputeSegmentPose(robot, g.stance_segment, a);
    const Vec2 F(s.p_HoC_H.x() + rho * (s.phi_rad - phi_mid) - x_mid + g.speed_mps * tau,
                 s.p_HoC_H.y() - z_c);
    if (F.norm() < 1e-11) return a;
    Mat2 J = s.dC_deta;
    J(0, 0) += rho * s.dphi_deta(0);
    J(0, 1) += rho * s.dphi_deta(1);
    const Vec2 d = Solve2(J, F);
    a.theta_rad -= d(0);
    a.beta_rad -= d(1);
    if (!std::isfinite(a.theta_rad) || a.theta_rad < robot.theta_min - 0.2 ||
        a.theta_rad > robot.theta_max + 0.2) {
      break;
    }
  }
  PlanFail(g, "speed_mps / stand_height_m", "the rolling stance has no solution (out of reach)");
}

// Centre of the segment at `target` (swing), by the model's toe IK or Newton on the rim centre.
LegAngles SolveCentre(const RobotDescription& robot, const Gait& g, const Vec2& target,
                      LegAngles seed) {
  if (g.stance_segment == RimSegment::kToe) {
    const IkResult ik = SolveToeIk(robot, target);
    if (!ik.ok()) PlanFail(g, "swing_height_m / speed_mps", std::string("swing: ") + ToString(ik.status));
    return ik.angles;
  }
  LegAngles a = seed;
  for (int it = 0; it < 40; ++it) {
    const SegmentPose s = ComputeSegmentPose(robot, g.stance_segment, a);
    const Vec2 F = s.p_HoC_H - target;
    if (F.norm() < 1e-11) return a;
    const Vec2 d = Solve2(s.dC_deta, F);
    a.theta_rad -= d(0);
    a.beta_rad -= d(1);
  }
  PlanFail(g, "swing_height_m / speed_mps", "swing: the rim centre cannot reach its path");
}

void PlanLegged(const RobotDescription& robot, GaitPlan* plan) {
  const Gait& g = plan->gait;
  const double rho = plan->rho_m;
  const double z_c = -(g.stand_height_m - rho);
  const LegAngles mid = MidStancePose(robot, g, rho);
  plan->neutral.fill(mid);
  plan->body_height_m = g.stand_height_m - robot.p_BoH_B[0].z();
  const SegmentPose mid_pose = ComputeSegmentPose(robot, g.stance_segment, mid);
  const double x_mid = mid_pose.p_HoC_H.x(), phi_mid = mid_pose.phi_rad;

  const int n = std::clamp(static_cast<int>(std::lround(g.period_s / 1e-3)), 400, 8000);
  plan->cycle.assign(n, LegSample{});
  const double t_stance = g.duty_factor * g.period_s;
  auto tau_of = [&](int k) { return (static_cast<double>(k) / n) * g.period_s - 0.5 * t_stance; };
  int k_mid = 0;
  int num_stance = 0;
  for (int k = 0; k < n; ++k) {
    if (static_cast<double>(k) / n < g.duty_factor) num_stance = k + 1;
  }
  // Stance: march from the middle outward so every Newton solve starts next to its root.
  k_mid = std::clamp(static_cast<int>(std::lround(0.5 * g.duty_factor * n)), 0, num_stance - 1);
  auto fill_stance = [&](int k, const LegAngles& a) {
    LegSample& s = plan->cycle[k];
    s.angles = a;
    s.stance = true;
    const SegmentPose p = ComputeSegmentPose(robot, g.stance_segment, a);
    s.contact_alpha_rad = -p.phi_rad;
    s.p_HoC_H = p.p_HoC_H;
    CheckTheta(robot, g, a, "stance");
  };
  LegAngles a = SolveStance(robot, g, rho, z_c, x_mid, phi_mid, tau_of(k_mid), mid);
  fill_stance(k_mid, a);
  for (int k = k_mid + 1; k < num_stance; ++k) {
    a = SolveStance(robot, g, rho, z_c, x_mid, phi_mid, tau_of(k), a);
    fill_stance(k, a);
  }
  const LegAngles lift_off =
      SolveStance(robot, g, rho, z_c, x_mid, phi_mid, 0.5 * t_stance, a);
  a = plan->cycle[k_mid].angles;
  for (int k = k_mid - 1; k >= 0; --k) {
    a = SolveStance(robot, g, rho, z_c, x_mid, phi_mid, tau_of(k), a);
    fill_stance(k, a);
  }
  const LegAngles touch_down =
      SolveStance(robot, g, rho, z_c, x_mid, phi_mid, -0.5 * t_stance, a);

  // Swing: cycloid of the segment centre from lift-off to touch-down, hip frame.
  const Vec2 c_lo = ComputeSegmentPose(robot, g.stance_segment, lift_off).p_HoC_H;
  const Vec2 c_td = ComputeSegmentPose(robot, g.stance_segment, touch_down).p_HoC_H;
  const double t_swing = g.period_s - t_stance;
  a = lift_off;
  for (int k = num_stance; k < n; ++k) {
    const double t = static_cast<double>(k) / n * g.period_s - t_stance;
    const double s = std::clamp(t / t_swing, 0.0, 1.0);
    const double u = s - std::sin(2.0 * M_PI * s) / (2.0 * M_PI);
    const Vec2 target(Lerp(c_lo.x(), c_td.x(), u), z_c + g.swing_height_m * SwingLift(s));
    a = SolveCentre(robot, g, target, a);
    CheckTheta(robot, g, a, "swing");
    LegSample& out = plan->cycle[k];
    out.angles = a;
    out.stance = false;
    out.p_HoC_H = target;
  }
}

void PlanWheel(const RobotDescription& robot, GaitPlan* plan) {
  const LegAngles pose{plan->gait.wheel_theta_rad, 0.0};
  plan->neutral.fill(pose);
  plan->rho_m = robot.linkage.R + robot.linkage.r;
  plan->body_height_m = -LowestLegPointZ(robot, pose) - robot.p_BoH_B[0].z();
}

LegAngles Interp(const LegSample& a, const LegSample& b, double u) {
  return {Lerp(a.angles.theta_rad, b.angles.theta_rad, u),
          Lerp(a.angles.beta_rad, b.angles.beta_rad, u)};
}

}  // namespace

[[noreturn]] void PlanFail(const Gait& g, const std::string& field, const std::string& what) {
  throw ConfigError(g.source + ": gait '" + g.name + "': " + field + ": " + what);
}

SegmentPose ComputeSegmentPose(const RobotDescription& robot, RimSegment segment,
                               const LegAngles& angles) {
  const RimGeometry geom = ComputeRimGeometry(robot.linkage, angles.theta_rad);
  const SegmentFrame& f = geom[segment];
  const Mat2 rot = RotBeta(angles.beta_rad);
  SegmentPose s;
  s.p_HoC_H = rot * f.center;
  s.dC_deta.col(0) = rot * f.dcenter_dtheta;
  s.dC_deta.col(1) = Vec2(-s.p_HoC_H.y(), s.p_HoC_H.x());
  s.phi_rad = angles.beta_rad + f.ref_angle;
  s.dphi_deta = Vec2(f.dref_dtheta, 1.0);
  s.alpha_min = f.alpha_min;
  s.alpha_max = f.alpha_max;
  return s;
}

double LowestLegPointZ(const RobotDescription& robot, const LegAngles& angles) {
  const RimGeometry geom = ComputeRimGeometry(robot.linkage, angles.theta_rad);
  double z_min = std::numeric_limits<double>::infinity();
  constexpr double kStep = 1.0 * M_PI / 180.0;
  for (int s = 0; s < kNumSegments; ++s) {
    const SegmentFrame& f = geom.seg[s];
    const int steps = std::max(1, static_cast<int>(std::ceil((f.alpha_max - f.alpha_min) / kStep)));
    for (int k = 0; k <= steps; ++k) {
      const double alpha = f.alpha_min + (f.alpha_max - f.alpha_min) * k / steps;
      z_min = std::min(z_min,
                       EvaluateRimPoint(geom, static_cast<RimSegment>(s), alpha, angles.beta_rad).p_H.y());
    }
  }
  return z_min;
}

GaitPlan MakeGaitPlan(const RobotDescription& robot, const Gait& gait) {
  ValidateGait(gait);
  GaitPlan plan;
  plan.gait = gait;
  plan.theta0_rad = robot.linkage.theta0;
  plan.rho_m = gait.stance_segment == RimSegment::kToe ? robot.linkage.r
                                                       : robot.linkage.R + robot.linkage.r;
  switch (gait.kind) {
    case GaitKind::kLegged: PlanLegged(robot, &plan); break;
    case GaitKind::kWheel: PlanWheel(robot, &plan); break;
    case GaitKind::kClimb: PlanClimb(robot, &plan); break;
  }
  return plan;
}

double PlannedDistance(const GaitPlan& plan, double t_s) {
  if (plan.gait.kind == GaitKind::kClimb) {
    if (plan.body_timeline.empty()) return 0.0;
    const double idx = std::clamp(t_s / plan.timeline_dt_s, 0.0,
                                  static_cast<double>(plan.body_timeline.size() - 1));
    return plan.body_timeline[static_cast<size_t>(idx)][0] - plan.body_timeline[0][0];
  }
  return plan.gait.speed_mps * GaitWeightIntegral(plan.gait, t_s);
}

LegAngles PlannedLegAngles(const GaitPlan& plan, int leg, double t_s) {
  const Gait& g = plan.gait;
  const LegAngles& n = plan.neutral[leg];
  switch (g.kind) {
    case GaitKind::kWheel:
      return {n.theta_rad, n.beta_rad - PlannedDistance(plan, t_s) / plan.rho_m};
    case GaitKind::kClimb: {
      const auto& tl = plan.timeline[leg];
      const double x = std::clamp(t_s / plan.timeline_dt_s, 0.0, static_cast<double>(tl.size() - 1));
      const size_t i = std::min(static_cast<size_t>(x), tl.size() - 1);
      const size_t j = std::min(i + 1, tl.size() - 1);
      return Interp(tl[i], tl[j], x - static_cast<double>(i));
    }
    case GaitKind::kLegged: break;
  }
  const double w = GaitWeight(g, t_s);
  if (w <= 0.0) return n;
  const size_t size = plan.cycle.size();
  const double x = LegPhase(g, leg, t_s) * static_cast<double>(size);
  const size_t i = std::min(static_cast<size_t>(x), size - 1);
  const LegAngles c = Interp(plan.cycle[i], plan.cycle[(i + 1) % size], x - static_cast<double>(i));
  return {Lerp(n.theta_rad, c.theta_rad, w), Lerp(n.beta_rad, c.beta_rad, w)};
}

bool PlannedStance(const GaitPlan& plan, int leg, double t_s) {
  const Gait& g = plan.gait;
  switch (g.kind) {
    case GaitKind::kWheel: return true;
    case GaitKind::kClimb: {
      const auto& tl = plan.timeline[leg];
      const size_t i = std::min(static_cast<size_t>(std::max(0.0, t_s / plan.timeline_dt_s)),
                                tl.size() - 1);
      return tl[i].stance;
    }
    case GaitKind::kLegged: break;
  }
  if (GaitWeight(g, t_s) <= 0.0) return true;  // standing
  return ScheduledStance(g, leg, t_s);
}

void PlannedMotorAngles(const GaitPlan& plan, double t_s,
                        std::array<double, kNumMotors>* motor_angle_rad) {
  for (int i = 0; i < kNumLegs; ++i) {
    const MotorAngles m = ToMotorAngles(PlannedLegAngles(plan, i, t_s), plan.theta0_rad);
    (*motor_angle_rad)[2 * i] = m.phi_R_rad;
    (*motor_angle_rad)[2 * i + 1] = m.phi_L_rad;
  }
}

}  // namespace legwheel::gaits
