// Geometry of a rim laid on a stair nosing: keeping one material tyre point on the edge while
// the hip moves (Newton in (theta, beta)), and the signed clearance of the whole leg outline
// from the stair, for choosing that point and for checking swings.
#include <algorithm>
#include <cmath>
#include <limits>

#include "legwheel/rim.hpp"
#include "plan_internal.hpp"

namespace legwheel::gaits {

bool TrackRimPoint(const RobotDescription& robot, RimSegment segment, double alpha_rad,
                   const Vec2& p_target_H, LegAngles* angles) {
  LegAngles a = *angles;
  for (int it = 0; it < 30; ++it) {
    const RimPoint p = ComputeRimPoint(robot.linkage, segment, alpha_rad, a.theta_rad, a.beta_rad);
    const Vec2 f = p.p_H - p_target_H;
    if (f.norm() < 1e-10) {
      *angles = a;
      return true;
    }
    const Mat2& J = p.J_eta;
    const double det = J(0, 0) * J(1, 1) - J(0, 1) * J(1, 0);
    if (std::abs(det) < 1e-12) return false;
    const Vec2 d(J(1, 1) * f(0) - J(0, 1) * f(1), -J(1, 0) * f(0) + J(0, 0) * f(1));
    // Limit the step so Newton stays on the branch it started on.
    const double scale = std::min(1.0, 0.2 / (std::abs(d(0) / det) + std::abs(d(1) / det)));
    a.theta_rad -= scale * d(0) / det;
    a.beta_rad -= scale * d(1) / det;
    if (!(a.theta_rad > robot.theta_min - 0.1 && a.theta_rad < robot.theta_max + 0.1)) return false;
  }
  return false;
}

double StairClearance(const StairGeometry& stairs, const Vec2& p_W) {
  double c = p_W.y() - stairs.HeightAt(p_W.x());
  if (c < 0.0 && p_W.y() >= 0.0) {
    // Inside a step: minus the distance to the nearer free surface (tread above, riser face).
    const int k =
        std::min(stairs.num_steps, static_cast<int>(std::floor(p_W.y() / stairs.rise_m)) + 1);
    c = std::max(c, -(p_W.x() - stairs.RiserX(k)));
  }
  return c;
}

double LegStairClearance(const RobotDescription& robot, const StairGeometry& stairs,
                         const LegAngles& angles, const Vec2& p_WoH_W, double pitch_rad,
                         const Vec2& p_exclude_W, double exclude_radius_m) {
  const RimGeometry geom = ComputeRimGeometry(robot.linkage, angles.theta_rad);
  const Mat2 rot = RotBeta(pitch_rad);
  double worst = std::numeric_limits<double>::infinity();
  for (int s = 0; s < kNumSegments; ++s) {
    const SegmentFrame& f = geom.seg[s];
    constexpr int kPoints = 16;
    for (int j = 0; j <= kPoints; ++j) {
      const double alpha = f.alpha_min + (f.alpha_max - f.alpha_min) * j / kPoints;
      const Vec2 p_W =
          p_WoH_W +
          rot * EvaluateRimPoint(geom, static_cast<RimSegment>(s), alpha, angles.beta_rad).p_H;
      if ((p_W - p_exclude_W).norm() < exclude_radius_m) continue;
      worst = std::min(worst, StairClearance(stairs, p_W));
    }
  }
  return worst;
}

}  // namespace legwheel::gaits
