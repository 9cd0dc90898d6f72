#include "legwheel/mass_properties.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <stdexcept>

#include "legwheel/rim.hpp"

namespace legwheel {
namespace {

BarMass Rod(BarKind kind, Side side, double m, const Vec2& a, const Vec2& b) {
  BarMass bar;
  bar.kind = kind;
  bar.side = side;
  bar.mass_kg = m;
  bar.com_H = 0.5 * (a + b);
  const Vec2 d = b - a;
  bar.second_moment = m / 12.0 * d * d.transpose();
  return bar;
}

// Thin arc of radius rad about `center`, half-span h, mid direction psi_mid (from down).
BarMass Arc(BarKind kind, Side side, double m, const Vec2& center, double rad, double h,
            double psi_mid) {
  BarMass bar;
  bar.kind = kind;
  bar.side = side;
  bar.mass_kg = m;
  const Vec2 d = DirectionFromDown(psi_mid);
  const Vec2 t(-d.y(), d.x());
  const Vec2 offset = rad * std::sin(h) / h * d;
  bar.com_H = center + offset;
  const double q = std::sin(2.0 * h) / (4.0 * h);
  const Mat2 about_center =
      m * rad * rad * ((0.5 + q) * d * d.transpose() + (0.5 - q) * t * t.transpose());
  bar.second_moment = about_center - m * offset * offset.transpose();
  return bar;
}

}  // namespace

std::array<BarMass, kNumBars> ComputeBarMasses(const RobotDescription& robot, double theta_rad) {
  const LinkageGeometry& g = robot.linkage;
  const LegMassModel& mm = robot.leg_mass;
  const LegPoints lp = ComputeLegPoints(g, theta_rad, 0.0);
  const RimGeometry rim = ComputeRimGeometry(g, theta_rad);
  std::array<BarMass, kNumBars> bars;
  int k = 0;
  for (Side side : {Side::kR, Side::kL}) {
    const SidePoints& p = lp[side];
    const bool right = side == Side::kR;
    bars[k++] = Rod(BarKind::kCrank, side, mm.crank, Vec2::Zero(), p.B);
    bars[k++] = Rod(BarKind::kAdeBar, side, mm.ade_bar, p.A, p.E);
    bars[k++] = Rod(BarKind::kDcBar, side, mm.dc_bar, p.D, p.C);
    const SegmentFrame& up = rim[right ? RimSegment::kUpperR : RimSegment::kUpperL];
    const SegmentFrame& lo = rim[right ? RimSegment::kLowerR : RimSegment::kLowerL];
    bars[k++] = Arc(BarKind::kUpperRim, side, mm.upper_rim, up.center, g.R,
                    0.5 * (up.alpha_max - up.alpha_min),
                    up.ref_angle + 0.5 * (up.alpha_min + up.alpha_max));
    bars[k++] = Arc(BarKind::kLowerRim, side, mm.lower_rim, lo.center, g.R,
                    0.5 * (lo.alpha_max - lo.alpha_min),
                    lo.ref_angle + 0.5 * (lo.alpha_min + lo.alpha_max));
  }
  return bars;
}

LegMassProperties ComputeLegMassProperties(const RobotDescription& robot, double theta_rad) {
  const auto bars = ComputeBarMasses(robot, theta_rad);
  LegMassProperties out;
  Vec2 moment = Vec2::Zero();
  for (const BarMass& b : bars) {
    out.mass_kg += b.mass_kg;
    moment += b.mass_kg * b.com_H;
  }
  out.com_H = moment / out.mass_kg;
  out.R_m = -out.com_H.y();
  for (const BarMass& b : bars) {
    out.I_c += b.Iyy() + b.mass_kg * (b.com_H - out.com_H).squaredNorm();
  }
  return out;
}

MassFits FitMassProperties(const RobotDescription& robot, int num_samples) {
  if (num_samples < 5) throw std::invalid_argument("FitMassProperties: num_samples must be >= 5");
  const double t0 = robot.theta_min, t1 = robot.theta_max;
  Eigen::MatrixXd A(num_samples, 5);
  Eigen::VectorXd yr(num_samples), yi(num_samples);
  for (int k = 0; k < num_samples; ++k) {
    const double t = t0 + (t1 - t0) * k / (num_samples - 1);
    const LegMassProperties mp = ComputeLegMassProperties(robot, t);
    for (int j = 0; j < 5; ++j) A(k, j) = std::pow(t, j);
    yr(k) = mp.R_m;
    yi(k) = mp.I_c;
  }
  // Column-pivoted QR: theta in [0.3, 2.8] rad keeps the Vandermonde matrix well conditioned.
  const auto qr = A.colPivHouseholderQr();
  const Eigen::VectorXd cr = qr.solve(yr), ci = qr.solve(yi);
  MassFits fits;
  for (int j = 0; j < 5; ++j) {
    fits.R_m.c[j] = cr(j);
    fits.I_c.c[j] = ci(j);
  }
  const int n_check = 4 * num_samples;
  for (int k = 0; k < n_check; ++k) {
    const double t = t0 + (t1 - t0) * k / (n_check - 1);
    const LegMassProperties mp = ComputeLegMassProperties(robot, t);
    fits.R_m_max_error = std::max(fits.R_m_max_error, std::abs(fits.R_m.Eval(t) - mp.R_m));
    fits.I_c_max_error = std::max(fits.I_c_max_error, std::abs(fits.I_c.Eval(t) - mp.I_c));
  }
  return fits;
}

}  // namespace legwheel
