// Legs at the theta0 stop: detection and contact fallbacks (stop_fallback.hpp).
#include "stop_fallback.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>

#include "ground_plane.hpp"

namespace legwheel {

TyrePoint LowestTyrePoint(const LinkageGeometry& linkage, const Eigen::Vector3d& p_BoH_B,
                          double theta, double beta, double r, double p) {
  // World up (0, 0, 1) in {B} is the third row of R_W'B: (-sp, cp sr, cp cr).
  const double sr = std::sin(r), cr = std::cos(r), sp = std::sin(p), cp = std::cos(p);
  return TyrePointAlongNormal(linkage, p_BoH_B, theta, beta,
                              Eigen::Vector3d(-sp, cp * sr, cp * cr));
}

JointRowActivity::JointRowActivity(int window_samples)
    : window_(std::min(std::max(1, window_samples), kMaxStopActivityWindowSamples)) {}

void JointRowActivity::Reset() {
  next_ = 0;
  filled_ = 0;
  sum_theta_.fill(0.0);
  sum_beta_.fill(0.0);
}

void JointRowActivity::Update(const VecQ& tau_hat) {
  const bool full = filled_ == window_;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    double& th = theta_[next_][leg];
    double& be = beta_[next_][leg];
    if (full) {
      sum_theta_[leg] -= th;
      sum_beta_[leg] -= be;
    }
    th = tau_hat[ThetaIndex(leg)];
    be = tau_hat[BetaIndex(leg)];
    sum_theta_[leg] += th;
    sum_beta_[leg] += be;
  }
  if (!full) ++filled_;
  if (++next_ == window_) {
    next_ = 0;
    // Once per window the sums are taken afresh: no rounding drift over long runs.
    for (int leg = 0; leg < kNumLegs; ++leg) {
      double st = 0.0, sb = 0.0;
      for (int i = 0; i < filled_; ++i) {
        st += theta_[i][leg];
        sb += beta_[i][leg];
      }
      sum_theta_[leg] = st;
      sum_beta_[leg] = sb;
    }
  }
}

void FindStopLegs(const LinkageGeometry& linkage, const DynamicsModel& model, const VecQ& q,
                  double stop_tol_rad, double on_stop_tol_rad, StopLegs* stop) {
  stop->any = false;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    stop->at_stop[leg] = q[ThetaIndex(leg)] <= model.theta0 + stop_tol_rad;
    stop->on_stop[leg] = q[ThetaIndex(leg)] <= model.theta0 + on_stop_tol_rad;
    stop->any = stop->any || stop->at_stop[leg];
  }
  if (!stop->any) return;
  for (int leg = 0; leg < kNumLegs; ++leg)
    stop->lowest[leg] = LowestTyrePoint(linkage, model.p_BoH_B[leg], q[ThetaIndex(leg)],
                                        q[BetaIndex(leg)], q[kIdxRoll], q[kIdxPitch]);
}

namespace {

// Body rows [F_x, F_z (world-aligned), roll, pitch] of a unit force along hip-frame x (col 0)
// and z (col 1) at p_H of `leg`, attitude sines and cosines.
Eigen::Matrix<double, 4, 2> BodyRowsOfLegForce(const DynamicsModel& model, int leg, const Vec2& p_H,
                                               double sr, double cr, double sp, double cp) {
  const Eigen::Vector3d& h = model.p_BoH_B[leg];
  const double x = h.x() + p_H.x(), y = h.y(), z = h.z() + p_H.y();
  Eigen::Matrix<double, 4, 2> A;
  A << cp, sp * cr, -sp, cp * cr, 0.0, y, cr * z + sr * y, -cr * x;
  return A;
}

// The joint rows of the legs legs[0..m) in the split: per leg, the beta row (the stop does not
// act on beta) and, for a leg held off the stop by its motors, the theta row; each row's
// measured generalized force (N m) and its scale (1/m; 0: the row is left out).
struct StopJointRows {
  std::array<double, kNumLegs> beta_scale{}, tau_beta{};
  std::array<double, kNumLegs> theta_scale{}, tau_theta{};
};

// Least squares for (F_x, F_z) (hip frame, N) of the legs legs[0..m): rows = the body rows
// `target` times row_scale, each leg's beta row (tau_beta = -z F_x + x F_z at its lowest tyre
// point) and theta row (tau_theta = dp/dtheta . F, where given) times their scales; a ridge of
// `ridge` times (1 + the diagonal) (min-norm where the legs are statically indeterminate).
Eigen::Matrix<double, 2 * kNumLegs, 1> SplitOverStopLegs(
    const DynamicsModel& model, const StopLegs& stop, const std::array<int, kNumLegs>& legs, int m,
    const Vec4& target, const Vec4& row_scale, const StopJointRows& rows, double ridge, double sr,
    double cr, double sp, double cp) {
  constexpr int kRows = 4 + 2 * kNumLegs;
  Eigen::Matrix<double, kRows, 2 * kNumLegs> A = Eigen::Matrix<double, kRows, 2 * kNumLegs>::Zero();
  Eigen::Matrix<double, kRows, 1> b = Eigen::Matrix<double, kRows, 1>::Zero();
  b.head<4>() = row_scale.cwiseProduct(target);
  for (int k = 0; k < m; ++k) {
    const RimPoint& rp = stop.lowest[legs[k]].rp;
    const Vec2& p = rp.p_H;
    A.block<4, 2>(0, 2 * k) =
        row_scale.asDiagonal() * BodyRowsOfLegForce(model, legs[k], p, sr, cr, sp, cp);
    A(4 + k, 2 * k) = -rows.beta_scale[k] * p.y();
    A(4 + k, 2 * k + 1) = rows.beta_scale[k] * p.x();
    b[4 + k] = rows.beta_scale[k] * rows.tau_beta[k];
    const int t = 4 + kNumLegs + k;
    A(t, 2 * k) = rows.theta_scale[k] * rp.J_eta(0, 0);
    A(t, 2 * k + 1) = rows.theta_scale[k] * rp.J_eta(1, 0);
    b[t] = rows.theta_scale[k] * rows.tau_theta[k];
  }
  Eigen::Matrix<double, 2 * kNumLegs, 2 * kNumLegs> N = A.transpose() * A;
  for (int i = 0; i < 2 * kNumLegs; ++i) N(i, i) += i < 2 * m ? ridge * (1.0 + N(i, i)) : 1.0;
  return N.ldlt().solve(A.transpose() * b);
}

}  // namespace

