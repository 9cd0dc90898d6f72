// The transform scenario (transform_plan.hpp). A transformation is a path in (theta, beta),
// the same for all four legs: beta moves linearly between the wheel-mode angle at which the
// contact is transform.contact_deg round the rim and the legged gait's standing beta, while
// theta moves smoothly between the wheel-mode theta and the standing theta. Along it the
// contact is the lowest tyre point, which rolls without slipping: the body advances by minus
// the horizontal motion of the contacting tyre point (fixed material point) in the hip frame.
// The path is then timed so the body speed runs linearly between transform.speed_mps and 0.
#include "legwheel/gaits/transform_plan.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "legwheel/rim.hpp"
#include "plan_internal.hpp"

namespace legwheel::gaits {
namespace {

constexpr double kDt = 0.005;  // table grid, s
constexpr int kPathSteps = 4000;

struct Contact {
  RimSegment segment = RimSegment::kNone;
  double alpha_rad = 0.0;
  double z_m = 0.0;  // hip frame
};

// Lowest tyre point of the leg at `a` (every segment, 0.25 deg steps), hip frame.
Contact LowestTyrePoint(const RobotDescription& robot, const LegAngles& a) {
  const RimGeometry geom = ComputeRimGeometry(robot.linkage, a.theta_rad);
  Contact best;
  best.z_m = std::numeric_limits<double>::infinity();
  constexpr double kStep = 0.25 * M_PI / 180.0;
  for (int s = 0; s < kNumSegments; ++s) {
    const SegmentFrame& f = geom.seg[s];
    const int n = std::max(1, static_cast<int>(std::ceil((f.alpha_max - f.alpha_min) / kStep)));
    for (int k = 0; k <= n; ++k) {
      const double alpha = f.alpha_min + (f.alpha_max - f.alpha_min) * k / n;
      const double z =
          EvaluateRimPoint(geom, static_cast<RimSegment>(s), alpha, a.beta_rad).p_H.y();
      if (z < best.z_m) best = {static_cast<RimSegment>(s), alpha, z};
    }
  }
  return best;
}

// A transformation from `from` to `to`, timed so the body speed runs linearly from v_begin to
// v_end (one of them 0). beta linear in the path parameter, theta a smooth step.
TransformPath PlanPath(const RobotDescription& robot, const Gait& g, const LegAngles& from,
                       const LegAngles& to, double v_begin, double v_end, double t_begin) {
  auto eta = [&](double u) {
    return LegAngles{from.theta_rad + (to.theta_rad - from.theta_rad) * SmoothStep(u),
                     from.beta_rad + (to.beta_rad - from.beta_rad) * u};
  };
  std::vector<double> x(kPathSteps + 1, 0.0);
  for (int i = 0; i < kPathSteps; ++i) {
    const LegAngles a = eta(static_cast<double>(i) / kPathSteps);
    const LegAngles b = eta(static_cast<double>(i + 1) / kPathSteps);
    const Contact c = LowestTyrePoint(robot, a);
    const Vec2 pa =
        ComputeRimPoint(robot.linkage, c.segment, c.alpha_rad, a.theta_rad, a.beta_rad).p_H;
    const Vec2 pb =
        ComputeRimPoint(robot.linkage, c.segment, c.alpha_rad, b.theta_rad, b.beta_rad).p_H;
    x[i + 1] = x[i] - (pb.x() - pa.x());
    if (x[i + 1] < x[i] - 1e-9) {
      std::ostringstream os;
      os << "the transformation between theta " << from.theta_rad * 180.0 / M_PI << " and "
         << to.theta_rad * 180.0 / M_PI << " deg moves the body backward at path fraction "
         << static_cast<double>(i) / kPathSteps << " (contact on "
         << kSegmentNames[static_cast<int>(c.segment)] << ")";
      PlanFail(g, "transform.contact_deg", os.str());
    }
  }
  TransformPath path;
  path.t_begin_s = t_begin;
  path.dt_s = kDt;
  path.distance_m = x.back();
  // Uniform (de)celeration between v_begin and v_end over the path's distance.
  const double v_mean = 0.5 * (v_begin + v_end);
  const double duration = path.distance_m / v_mean;
  const int n = static_cast<int>(std::ceil(duration / kDt));
  size_t j = 0;
  for (int k = 0; k <= n; ++k) {
    const double tau = std::min(duration, k * kDt);
    const double s =
        v_begin * tau + 0.5 * (v_end - v_begin) / duration * tau * tau;  // distance travelled
    while (j + 1 < x.size() && x[j + 1] < s) ++j;
    double u = static_cast<double>(j) / kPathSteps;
    if (j + 1 < x.size() && x[j + 1] > x[j]) {
      u += (s - x[j]) / (x[j + 1] - x[j]) / kPathSteps;
    }
    const LegAngles a = eta(std::min(u, 1.0));
    path.angles.push_back(a);
    path.contact_segment.push_back(LowestTyrePoint(robot, a).segment);
  }
  return path;
}

LegAngles PathAngles(const TransformPath& p, double t_s) {
  const double x =
      std::clamp((t_s - p.t_begin_s) / p.dt_s, 0.0, static_cast<double>(p.angles.size() - 1));
  const size_t i = std::min(static_cast<size_t>(x), p.angles.size() - 1);
  const size_t j = std::min(i + 1, p.angles.size() - 1);
  const double u = x - static_cast<double>(i);
  return {p.angles[i].theta_rad + (p.angles[j].theta_rad - p.angles[i].theta_rad) * u,
          p.angles[i].beta_rad + (p.angles[j].beta_rad - p.angles[i].beta_rad) * u};
}

}  // namespace

TransformPlan MakeTransformPlan(const RobotDescription& robot, const Gait& transform,
                                const Gait& legged) {
  ValidateGait(transform);
  if (transform.kind != GaitKind::kTransform) {
    PlanFail(transform, "kind", "MakeTransformPlan needs a transform gait");
  }
  if (legged.kind != GaitKind::kLegged) {
    PlanFail(transform, "transform.legged_gait", "must name a legged gait");
  }
  TransformPlan plan;
  plan.gait = transform;
  const TransformParams& tp = transform.transform;
  Gait lg = legged;
  lg.stop_time_s = lg.start_delay_s + lg.ramp_s + tp.legged_time_s;
  plan.legged = MakeGaitPlan(robot, lg);
  const LegAngles stand = plan.legged.neutral[0];
  for (int leg = 1; leg < kNumLegs; ++leg) {
    const LegAngles& n = plan.legged.neutral[leg];
    if (std::abs(n.theta_rad - stand.theta_rad) > 1e-6 ||
        std::abs(n.beta_rad - stand.beta_rad) > 1e-6) {
      PlanFail(transform, "transform.legged_gait",
               "the legged gait must stand with every leg in the same pose");
    }
  }
  plan.theta0_rad = robot.linkage.theta0;
  plan.rho_m = robot.linkage.R + robot.linkage.r;
  const double rho = plan.rho_m, v = transform.speed_mps, vt = tp.speed_mps, acc = tp.accel_mps2;
  const LegAngles wheel{transform.wheel_theta_rad, 0.0};
  plan.body_height_m = -LowestLegPointZ(robot, wheel) - robot.p_BoH_B[0].z();

  // Wheel mode: start ramp, full speed for wheel_time_s, then slow to vt, arriving where the
  // wheel-mode beta is +contact_deg (contact on the upper R rim, -contact_deg round the wheel).
  const double beta_open = tp.contact_deg * M_PI / 180.0;
  const double t_w = transform.start_delay_s + transform.ramp_s + tp.wheel_time_s;
  const double x_w = v * GaitWeightIntegral(transform, t_w);
  const double t_dec = (v - vt) / acc, d_dec = 0.5 * (v + vt) * t_dec;
  const double k = std::ceil(((x_w + d_dec) / rho + beta_open) / (2.0 * M_PI));
  const double x_open = rho * (2.0 * M_PI * k - beta_open);
  plan.t_slow_s = t_w + (x_open - d_dec - x_w) / v;
  plan.x_slow_m = x_open - d_dec;
  const double t_open = plan.t_slow_s + t_dec;

  // beta is continuous (the wheel has turned k times): every later beta carries -2 pi k.
  plan.beta_offset_rad = -2.0 * M_PI * k;
  const LegAngles stand_abs{stand.theta_rad, stand.beta_rad + plan.beta_offset_rad};
  plan.open = PlanPath(robot, transform, LegAngles{wheel.theta_rad, -x_open / rho}, stand_abs, vt,
                       0.0, t_open);
  plan.t_legged_s = plan.open.EndS();
  const double t_close = plan.t_legged_s + lg.stop_time_s + lg.ramp_s + 0.3;
  plan.beta_after0_rad = -beta_open + plan.beta_offset_rad;
  plan.close = PlanPath(robot, transform, stand_abs,
                        LegAngles{wheel.theta_rad, plan.beta_after0_rad}, 0.0, vt, t_close);
  plan.t_wheel_after_s = plan.close.EndS();
  plan.end_time_s = plan.t_wheel_after_s + (v - vt) / acc + tp.wheel_after_s;
  const double distance = TransformWheelDistance(plan, t_open) + plan.open.distance_m +
                          PlannedDistance(plan.legged, t_close - plan.t_legged_s) +
                          plan.close.distance_m + TransformWheelDistance(plan, plan.end_time_s);
  plan.mean_speed_mps = distance / plan.end_time_s;
  plan.windows = {{"wheel_to_legs", plan.open.t_begin_s, plan.open.EndS()},
                  {"legs_to_wheel", plan.close.t_begin_s, plan.close.EndS()}};
  return plan;
}

double TransformWheelDistance(const TransformPlan& plan, double t_s) {
  const Gait& g = plan.gait;
  const TransformParams& tp = g.transform;
  const double v = g.speed_mps, vt = tp.speed_mps, acc = tp.accel_mps2;
  if (t_s >= plan.t_wheel_after_s) {
    // From vt up to v, then v.
    const double tau = t_s - plan.t_wheel_after_s, t_acc = (v - vt) / acc;
    if (tau < t_acc) return vt * tau + 0.5 * acc * tau * tau;
    return vt * t_acc + 0.5 * acc * t_acc * t_acc + v * (tau - t_acc);
  }
  if (t_s <= plan.t_slow_s) return v * GaitWeightIntegral(g, t_s);
  const double tau = std::min(t_s - plan.t_slow_s, (v - vt) / acc);
  return plan.x_slow_m + v * tau - 0.5 * acc * tau * tau;
}

LegAngles TransformLegAngles(const TransformPlan& plan, int leg, double t_s) {
  const double theta_w = plan.gait.wheel_theta_rad;
  if (t_s < plan.open.t_begin_s) return {theta_w, -TransformWheelDistance(plan, t_s) / plan.rho_m};
  if (t_s < plan.t_legged_s) return PathAngles(plan.open, t_s);
  if (t_s < plan.close.t_begin_s) {
    const LegAngles a = PlannedLegAngles(plan.legged, leg, t_s - plan.t_legged_s);
    return {a.theta_rad, a.beta_rad + plan.beta_offset_rad};
  }
  if (t_s < plan.t_wheel_after_s) return PathAngles(plan.close, t_s);
  return {theta_w, plan.beta_after0_rad - TransformWheelDistance(plan, t_s) / plan.rho_m};
}

}  // namespace legwheel::gaits
