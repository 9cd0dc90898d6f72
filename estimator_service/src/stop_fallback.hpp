// Legs at the theta0 mechanical stop (wheel mode), internal to the estimator. The stop reacts
// the theta row of the ground force and the rim's normal force passes through the hip, so the
// motor torques say little about the contact there. Two fallbacks use the leg geometry
// instead (DetectorConfig::stop_weight_fraction, LocalisationConfig::stop_point_from_geometry):
//  - detection: a leg at the stop is held in stance when the body carries the weight, its
//    share of the body wrench (StopLegVerticalForces) is a load and its lowest tyre point is
//    near the plane of the others (StopStance);
//  - localisation: its contact point is that lowest tyre point and the forces of all such
//    legs a least-squares split of the body wrench (AssignStopContacts).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>

#include "legwheel/estimator/dynamics.hpp"
#include "legwheel/estimator/estimator.hpp"
#include "legwheel/rim.hpp"

namespace legwheel {

/// A leg's tyre point lowest in {W'} (world-aligned, from the estimated roll/pitch): the rim
/// point nearest a far point straight below the hip (ProjectOntoRim; TyrePointAlongNormal of
/// ground_plane.hpp with the world's up direction).
struct TyrePoint {
  RimSegment segment = RimSegment::kNone;
  double alpha_rad = 0.0;
  RimPoint rp;       ///< the point in the hip frame (position, normal, Jacobians)
  double z_W = 0.0;  ///< its height relative to the body COM, world-aligned, m
};

/// The lowest tyre point of the leg with hip p_BoH_B ({B}, m) at (theta, beta) and attitude
/// (roll r, pitch p), rad. No allocation.
TyrePoint LowestTyrePoint(const LinkageGeometry& linkage, const Eigen::Vector3d& p_BoH_B,
                          double theta, double beta, double r, double p);

/// Joint-row activity of every leg: the norm of its (theta, beta) rows of the detector
/// channel's tau_hat, each row first averaged with its sign over the last `window` samples
/// (a moving average), N m. A wheel in the air turns freely and its rows carry only the
/// observer's zero-mean noise, which the signed average takes out (a low-pass of the norm
/// keeps the noise's mean magnitude: 0.3-0.4 N m on wheel_obstacles); on the ground, even
/// under a few newtons, rolling couples it to the ground with a steady sign (the load pushes
/// theta towards the stop, traction turns beta). After a lift-off the average is free of the
/// load after one window (a first-order low-pass of the same noise decays over several).
class JointRowActivity {
 public:
  JointRowActivity() = default;
  /// Needs 1 <= window_samples <= kMaxStopActivityWindowSamples. Starts at 0 for every leg.
  explicit JointRowActivity(int window_samples);
  /// Back to 0 for every leg (an empty window).
  void Reset();
  /// Reads the theta and beta rows of tau_hat (N m), one sample. No allocation.
  void Update(const VecQ& tau_hat);
  /// Returns the activity of `leg` (0-3): |(average tau_theta, average tau_beta)| over the
  /// window (over the samples seen, while fewer), N m.
  double nm(int leg) const {
    const int n = std::max(1, filled_);
    return std::hypot(sum_theta_[leg], sum_beta_[leg]) / n;
  }

