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

// Toe swing point (stance-segment centre, hip frame) at swing fraction s in [0, 1] from the
// lift-off centre c_lo to the touch-down centre c_td (see ToeSwingProfile).
Vec2 ToeSwingPoint(const Gait& g, const Vec2& c_lo, const Vec2& c_td, double t_swing, double s) {
  const ToeSwingProfile& sw = g.swing;
  auto smooth = [](double u) {
    u = std::clamp(u, 0.0, 1.0);
    return u * u * (3.0 - 2.0 * u);
  };
  auto cycloid = [](double u) {
    u = std::clamp(u, 0.0, 1.0);
    return u - std::sin(2.0 * M_PI * u) / (2.0 * M_PI);
  };
  // Fore-aft: a cycloid (zero velocity and acceleration at its ends) between the hold phases;
  // with match_ground_speed the toe also keeps the stance's backward motion in the hip frame
  // (at the body speed: world-stationary), so it leaves and meets the ground vertically.
  const double v = sw.match_ground_speed ? g.speed_mps * t_swing : 0.0;  // hip-frame, per unit s
  const double a = sw.lift_hold_fraction, b = sw.land_hold_fraction;
  const double x = c_lo.x() - v * s + (c_td.x() - c_lo.x() + v) * cycloid((s - a) / (1.0 - a - b));
  // Height above the stance level.
  const double h = g.swing_height_m;
  double z;
  if (s < 1.0 - sw.land_fraction) {
    z = h * smooth(s / sw.lift_fraction);
  } else if (sw.approach_fraction <= 0.0) {
    z = h * smooth((1.0 - s) / sw.land_fraction);
  } else {
    const double ha = sw.approach_height_m, fa = sw.approach_fraction;
    const double s1 = 1.0 - fa;
    if (s >= s1) {
      z = ha * (1.0 - s) / fa;  // constant slow descent onto the ground
    } else {
      // Cubic Hermite from the apex (zero slope) to (s1, ha) with the approach's slope.
      const double s0 = 1.0 - sw.land_fraction, len = s1 - s0;
      const double w = (s - s0) / len;
      const double w2 = w * w, w3 = w2 * w;
      z = (2 * w3 - 3 * w2 + 1) * h + (-2 * w3 + 3 * w2) * ha + (w3 - w2) * len * (-ha / fa);
    }
  }
  // Base level: from the lift-off height to the (possibly raised, soft-loading) touch-down one.
  return Vec2(x, Lerp(c_lo.y(), c_td.y(), smooth(s)) + z);
}