std::array<double, kNumLegs> StopLegVerticalForces(const DynamicsModel& model, const StopLegs& stop,
                                                   const VecQ& tau_hat, double roll_rad,
                                                   double pitch_rad, double theta_row_weight,
                                                   double bound_min_force_n) {
  std::array<double, kNumLegs> fz{};
  if (!stop.any) return fz;
  const double sr = std::sin(roll_rad), cr = std::cos(roll_rad), sp = std::sin(pitch_rad),
               cp = std::cos(pitch_rad);
  Vec4 target(tau_hat[kIdxX], tau_hat[kIdxZ], tau_hat[kIdxRoll], tau_hat[kIdxPitch]);
  std::array<int, kNumLegs> legs{};
  int m = 0;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const RimPoint& rp = stop.lowest[leg].rp;
    if (stop.at_stop[leg]) {
      legs[m++] = leg;
    } else if (std::abs(rp.J_eta.determinant()) > 1e-6) {
      const Vec2 f_H =
          rp.J_eta.transpose().inverse() * Vec2(tau_hat[ThetaIndex(leg)], tau_hat[BetaIndex(leg)]);
      target -= BodyRowsOfLegForce(model, leg, rp.p_H, sr, cr, sp, cp) * f_H;
    }
  }
  const double hx = std::max(0.05, std::abs(model.p_BoH_B[0].x()));
  const double hy = std::max(0.05, std::abs(model.p_BoH_B[0].y()));
  const Vec4 row_scale(1.0, 1.0, 1.0 / hy, 1.0 / hx);
  // A relative ridge: the beta rows see a tyre point's vertical force only through its small
  // fore-aft offset, which would let the noise of those rows drive the diagonal (twist) mode.
  constexpr double kRidge = 1e-3;
  StopJointRows rows;
  for (int k = 0; k < m; ++k) {
    const int leg = legs[k];
    rows.beta_scale[k] = 1.0 / std::max(0.05, stop.lowest[leg].rp.p_H.norm());
    rows.tau_beta[k] = tau_hat[BetaIndex(leg)];
    // Held off the stop by its motors: the theta row carries the leg's own load through
    // dp/dtheta (on the stop, the stop's reaction is in it too).
    if (!stop.on_stop[leg]) {
      rows.theta_scale[k] = theta_row_weight * rows.beta_scale[k];
      rows.tau_theta[k] = tau_hat[ThetaIndex(leg)];
    }
  }
  Eigen::Matrix<double, 2 * kNumLegs, 1> f =
      SplitOverStopLegs(model, stop, legs, m, target, row_scale, rows, kRidge, sr, cr, sp, cp);
  // On the stop, the theta row holds the motors' torque against the stop, a bound on the
  // load's (the stop adds the rest). Where that bound alone means a vertical load above
  // bound_min_force_n (the motors hold the leg off the stop and the load pressed it on) and
  // the split implies less, the leg is given that much (its row as an equality), once.
  bool bound_added = false;
  for (int k = 0; k < m && theta_row_weight > 0.0; ++k) {
    const int leg = legs[k];
    if (!stop.on_stop[leg]) continue;
    const Mat2& J = stop.lowest[leg].rp.J_eta;
    const double tau_theta = tau_hat[ThetaIndex(leg)];
    const bool bound_loads = J(1, 0) < 0.0 && tau_theta < bound_min_force_n * J(1, 0);
    if (bound_loads && J(0, 0) * f[2 * k] + J(1, 0) * f[2 * k + 1] > tau_theta) {
      rows.theta_scale[k] = theta_row_weight * rows.beta_scale[k];
      rows.tau_theta[k] = tau_theta;
      bound_added = true;
    }
  }
  if (bound_added)
    f = SplitOverStopLegs(model, stop, legs, m, target, row_scale, rows, kRidge, sr, cr, sp, cp);
  for (int k = 0; k < m; ++k) fz[legs[k]] = -sp * f[2 * k] + cp * cr * f[2 * k + 1];
  return fz;
}