 private:
  int window_ = 1, next_ = 0, filled_ = 0;
  std::array<double, kNumLegs> sum_theta_{}, sum_beta_{};
  // Ring buffers of the rows: [sample][leg].
  std::array<std::array<double, kNumLegs>, kMaxStopActivityWindowSamples> theta_{}, beta_{};
};

/// Which legs sit at the theta0 stop, and (only when any does) every leg's lowest tyre point.
struct StopLegs {
  std::array<bool, kNumLegs> at_stop{};
  std::array<bool, kNumLegs> on_stop{};  ///< resting on it, not held just off it by the motors
  bool any = false;
  std::array<TyrePoint, kNumLegs> lowest;  ///< by leg; valid only when `any`
};

/// Reads q (theta, beta of every leg; roll, pitch), rad; stop_tol_rad: a leg with theta <=
/// theta0 + stop_tol_rad is at the stop; on_stop_tol_rad (<= stop_tol_rad): rests on it.
/// Writes *stop. No allocation.
void FindStopLegs(const LinkageGeometry& linkage, const DynamicsModel& model, const VecQ& q,
                  double stop_tol_rad, double on_stop_tol_rad, StopLegs* stop);

/// Vertical ground force (world-aligned, N) of every leg at the stop, from the body rows of
/// tau_hat (F_x, F_z N, roll, pitch N m) less the ground forces of the legs off the stop (each
/// from its own theta and beta rows at its lowest tyre point, F_H = J_eta^-T tau), split over
/// the stop legs by least squares together with their beta rows (the stop does not act on
/// beta). Rows in N: torques divided by the hips' half spread (roll: |y|, pitch: |x|), beta
/// rows by the tyre point's distance from the hip. Min-norm where the split is statically
/// indeterminate: four legs carrying the robot on one diagonal look like four equal loads,
/// while a pair of legs off the ground (front, hind, one side) is seen. 0 for legs off the
/// stop and when no leg is at the stop. A stop leg held off the stop by its motors (not
/// on_stop) adds its theta row (tau_theta = dp/dtheta . F at its lowest tyre point, the PD
/// loop's reaction to the leg's own load) with theta_row_weight (0: left out) times its beta
/// row's scale: where dp/dtheta has a vertical part it tells a loaded leg from one in the air
/// that the body rows alone cannot (the diagonal mode). On the stop the theta row is a bound
/// (the stop adds to the motors' torque): where it alone means a vertical load above
/// bound_min_force_n (N) and the split gives less, the row is added as an equality and the
/// split solved again. Attitude roll_rad, pitch_rad. No allocation.
std::array<double, kNumLegs> StopLegVerticalForces(const DynamicsModel& model, const StopLegs& stop,
                                                   const VecQ& tau_hat, double roll_rad,
                                                   double pitch_rad, double theta_row_weight,
                                                   double bound_min_force_n);

/// Wheel-mode fallback of the final detector: per leg, true when the leg is at the stop (but
/// not held just off it by its motors, above stop_on_tol_rad, where the theta row sees the
/// vertical force at the lowest tyre point, |dz_W/dtheta| >= stop_theta_row_min_m: there the
/// torque detector decides alone), the body rows' vertical force tau_hat[kIdxZ] (N) exceeds
/// stop_weight_fraction * m_total g, and either
///  - loaded: its share of the body wrench (StopLegVerticalForces) exceeds stop_min_force_n,
///    its lowest tyre point is within stop_height_band_m of the lowest of all legs and the leg
///    rests on the stop or its joint-row activity (N m) is at least stop_activity_min_nm; or
///  - at the lowest level (lowest tyre point within stop_low_band_m > 0 of the lowest of all
///    legs): its share is positive and the leg rests on the stop or its activity is at least
///    stop_low_activity_min_nm.
/// All false when the fallback is off (paper detector, stop_weight_fraction = 0) or no leg is
/// at the stop.
std::array<bool, kNumLegs> StopStance(const DetectorConfig& config, const DynamicsModel& model,
                                      const StopLegs& stop, const VecQ& tau_hat, double roll_rad,
                                      double pitch_rad, const JointRowActivity& activity);

/// Contacts of the stance legs at the stop (stop_point_from_geometry): point = the lowest
/// tyre point; forces = least squares of the body rows w_body (4: F_x, F_z N, roll, pitch N m)
/// left by the other stance legs' localised forces in *out, weighted diag(1, 1, w_roll,
/// w_pitch), plus each stop leg's beta row (tau_beta = -z F_x + x F_z in the hip frame, a
/// torque about y like pitch: weight w_pitch; the stop does not act on beta); min-norm where
/// the legs are statically indeterminate. Reads out->legs (state, contact outputs,
/// tau_beta_nm) and the attitude (roll, pitch, rad); writes the stop legs' segment, alpha,
/// p_contact_H, p_contact_B and f_contact_H. Returns true if any leg was assigned.
bool AssignStopContacts(const DynamicsModel& model, const LocalisationConfig& config,
                        double roll_rad, double pitch_rad, const StopLegs& stop, const Vec4& w_body,
                        ContactEstimate* out);

}  // namespace legwheel
