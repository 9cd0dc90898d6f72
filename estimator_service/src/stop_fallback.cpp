// Legs at the theta0 stop: detection and contact fallbacks (stop_fallback.hpp).
#include "stop_fallback.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

namespace legwheel {

TyrePoint LowestTyrePoint(const LinkageGeometry& linkage, const Eigen::Vector3d& p_BoH_B,
                          double theta, double beta, double r, double p) {
  const double sr = std::sin(r), cr = std::cos(r), sp = std::sin(p), cp = std::cos(p);
  // World down (0, 0, -1) in {B} is -(third row of R_W'B) = (sp, -cp sr, -cp cr); the hip
  // frame's (x, z) are the body's x and z.
  Vec2 down(sp, -cp * cr);
  const double n = down.norm();
  down = n > 1e-9 ? Vec2(down / n) : Vec2(0.0, -1.0);
  const RimGeometry geom = ComputeRimGeometry(linkage, theta);
  const RimProjection pr = ProjectOntoRim(geom, beta, Vec2(10.0 * down));
  TyrePoint tp;
  tp.segment = pr.segment;
  tp.alpha_rad = pr.alpha_rad;
  tp.rp = EvaluateRimPoint(geom, pr.segment, pr.alpha_rad, beta);
  const Eigen::Vector3d& h = p_BoH_B;
  const double cx = h.x() + tp.rp.p_H.x(), cy = h.y(), cz = h.z() + tp.rp.p_H.y();
  tp.z_W = -sp * cx + cp * (sr * cy + cr * cz);
  return tp;
}

void FindStopLegs(const LinkageGeometry& linkage, const DynamicsModel& model, const VecQ& q,
                  double stop_tol_rad, StopLegs* stop) {
  stop->any = false;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    stop->at_stop[leg] = q[ThetaIndex(leg)] <= model.theta0 + stop_tol_rad;
    stop->any = stop->any || stop->at_stop[leg];
  }
  if (!stop->any) return;
  for (int leg = 0; leg < kNumLegs; ++leg)
    stop->lowest[leg] = LowestTyrePoint(linkage, model.p_BoH_B[leg], q[ThetaIndex(leg)],
                                        q[BetaIndex(leg)], q[kIdxRoll], q[kIdxPitch]);
}

std::array<bool, kNumLegs> StopStance(const DetectorConfig& config, const DynamicsModel& model,
                                      const StopLegs& stop, double f_z_body_n) {
  std::array<bool, kNumLegs> stance{};
  if (stop.any && config.mode == DetectorMode::kFinal && config.stop_weight_fraction > 0.0 &&
      f_z_body_n > config.stop_weight_fraction * model.m_total * model.gravity) {
    double z_min = 1e300;
    for (int leg = 0; leg < kNumLegs; ++leg) z_min = std::min(z_min, stop.lowest[leg].z_W);
    for (int leg = 0; leg < kNumLegs; ++leg)
      stance[leg] = stop.at_stop[leg] && stop.lowest[leg].z_W - z_min <= config.stop_height_band_m;
  }
  return stance;
}

bool AssignStopContacts(const DynamicsModel& model, const LocalisationConfig& config,
                        double roll_rad, double pitch_rad, const StopLegs& stop, const Vec4& w_body,
                        ContactEstimate* out) {
  const double sr = std::sin(roll_rad), cr = std::cos(roll_rad), sp = std::sin(pitch_rad),
               cp = std::cos(pitch_rad);
  // Unscaled base rows of a unit force along hip-frame x (col 0) and z (col 1) at p_H.
  auto wrench_map = [&](int leg, const Vec2& p_H) {
    const Eigen::Vector3d& h = model.p_BoH_B[leg];
    const double x = h.x() + p_H.x(), y = h.y(), z = h.z() + p_H.y();
    Eigen::Matrix<double, 4, 2> A;
    A << cp, sp * cr, -sp, cp * cr, 0.0, y, cr * z + sr * y, -cr * x;
    return A;
  };
  std::array<int, kNumLegs> legs{};
  int m = 0;
  Vec4 target = w_body;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const LegEstimate& le = out->legs[leg];
    if (le.state != ContactState::kStance) continue;
    if (stop.at_stop[leg]) {
      legs[m++] = leg;
    } else if (le.segment != RimSegment::kNone) {
      target -= wrench_map(leg, Vec2(le.p_contact_H[0], le.p_contact_H[1])) *
                Vec2(le.f_contact_H[0], le.f_contact_H[1]);
    }
  }
  if (m == 0) return false;
  const double s_roll = std::sqrt(config.roll_torque_weight);
  const double sw = std::sqrt(config.pitch_torque_weight);  // beta: about y too
  const Vec4 row_scale(1.0, 1.0, s_roll, sw);
  // Rows: 4 base rows, then one beta row per stop leg; unknowns (F_x, F_z) per stop leg.
  Eigen::Matrix<double, 4 + kNumLegs, 2 * kNumLegs> A =
      Eigen::Matrix<double, 4 + kNumLegs, 2 * kNumLegs>::Zero();
  Eigen::Matrix<double, 4 + kNumLegs, 1> b = Eigen::Matrix<double, 4 + kNumLegs, 1>::Zero();
  b.head<4>() = row_scale.cwiseProduct(target);
  for (int k = 0; k < m; ++k) {
    const Vec2& p = stop.lowest[legs[k]].rp.p_H;
    A.block<4, 2>(0, 2 * k) = row_scale.asDiagonal() * wrench_map(legs[k], p);
    A(4 + k, 2 * k) = -sw * p.y();
    A(4 + k, 2 * k + 1) = sw * p.x();
    b[4 + k] = sw * out->legs[legs[k]].tau_beta_nm;
  }
  Eigen::Matrix<double, 2 * kNumLegs, 2 * kNumLegs> N = A.transpose() * A;
  for (int i = 0; i < 2 * kNumLegs; ++i) N(i, i) += i < 2 * m ? 1e-9 * (1.0 + N(i, i)) : 1.0;
  const Eigen::Matrix<double, 2 * kNumLegs, 1> f = N.ldlt().solve(A.transpose() * b);
  for (int k = 0; k < m; ++k) {
    const int leg = legs[k];
    const TyrePoint& tp = stop.lowest[leg];
    LegEstimate& le = out->legs[leg];
    le.segment = tp.segment;
    le.alpha_rad = tp.alpha_rad;
    le.p_contact_H = {tp.rp.p_H.x(), tp.rp.p_H.y()};
    const Eigen::Vector3d p_B =
        model.p_BoH_B[leg] + Eigen::Vector3d(tp.rp.p_H.x(), 0.0, tp.rp.p_H.y());
    le.p_contact_B = {p_B.x(), p_B.y(), p_B.z()};
    le.f_contact_H = {f[2 * k], f[2 * k + 1]};
  }
  return true;
}

}  // namespace legwheel
