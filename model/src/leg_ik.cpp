#include "legwheel/leg_ik.hpp"

#include <cmath>
#include <limits>

namespace legwheel {
namespace {

// Distance from O of the chosen point at theta (beta-independent), and its angle from down.
struct PointAtTheta {
  double dist;
  double angle;
};

PointAtTheta ToePoint(const LinkageGeometry& g, double theta) {
  const LegPoints lp = ComputeLegPoints(g, theta, 0.0);
  const Vec2 G = lp.side[0].G;
  return {G.norm(), AngleFromDown(G)};
}

PointAtTheta RimPointAt(const LinkageGeometry& g, RimSegment seg, double alpha, double theta) {
  const RimPoint p = ComputeRimPoint(g, seg, alpha, theta, 0.0);
  return {p.p_H.norm(), AngleFromDown(p.p_H)};
}

// Finds theta with f(theta) = d over [lo, hi] by scanning for brackets and bisecting; picks
// the root nearest to hint. Returns NaN (and the reason) when there is none.
template <class Fn>
double SolveDistance(Fn&& point, double d, double lo, double hi, double hint, IkStatus* why) {
  constexpr int kScan = 96;
  double best = std::numeric_limits<double>::quiet_NaN();
  double fmin = std::numeric_limits<double>::infinity(), fmax = -fmin;
  double t_prev = lo, f_prev = point(lo).dist - d;
  for (int k = 1; k <= kScan; ++k) {
    const double t = lo + (hi - lo) * k / kScan;
    const double f = point(t).dist - d;
    fmin = std::min({fmin, f, f_prev});
    fmax = std::max({fmax, f, f_prev});
    if ((f_prev <= 0.0 && f >= 0.0) || (f_prev >= 0.0 && f <= 0.0)) {
      double a = t_prev, b = t, fa = f_prev;
      for (int it = 0; it < 60 && b - a > 1e-13; ++it) {
        const double m = 0.5 * (a + b);
        const double fm = point(m).dist - d;
        if ((fa <= 0.0) == (fm <= 0.0)) {
          a = m;
          fa = fm;
        } else {
          b = m;
        }
      }
      const double root = 0.5 * (a + b);
      if (std::isnan(best) || std::abs(root - hint) < std::abs(best - hint)) best = root;
    }
    t_prev = t;
    f_prev = f;
  }
  if (std::isnan(best)) *why = fmax < 0.0 ? IkStatus::kTooFar : IkStatus::kTooClose;
  return best;
}

template <class Fn>
IkResult Solve(const RobotDescription& robot, Fn&& point, const Vec2& target, double hint) {
  IkResult res;
  const double d = target.norm();
  const double theta = SolveDistance(point, d, robot.theta_min, robot.theta_max, hint, &res.status);
  if (std::isnan(theta)) return res;
  // Rotating by beta turns the point's angle from down by beta.
  const double beta = std::remainder(AngleFromDown(target) - point(theta).angle, 2.0 * M_PI);
  if (beta < robot.beta_min || beta > robot.beta_max) {
    res.status = IkStatus::kBetaOutOfRange;
    return res;
  }
  res.status = IkStatus::kOk;
  res.angles = {theta, beta};
  return res;
}

}  // namespace

const char* ToString(IkStatus s) {
  switch (s) {
    case IkStatus::kOk:
      return "ok";
    case IkStatus::kTooFar:
      return "target out of reach (too far from the hip)";
    case IkStatus::kTooClose:
      return "target out of reach (too close to the hip)";
    case IkStatus::kBetaOutOfRange:
      return "needed beta outside the joint limits";
  }
  return "unknown";
}

IkResult SolveToeIk(const RobotDescription& robot, const Vec2& p_target_H) {
  const auto& g = robot.linkage;
  return Solve(
      robot, [&](double t) { return ToePoint(g, t); }, p_target_H, robot.theta_min);
}

IkResult SolveRimPointIk(const RobotDescription& robot, RimSegment segment, double alpha_rad,
                         const Vec2& p_target_H, double theta_hint_rad) {
  const auto& g = robot.linkage;
  return Solve(
      robot, [&](double t) { return RimPointAt(g, segment, alpha_rad, t); }, p_target_H,
      theta_hint_rad);
}

}  // namespace legwheel
