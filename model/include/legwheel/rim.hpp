// Contact surfaces of one leg-wheel (paper Fig. 2, eqs. 14-16): the five segments, one rim
// coordinate alpha, the surface point P(segment, alpha, theta, beta) in the hip frame and its
// Jacobian with respect to the two motor angles.
//
// The alpha parameterization (used by every file and message of the project):
//  - Angles "from down" are measured in the leg plane from the leg axis's toe direction,
//    counter-clockwise in (x, z), i.e. n(psi) = (sin psi, -cos psi). At beta = 0 the leg axis
//    points straight down.
//  - Rims (upper L/R, lower L/R): alpha is a material coordinate of the rim body, the angle of
//    the point about the rim centre measured from the rim's reference direction (lower rim:
//    centre L -> toe G; upper rim: H -> U, i.e. opposite the hip-side end H). So a fixed alpha is
//    a fixed point of the tyre, as in paper eq. (15). In wheel mode (theta = theta0, beta = 0)
//    every reference direction points straight down and alpha is the polar angle of the wheel.
//    Ranges (fixed in the body, deg): upper R [-180, -180 + arc_HF] = [-180, -50],
//    lower R [-(180 - arc_HF), 0] = [-50, 0], lower L [0, 50], upper L [50, 180].
//  - Toe: the tyre around the pin G (radius r). alpha is the normal angle from the leg axis;
//    its range lies between the end normals of the two lower rims at G, which depends on theta
//    ([0, 0] in wheel mode). The toe's offset turns with beta only (the mean orientation of the
//    two lower rims, by symmetry).
//  - The contact surface is at R + r from a rim centre, r from G for the toe.
#pragma once

#include <array>

#include "legwheel/linkage.hpp"

namespace legwheel {

/// One segment's frame at a given theta, in the leg frame (beta = 0).
struct SegmentFrame {
  Vec2 center;               ///< rim centre (U, L) or G, m
  Vec2 dcenter_dtheta;       ///< m/rad
  double radius = 0.0;       ///< contact-surface radius about the centre, m
  double ref_angle = 0.0;    ///< angle from down of the alpha = 0 direction, rad
  double dref_dtheta = 0.0;  ///< its derivative, rad/rad
  double alpha_min = 0.0;    ///< allowed alpha range, rad
  double alpha_max = 0.0;
};

/// All five segment frames of one leg at one theta. Index with static_cast<int>(RimSegment).
struct RimGeometry {
  double theta_rad = 0.0;
  std::array<SegmentFrame, kNumSegments> seg;
  const SegmentFrame& operator[](RimSegment s) const { return seg[static_cast<int>(s)]; }
};

/// Segment frames at theta (one linkage evaluation with derivatives). Needs theta in range.
RimGeometry ComputeRimGeometry(const LinkageGeometry& g, double theta_rad);

/// A point of the tyre surface and its first-order kinematics.
struct RimPoint {
  Vec2 p_H;    ///< position in the hip frame (x, z), m
  Vec2 n_H;    ///< outward unit normal in the hip frame
  Mat2 J_eta;  ///< dP/d(theta, beta): columns theta, beta, m/rad
  Mat2 J_phi;  ///< dP/d(phi_R, phi_L) = J_p of paper eq. (14), m/rad
};

/// Surface point of `segment` at `alpha` (not clamped to its range) for the theta of `geom` and
/// leg rotation beta. Segment must not be kNone.
RimPoint EvaluateRimPoint(const RimGeometry& geom, RimSegment segment, double alpha_rad,
                          double beta_rad);

/// Convenience: ComputeRimGeometry + EvaluateRimPoint.
RimPoint ComputeRimPoint(const LinkageGeometry& g, RimSegment segment, double alpha_rad,
                         double theta_rad, double beta_rad);

/// Angle from down of a leg-plane vector (x, z), rad in (-pi, pi].
inline double AngleFromDown(const Vec2& v) { return std::atan2(v.x(), -v.y()); }
/// Unit vector at angle psi from down.
inline Vec2 DirectionFromDown(double psi) { return {std::sin(psi), -std::cos(psi)}; }

/// Projection of a hip-frame point onto one segment: the nearest alpha within its range.
struct RimProjection {
  RimSegment segment = RimSegment::kNone;
  double alpha_rad = 0.0;
  double distance_m = 0.0;  ///< |P(alpha) - p|
};
RimProjection ProjectOntoSegment(const RimGeometry& geom, RimSegment segment, double beta_rad,
                                 const Vec2& p_H);
/// The nearest of the segments whose bit (1 << segment) is set in `segment_mask`.
RimProjection ProjectOntoRim(const RimGeometry& geom, double beta_rad, const Vec2& p_H,
                             unsigned segment_mask = 0x1f);

/// Candidate points of the localisation grid (paper Sec. IV-C): on every segment, alpha on
/// the lattice k * step (rad) inside the segment's range; the upper rims only up to
/// |alpha| <= upper_rim_max_rad. Written into a fixed-capacity array (no allocation).
struct RimCandidate {
  RimSegment segment = RimSegment::kNone;
  double alpha_rad = 0.0;
};
constexpr int kMaxRimCandidates = 256;
struct RimGrid {
  std::array<RimCandidate, kMaxRimCandidates> c;
  int size = 0;
};
/// Fills `grid`; needs step > 0 (at least ~1.5 deg so the grid fits kMaxRimCandidates).
void MakeRimGrid(const RimGeometry& geom, double step_rad, double upper_rim_max_rad, RimGrid* grid);

}  // namespace legwheel
