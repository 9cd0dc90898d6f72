#include "legwheel/rim.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace legwheel {
namespace {

// Angle from down of v(theta) and its theta-derivative, given v and dv/dtheta.
void AngleAndRate(const Vec2& v, const Vec2& dv, double* angle, double* rate) {
  // psi = atan2(a, b) with a = v.x, b = -v.z.
  const double a = v.x(), b = -v.y(), da = dv.x(), db = -dv.y();
  *angle = std::atan2(a, b);
  *rate = (da * b - a * db) / (a * a + b * b);
}

Vec2 Perp(const Vec2& v) { return {-v.y(), v.x()}; }  // d/dbeta of a rotated vector

}  // namespace

RimGeometry ComputeRimGeometry(const LinkageGeometry& g, double theta_rad) {
  const LegPointsRate lp = ComputeLegPointsRate(g, theta_rad);
  const double lower_span = M_PI - g.arc_HF;  // 50 deg: the lower rim arc F..G
  RimGeometry geom;
  geom.theta_rad = theta_rad;
  const double rho = g.R + g.r;
  for (Side side : {Side::kR, Side::kL}) {
    const SidePoints& p = lp.p[side];
    const SidePoints& d = lp.dp_dtheta[side];
    const bool right = side == Side::kR;
    // Upper rim: reference H -> U.
    SegmentFrame up;
    up.center = p.U;
    up.dcenter_dtheta = d.U;
    up.radius = rho;
    AngleAndRate(p.U - p.H, d.U - d.H, &up.ref_angle, &up.dref_dtheta);
    up.alpha_min = right ? -M_PI : M_PI - g.arc_HF;
    up.alpha_max = right ? -M_PI + g.arc_HF : M_PI;
    // Lower rim: reference L -> G.
    SegmentFrame lo;
    lo.center = p.L;
    lo.dcenter_dtheta = d.L;
    lo.radius = rho;
    AngleAndRate(p.G - p.L, d.G - d.L, &lo.ref_angle, &lo.dref_dtheta);
    lo.alpha_min = right ? -lower_span : 0.0;
    lo.alpha_max = right ? 0.0 : lower_span;
    geom.seg[static_cast<int>(right ? RimSegment::kUpperR : RimSegment::kUpperL)] = up;
    geom.seg[static_cast<int>(right ? RimSegment::kLowerR : RimSegment::kLowerL)] = lo;
  }
  // Toe: tyre around G between the two lower rims' end normals.
  SegmentFrame toe;
  toe.center = lp.p.side[0].G;
  toe.dcenter_dtheta = lp.dp_dtheta.side[0].G;
  toe.radius = g.r;
  toe.ref_angle = 0.0;
  toe.dref_dtheta = 0.0;
  const double psi_R = geom[RimSegment::kLowerR].ref_angle;  // <= 0
  const double psi_L = geom[RimSegment::kLowerL].ref_angle;  // >= 0
  toe.alpha_min = std::min(psi_R, psi_L);
  toe.alpha_max = std::max(psi_R, psi_L);
  geom.seg[static_cast<int>(RimSegment::kToe)] = toe;
  return geom;
}

RimPoint EvaluateRimPoint(const RimGeometry& geom, RimSegment segment, double alpha_rad,
                          double beta_rad) {
  const SegmentFrame& f = geom[segment];
  const double psi = alpha_rad + f.ref_angle;
  const Vec2 n = DirectionFromDown(psi);
  const Vec2 dn_dpsi(std::cos(psi), std::sin(psi));
  const Vec2 p_leg = f.center + f.radius * n;  // beta = 0
  const Vec2 dp_dtheta_leg = f.dcenter_dtheta + f.radius * f.dref_dtheta * dn_dpsi;
  const Mat2 rot = RotBeta(beta_rad);
  RimPoint out;
  out.p_H = rot * p_leg;
  out.n_H = rot * n;
  out.J_eta.col(0) = rot * dp_dtheta_leg;
  out.J_eta.col(1) = Perp(out.p_H);
  out.J_phi = out.J_eta * LegAnglesJacobian();
  return out;
}

RimPoint ComputeRimPoint(const LinkageGeometry& g, RimSegment segment, double alpha_rad,
                         double theta_rad, double beta_rad) {
  return EvaluateRimPoint(ComputeRimGeometry(g, theta_rad), segment, alpha_rad, beta_rad);
}

RimProjection ProjectOntoSegment(const RimGeometry& geom, RimSegment segment, double beta_rad,
                                 const Vec2& p_H) {
  const SegmentFrame& f = geom[segment];
  const Vec2 p_leg = RotBeta(-beta_rad) * p_H;
  double alpha = AngleFromDown(p_leg - f.center) - f.ref_angle;
  // Wrap into (-pi, pi] then clamp to the range; the range itself lies within [-pi, pi].
  alpha = std::remainder(alpha, 2.0 * M_PI);
  if (segment == RimSegment::kUpperR && alpha > 0.5 * (f.alpha_max + M_PI)) alpha -= 2.0 * M_PI;
  if (segment == RimSegment::kUpperL && alpha < 0.5 * (f.alpha_min - M_PI)) alpha += 2.0 * M_PI;
  alpha = std::clamp(alpha, f.alpha_min, f.alpha_max);
  RimProjection out;
  out.segment = segment;
  out.alpha_rad = alpha;
  out.distance_m = (f.center + f.radius * DirectionFromDown(alpha + f.ref_angle) - p_leg).norm();
  return out;
}

RimProjection ProjectOntoRim(const RimGeometry& geom, double beta_rad, const Vec2& p_H,
                             unsigned segment_mask) {
  RimProjection best;
  best.distance_m = std::numeric_limits<double>::infinity();
  for (int s = 0; s < kNumSegments; ++s) {
    if (!(segment_mask & (1u << s))) continue;
    const RimProjection p = ProjectOntoSegment(geom, static_cast<RimSegment>(s), beta_rad, p_H);
    if (p.distance_m < best.distance_m) best = p;
  }
  return best;
}

void MakeRimGrid(const RimGeometry& geom, double step_rad, double upper_rim_max_rad,
                 RimGrid* grid) {
  grid->size = 0;
  for (int s = 0; s < kNumSegments; ++s) {
    const auto seg = static_cast<RimSegment>(s);
    const SegmentFrame& f = geom.seg[s];
    double lo = f.alpha_min, hi = f.alpha_max;
    if (seg == RimSegment::kUpperL) hi = std::min(hi, upper_rim_max_rad);
    if (seg == RimSegment::kUpperR) lo = std::max(lo, -upper_rim_max_rad);
    const double eps = 1e-9;
    for (long k = static_cast<long>(std::ceil((lo - eps) / step_rad));
         k * step_rad <= hi + eps && grid->size < kMaxRimCandidates; ++k) {
      grid->c[grid->size++] = {seg, k * step_rad};
    }
  }
}

}  // namespace legwheel
