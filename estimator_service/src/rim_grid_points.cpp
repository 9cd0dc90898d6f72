// GridRimPoints (rim_grid_points.hpp).
#include "rim_grid_points.hpp"

#include <cmath>

namespace legwheel {

void GridRimPoints(const RimGeometry& geom, const RimGrid& grid, double beta_rad, double step_rad,
                   RimPoint* out) {
  const double cb = std::cos(beta_rad), sb = std::sin(beta_rad);
  const double cs = std::cos(step_rad), ss = std::sin(step_rad);
  double c_psi = 0.0, s_psi = 0.0, prev_alpha = 0.0;
  RimSegment prev_seg = RimSegment::kNone;
  for (int i = 0; i < grid.size; ++i) {
    const RimCandidate& g = grid.c[i];
    const SegmentFrame& f = geom[g.segment];
    if (g.segment == prev_seg && std::abs(g.alpha_rad - prev_alpha - step_rad) < 1e-12) {
      const double c2 = c_psi * cs - s_psi * ss, s2 = s_psi * cs + c_psi * ss;
      c_psi = c2;
      s_psi = s2;
    } else {
      const double psi = g.alpha_rad + f.ref_angle;
      c_psi = std::cos(psi);
      s_psi = std::sin(psi);
    }
    prev_seg = g.segment;
    prev_alpha = g.alpha_rad;
    // Same formulas as EvaluateRimPoint (rim.cpp), with the trigonometry shared.
    const double nx = s_psi, nz = -c_psi;  // DirectionFromDown(psi)
    const double px = f.center.x() + f.radius * nx, pz = f.center.y() + f.radius * nz;
    const double k = f.radius * f.dref_dtheta;
    const double dx = f.dcenter_dtheta.x() + k * c_psi, dz = f.dcenter_dtheta.y() + k * s_psi;
    RimPoint& r = out[i];
    r.p_H = {cb * px - sb * pz, sb * px + cb * pz};
    r.n_H = {cb * nx - sb * nz, sb * nx + cb * nz};
    r.J_eta(0, 0) = cb * dx - sb * dz;
    r.J_eta(1, 0) = sb * dx + cb * dz;
    r.J_eta(0, 1) = -r.p_H.y();
    r.J_eta(1, 1) = r.p_H.x();
    // J_phi = J_eta * d(theta, beta)/d(phi_R, phi_L) = J_eta * [0.5 -0.5; 0.5 0.5].
    r.J_phi(0, 0) = 0.5 * (r.J_eta(0, 0) + r.J_eta(0, 1));
    r.J_phi(1, 0) = 0.5 * (r.J_eta(1, 0) + r.J_eta(1, 1));
    r.J_phi(0, 1) = 0.5 * (r.J_eta(0, 1) - r.J_eta(0, 0));
    r.J_phi(1, 1) = 0.5 * (r.J_eta(1, 1) - r.J_eta(1, 0));
  }
}

}  // namespace legwheel