// Mid-stance pose: toe under the hip (plus foot_x) or a lower rim touching with the leg tilted.
LegAngles MidStancePose(const RobotDescription& robot, const Gait& g, RimSegment seg, double rho) {
  const double z_c = -(g.stand_height_m - rho);
  if (seg == RimSegment::kToe) {
    const IkResult ik = SolveToeIk(robot, Vec2(g.foot_x_m, z_c));
    if (!ik.ok()) {
      PlanFail(g, "stand_height_m", std::string("toe stance out of reach: ") + ToString(ik.status));
    }
    return ik.angles;
  }
  const RimGeometry geom = ComputeRimGeometry(robot.linkage, g.stance_theta_rad);
  const Vec2 c = geom[seg].center;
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
  const double beta = (seg == RimSegment::kLowerL ? -tilt : tilt) - psi_c;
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
LegAngles SolveStance(const RobotDescription& robot, const Gait& g, RimSegment seg, double rho,
                      double z_c, double x_mid, double phi_mid, double tau, LegAngles seed) {
  LegAngles a = seed;
  for (int it = 0; it < 40; ++it) {
    const SegmentPose s = ComputeSegmentPose(robot, seg, a);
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
LegAngles SolveCentre(const RobotDescription& robot, const Gait& g, RimSegment seg,
                      const Vec2& target, LegAngles seed) {
  if (seg == RimSegment::kToe) {
    const IkResult ik = SolveToeIk(robot, target);
    if (!ik.ok())
      PlanFail(g, "swing_height_m / speed_mps", std::string("swing: ") + ToString(ik.status));
    return ik.angles;
  }
  LegAngles a = seed;
  for (int it = 0; it < 40; ++it) {
    const SegmentPose s = ComputeSegmentPose(robot, seg, a);
    const Vec2 F = s.p_HoC_H - target;
    if (F.norm() < 1e-11) return a;
    const Vec2 d = Solve2(s.dC_deta, F);
    a.theta_rad -= d(0);
    a.beta_rad -= d(1);
  }
  PlanFail(g, "swing_height_m / speed_mps", "swing: the rim centre cannot reach its path");
}

void PlanLegCycle(const RobotDescription& robot, GaitPlan* plan, int leg, int n);

void PlanLegged(const RobotDescription& robot, GaitPlan* plan) {
  const Gait& g = plan->gait;
  plan->body_height_m = g.stand_height_m - robot.p_BoH_B[0].z();
  const int n = std::clamp(static_cast<int>(std::lround(g.period_s / 1e-3)), 400, 8000);
  for (int leg = 0; leg < kNumLegs; ++leg) PlanLegCycle(robot, plan, leg, n);
}

// One leg's cycle: rolling stance (with the body's fore-aft sway) and swing.
void PlanLegCycle(const RobotDescription& robot, GaitPlan* plan, int leg, int n) {
  const Gait& g = plan->gait;
  const RimSegment seg = StanceSegment(g, leg);
  const double rho = plan->rho_m;
  const double z_c = -(g.stand_height_m - rho);
  const LegAngles mid = MidStancePose(robot, g, seg, rho);
  plan->neutral[leg] = mid;
  const SegmentPose mid_pose = ComputeSegmentPose(robot, seg, mid);
  const double x_mid = mid_pose.p_HoC_H.x(), phi_mid = mid_pose.phi_rad;
  auto& cycle = plan->cycles[leg];
  cycle.assign(n, LegSample{});
  // Body sway at the global time of leg phase p (the stance point moves back as it moves on).
  auto sway = [&](double p) { return BodySwayX(g, (p - g.phase_offset[leg]) * g.period_s); };
  const double t_stance = g.duty_factor * g.period_s;
  auto phase_of = [&](int k) { return static_cast<double>(k) / n; };
  auto tau_of = [&](int k) { return phase_of(k) * g.period_s - 0.5 * t_stance; };
  int k_mid = 0;
  int num_stance = 0;
  for (int k = 0; k < n; ++k) {
    if (static_cast<double>(k) / n < g.duty_factor) num_stance = k + 1;
  }
  // Stance: march from the middle outward so every Newton solve starts next to its root.
  k_mid = std::clamp(static_cast<int>(std::lround(0.5 * g.duty_factor * n)), 0, num_stance - 1);
  auto fill_stance = [&](int k, const LegAngles& a) {
    LegSample& s = cycle[k];
    s.angles = a;
    s.stance = true;
    s.contact_segment = seg;
    const SegmentPose p = ComputeSegmentPose(robot, seg, a);
    s.contact_alpha_rad = -p.phi_rad;
    s.p_HoC_H = p.p_HoC_H;
    CheckTheta(robot, g, a, "stance");
  };
  // Toe stance: soft loading / unloading near the stance ends (0 in between and for rims).
  auto z_at = [&](double tau) {
    if (seg != RimSegment::kToe) return z_c;
    return z_c + StanceLoadOffset(g.swing, leg, std::clamp(tau / t_stance + 0.5, 0.0, 1.0));
  };
  LegAngles a = SolveStance(robot, g, seg, rho, z_at(tau_of(k_mid)), x_mid - sway(phase_of(k_mid)),
                            phi_mid, tau_of(k_mid), mid);
  fill_stance(k_mid, a);
  for (int k = k_mid + 1; k < num_stance; ++k) {
    a = SolveStance(robot, g, seg, rho, z_at(tau_of(k)), x_mid - sway(phase_of(k)), phi_mid,
                    tau_of(k), a);
    fill_stance(k, a);
  }
  const LegAngles lift_off = SolveStance(robot, g, seg, rho, z_at(0.5 * t_stance),
                                         x_mid - sway(g.duty_factor), phi_mid, 0.5 * t_stance, a);
  a = cycle[k_mid].angles;
  for (int k = k_mid - 1; k >= 0; --k) {
    a = SolveStance(robot, g, seg, rho, z_at(tau_of(k)), x_mid - sway(phase_of(k)), phi_mid,
                    tau_of(k), a);
    fill_stance(k, a);
  }
  const LegAngles touch_down = SolveStance(robot, g, seg, rho, z_at(-0.5 * t_stance),
                                           x_mid - sway(0.0), phi_mid, -0.5 * t_stance, a);

  const double t_swing = g.period_s - t_stance;
  auto swing_s = [&](int k) {
    const double t = static_cast<double>(k) / n * g.period_s - t_stance;
    return std::clamp(t / t_swing, 0.0, 1.0);
  };
  if (seg == RimSegment::kToe) {
    // Toe swing: cycloid of G from lift-off to touch-down, hip frame, by the model's toe IK.
    const Vec2 c_lo = ComputeSegmentPose(robot, seg, lift_off).p_HoC_H;
    const Vec2 c_td = ComputeSegmentPose(robot, seg, touch_down).p_HoC_H;
    const ToeSwingProfile& sw = g.swing;
    if (sw.approach_height_m >= 0.8 * g.swing_height_m) {
      PlanFail(g, "swing.approach_height_m", "must be below 0.8 x motion.swing_height_m");
    }
    a = lift_off;
    for (int k = num_stance; k < n; ++k) {
      const double s = swing_s(k);
      const Vec2 target = ToeSwingPoint(g, c_lo, c_td, t_swing, s);
      a = SolveCentre(robot, g, seg, target, a);
      CheckTheta(robot, g, a, "swing");
      LegSample& out = cycle[k];
      out.angles = a;
      out.stance = false;
      out.p_HoC_H = target;
    }
    return;
  }
  // Rim swing: in joint space from lift-off to touch-down, the linkage folded by d_theta *
  // lift(s). A tilted leg's upper rim swings low, so the fold is the smallest (1 deg steps)
  // that keeps the lowest point of the whole leg swing_height * lift(s) above the ground.
  auto pose_at = [&](double s, double d_theta) {
    const double u = s - std::sin(2.0 * M_PI * s) / (2.0 * M_PI);
    return LegAngles{Lerp(lift_off.theta_rad, touch_down.theta_rad, u) - d_theta * SwingLift(s),
                     Lerp(lift_off.beta_rad, touch_down.beta_rad, u)};
  };
  double d_theta = 0.0;
  for (;; d_theta += M_PI / 180.0) {
    if (d_theta > 80.0 * M_PI / 180.0) {
      PlanFail(g, "swing_height_m", "no fold of the linkage lifts the whole leg that high");
    }
    bool ok = true;
    for (int k = num_stance; k < n && ok; ++k) {
      const double s = swing_s(k);
      const LegAngles p = pose_at(s, d_theta);
      if (p.theta_rad < robot.theta_min + kThetaMargin) {
        PlanFail(g, "swing_height_m", "the fold needed for the swing reaches the wheel-mode limit");
      }
      ok = LowestLegPointZ(robot, p) >= -g.stand_height_m + g.swing_height_m * SwingLift(s) - 1e-4;
    }
    if (ok) break;
  }
  for (int k = num_stance; k < n; ++k) {
    LegSample& out = cycle[k];
    out.angles = pose_at(swing_s(k), d_theta);
    out.stance = false;
    out.p_HoC_H = ComputeSegmentPose(robot, seg, out.angles).p_HoC_H;
    CheckTheta(robot, g, out.angles, "swing");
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

double BodySwayX(const Gait& gait, double t_s) {
  if (gait.body_sway_m <= 0.0) return 0.0;
  // Global phase of the middle of LF's swing.
  const double phi0 = 0.5 * (gait.duty_factor + 1.0) - gait.phase_offset[kLF];
  return -gait.body_sway_m * std::cos(4.0 * M_PI * (t_s / gait.period_s - phi0));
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
  return LowestLegPoint(robot, angles).y();
}

Vec2 LowestLegPoint(const RobotDescription& robot, const LegAngles& angles) {
  const RimGeometry geom = ComputeRimGeometry(robot.linkage, angles.theta_rad);
  Vec2 lowest(0.0, std::numeric_limits<double>::infinity());
  constexpr double kStep = 1.0 * M_PI / 180.0;
  for (int s = 0; s < kNumSegments; ++s) {
    const SegmentFrame& f = geom.seg[s];
    const int steps = std::max(1, static_cast<int>(std::ceil((f.alpha_max - f.alpha_min) / kStep)));
    for (int k = 0; k <= steps; ++k) {
      const double alpha = f.alpha_min + (f.alpha_max - f.alpha_min) * k / steps;
      const Vec2 p = EvaluateRimPoint(geom, static_cast<RimSegment>(s), alpha, angles.beta_rad).p_H;
      if (p.y() < lowest.y()) lowest = p;
    }
  }
  return lowest;
}

GaitPlan MakeGaitPlan(const RobotDescription& robot, const Gait& gait) {
  ValidateGait(gait);
  GaitPlan plan;
  plan.gait = gait;
  plan.theta0_rad = robot.linkage.theta0;
  plan.rho_m =
      gait.stance_segment == RimSegment::kToe ? robot.linkage.r : robot.linkage.R + robot.linkage.r;
  switch (gait.kind) {
    case GaitKind::kLegged:
      PlanLegged(robot, &plan);
      break;
    case GaitKind::kWheel:
      PlanWheel(robot, &plan);
      break;
    case GaitKind::kClimb:
      PlanClimb(robot, &plan);
      break;
    case GaitKind::kTransform:
      PlanFail(gait, "kind", "a transform gait is planned by MakeTransformPlan");
    case GaitKind::kWheelLift:
      PlanFail(gait, "kind", "a wheel-lift gait is planned by MakeWheelLiftPlan");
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
      const double x =
          std::clamp(t_s / plan.timeline_dt_s, 0.0, static_cast<double>(tl.size() - 1));
      const size_t i = std::min(static_cast<size_t>(x), tl.size() - 1);
      const size_t j = std::min(i + 1, tl.size() - 1);
      return Interp(tl[i], tl[j], x - static_cast<double>(i));
    }
    case GaitKind::kLegged:
    case GaitKind::kTransform:
    case GaitKind::kWheelLift:
      break;
  }
  const double w = GaitWeight(g, t_s);
  if (w <= 0.0) return n;
  const auto& cycle = plan.cycles[leg];
  const size_t size = cycle.size();
  const double x = LegPhase(g, leg, t_s) * static_cast<double>(size);
  const size_t i = std::min(static_cast<size_t>(x), size - 1);
  const LegAngles c = Interp(cycle[i], cycle[(i + 1) % size], x - static_cast<double>(i));
  return {Lerp(n.theta_rad, c.theta_rad, w), Lerp(n.beta_rad, c.beta_rad, w)};
}

bool PlannedStance(const GaitPlan& plan, int leg, double t_s) {
  const Gait& g = plan.gait;
  switch (g.kind) {
    case GaitKind::kWheel:
      return true;
    case GaitKind::kClimb: {
      const auto& tl = plan.timeline[leg];
      const size_t i =
          std::min(static_cast<size_t>(std::max(0.0, t_s / plan.timeline_dt_s)), tl.size() - 1);
      return tl[i].stance;
    }
    case GaitKind::kLegged:
    case GaitKind::kTransform:
    case GaitKind::kWheelLift:
      break;
  }
  if (GaitWeight(g, t_s) <= 0.0) return true;  // standing
  return ScheduledStance(g, leg, t_s);
}

bool PlannedLoading(const GaitPlan& plan, int leg, double t_s) {
  const Gait& g = plan.gait;
  if (g.kind != GaitKind::kLegged || GaitWeight(g, t_s) <= 0.0) return false;
  if (!ScheduledStance(g, leg, t_s)) return false;
  return StanceLoadOffset(g.swing, leg, LegPhase(g, leg, t_s) / g.duty_factor) > 0.0;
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