std::array<bool, kNumLegs> StopStance(const DetectorConfig& config, const DynamicsModel& model,
                                      const StopLegs& stop, const VecQ& tau_hat, double roll_rad,
                                      double pitch_rad, const JointRowActivity& activity) {
  std::array<bool, kNumLegs> stance{};
  if (stop.any && config.mode == DetectorMode::kFinal && config.stop_weight_fraction > 0.0 &&
      tau_hat[kIdxZ] > config.stop_weight_fraction * model.m_total * model.gravity) {
    const std::array<double, kNumLegs> fz =
        StopLegVerticalForces(model, stop, tau_hat, roll_rad, pitch_rad,
                              config.stop_theta_row_weight, config.stop_min_force_n);
    double z_min = 1e300;
    for (int leg = 0; leg < kNumLegs; ++leg) z_min = std::min(z_min, stop.lowest[leg].z_W);
    const double cr = std::cos(roll_rad), sp = std::sin(pitch_rad), cp = std::cos(pitch_rad);
    for (int leg = 0; leg < kNumLegs; ++leg) {
      // Held by the motors just off the stop, with the theta row seeing the vertical force at
      // the lowest tyre point: the torque detector decides alone.
      const Vec2 dp_dtheta_H = stop.lowest[leg].rp.J_eta.col(0);
      const double dz_dtheta_W = -sp * dp_dtheta_H.x() + cp * cr * dp_dtheta_H.y();
      const bool torque_sees =
          !stop.on_stop[leg] && std::abs(dz_dtheta_W) >= config.stop_theta_row_min_m;
      // Rolling on the ground couples the wheel to it (traction, the PD loops' reaction), a
      // wheel in the air turns freely: its joint rows carry only the observer's noise. Resting
      // on the stop, the load itself pressed the leg there.
      // A share alone does not tell which diagonal carries (above the lowest level: a wheel on
      // a bump, or hanging beside one, as high as the bump; at it: the wheel of the other
      // diagonal just above the ground while the chassis balances on one diagonal).
      const double dz = stop.lowest[leg].z_W - z_min;
      const double act = activity.nm(leg);
      const bool lowest = config.stop_low_band_m > 0.0 && dz <= config.stop_low_band_m;
      const bool loaded = fz[leg] > config.stop_min_force_n && dz <= config.stop_height_band_m &&
                          (stop.on_stop[leg] || act >= config.stop_activity_min_nm);
      // At the lowest level (loaded, or lightly: the third wheel of a tripod, a few N): some
      // share and moving joint rows, less of them than above it.
      const bool light =
          lowest && fz[leg] > 0.0 && (stop.on_stop[leg] || act >= config.stop_low_activity_min_nm);
      stance[leg] = stop.at_stop[leg] && !torque_sees && (loaded || light);
    }
  }
  return stance;
}

bool AssignStopContacts(const DynamicsModel& model, const LocalisationConfig& config,
                        double roll_rad, double pitch_rad, const StopLegs& stop, const Vec4& w_body,
                        ContactEstimate* out) {
  const double sr = std::sin(roll_rad), cr = std::cos(roll_rad), sp = std::sin(pitch_rad),
               cp = std::cos(pitch_rad);
  std::array<int, kNumLegs> legs{};
  int m = 0;
  Vec4 target = w_body;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const LegEstimate& le = out->legs[leg];
    if (le.state != ContactState::kStance) continue;
    if (stop.at_stop[leg]) {
      legs[m++] = leg;
    } else if (le.segment != RimSegment::kNone) {
      target -= BodyRowsOfLegForce(model, leg, Vec2(le.p_contact_H[0], le.p_contact_H[1]), sr, cr,
                                   sp, cp) *
                Vec2(le.f_contact_H[0], le.f_contact_H[1]);
    }
  }
  if (m == 0) return false;
  const double s_roll = std::sqrt(config.roll_torque_weight);
  const double sw = std::sqrt(config.pitch_torque_weight);  // beta: about y too
  const Vec4 row_scale(1.0, 1.0, s_roll, sw);
  StopJointRows rows;
  for (int k = 0; k < m; ++k) {
    rows.beta_scale[k] = sw;
    rows.tau_beta[k] = out->legs[legs[k]].tau_beta_nm;
  }
  const Eigen::Matrix<double, 2 * kNumLegs, 1> f =
      SplitOverStopLegs(model, stop, legs, m, target, row_scale, rows, 1e-9, sr, cr, sp, cp);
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
