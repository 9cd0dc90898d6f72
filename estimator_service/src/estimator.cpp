// The estimator pipeline per 1 kHz sample (estimator_math.md), one stage function each, in
// the paper's order (Step reads as the list):
//   1. CheckInput: ValidateSample (NaN/inf/out of range -> RejectSample: kEstimateBadInput,
//      state kept), stamp gaps -> reset
//   2. UpdateAttitude: roll/pitch from q_WB (ZYX, yaw dropped), complementary-filtered with
//      the gyro; roll/pitch rates from the gyro (Euler-rate kinematics)
//   3. UpdateVelocities: encoder angles -> (theta, beta) -> steady-state Kalman filter ->
//      angles and rates
//   4. ComputeModelTerms: simplified model M(q), dT_r/dq (qd_x = qd_z = 0), g(q), S^T tau
//   5. UpdateObservers: accelerometer formulation of the GMO (estimator_math.md sec. 3): the
//      base's linear velocity is never needed. p~ = M [0, 0, qd_r], h~ = dT_r/dq - g + S^T tau
//      - M[:, t] a, a = R_W'B f_B - g e_z (IMU at the body COM), then the discrete GMO (eq. 11)
//   6. DetectContacts: per-leg wrench -> detector (paper eq. 12 or the HMM), wheel-mode
//      fallback at the theta0 stop
//   6a. UpdateStillWindow: the stillness prior's window of angles and gyro (still_window.hpp)
//   6b. UpdateGround: one leg's tyre point lowest along the ground normal; the ground plane
//      through the stance legs' points (ground_plane.hpp); then the payload estimate
//   7. Localise: stance legs -> localisation (eqs. 13-18), fast exact grid search + refinement
#include "legwheel/estimator/estimator.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>

#include "attitude_filter.hpp"
#include "ground_plane.hpp"
#include "legwheel/estimator/adaptation.hpp"
#include "legwheel/estimator/detector.hpp"
#include "legwheel/estimator/dynamics.hpp"
#include "legwheel/estimator/localisation.hpp"
#include "legwheel/estimator/observer.hpp"
#include "legwheel/linkage.hpp"
#include "still_window.hpp"
#include "stop_fallback.hpp"

namespace legwheel {
namespace {

using Clock = std::chrono::steady_clock;

/// Cut-off of the detector channel, rad/s (detector_cutoff_hz, or cutoff_hz when 0).
double DetectorLambdaRadps(const ObserverConfig& c) {
  return 2.0 * M_PI * (c.detector_cutoff_hz > 0.0 ? c.detector_cutoff_hz : c.cutoff_hz);
}

/// The limits every sample is validated against: the config's, with the robot's theta range
/// (joint limits widened by 5 deg: encoder noise and the stops' compliance).
SampleLimits EstimatorSampleLimits(const RobotDescription& robot, const InputLimits& limits) {
  const double margin_rad = 5.0 * M_PI / 180.0;
  SampleLimits s = limits;
  s.theta0_rad = robot.linkage.theta0;
  s.theta_min_rad = robot.theta_min - margin_rad;
  s.theta_max_rad = robot.theta_max + margin_rad;
  return s;
}

/// Writes the answered sample's seq, stamp and robot id, the status and the compute time
/// since t0 (us) into *out.
void FinishEstimate(const SensorSample& s, uint32_t status, Clock::time_point t0,
                    ContactEstimate* out) {
  out->seq = s.seq;
  out->stamp_s = s.stamp_s;
  out->robot_id = s.robot_id;
  out->status = status;
  out->compute_time_us = std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
}

}  // namespace

struct Estimator::Impl {
  Impl(const RobotDescription& r, const EstimatorConfig& c)
      : robot(r),
        config(c),
        sample_limits(EstimatorSampleLimits(r, c.limits)),
        model(MakeDynamicsModel(r)),
        attitude(c.attitude.time_constant_s, c.sample_period_s),
        lambda_det(DetectorLambdaRadps(c.observer)),
        observer(2.0 * M_PI * c.observer.cutoff_hz, c.sample_period_s),
        det_observer(lambda_det, c.sample_period_s),
        localiser(r, model, c.localisation),
        localiser_light(r, model, c.localisation) {
    // theta and beta are half-sums of two encoders: their noise is sigma / sqrt(2).
    gains = MakeVelocityFilterGains(c.velocity.encoder_noise_rad / std::sqrt(2.0),
                                    c.velocity.accel_noise_radps2, c.sample_period_s);
    for (auto& d : detectors) d = LegContactDetector(c.detector, c.sample_period_s, lambda_det);
    const double lambda = 2.0 * M_PI * c.observer.cutoff_hz;
    warmup_samples =
        static_cast<long>(std::ceil(c.observer.warmup_time_constants / lambda / c.sample_period_s));
    stop_tol_rad = c.detector.stop_theta_tol_rad;
    still =
        StillWindow(c.localisation, c.sample_period_s, model.p_BoH_B, r.linkage.R + r.linkage.r);
    stop_activity = JointRowActivity(static_cast<int>(
        std::max(1L, std::lround(c.detector.stop_activity_window_s / c.sample_period_s))));
    // Online adaptation (adaptation.hpp): the final detector's pipeline only.
    const AdaptationConfig& a = c.adaptation;
    adapt = a.enabled && c.detector.mode == DetectorMode::kFinal;
    noise_est = EncoderNoiseEstimator(c.velocity.encoder_noise_rad, a.noise_time_constant_s,
                                      c.sample_period_s);
    gain_schedule =
        VelocityGainSchedule(c.velocity.encoder_noise_rad / std::sqrt(2.0),
                             c.velocity.accel_noise_radps2, c.sample_period_s, a.noise_max_scale);
    payload_est = PayloadEstimator(a, model.m_total, c.sample_period_s);
    ground = GroundPlaneEstimator(c.localisation.ground_time_constant_s,
                                  kGroundDecimation * c.sample_period_s, kMaxGroundSlopeRad);
    Reset();
  }

  void Reset() {
    observer.Reset();
    det_observer.Reset();
    for (auto& f : leg_filters) f = AngleRateFilter{};
    for (auto& d : detectors) d.Reset();
    attitude.Reset();
    noise_est.Reset();
    payload_est.Reset();
    ground.Reset();
    stop_activity.Reset();
    ground_tick = 0;
    ground_leg = 0;
    for (auto& p : ground_p_W) p.setZero();
    leg_fz_W.fill(0.0);
    still.Reset();
    noise_s = 1.0;
    samples = 0;
    have_prev_stamp = false;
    reset_pending = true;
    last = ContactEstimate{};
    for (auto& l : last.legs) l = LegEstimate{};
  }

  uint32_t Step(const SensorSample& s, ContactEstimate* out) {
    const auto t0 = Clock::now();
    uint32_t status = kEstimateOk;
    if (!CheckInput(s, &status)) return RejectSample(s, t0, out);
    UpdateAttitude(s);
    UpdateVelocities(s);
    ComputeModelTerms(s);
    status |= UpdateObservers(s, out);
    DetectContacts(out);
    UpdateStillWindow(s, out);
    const int ground_updated = UpdateGround();
    if (adapt && samples > warmup_samples) UpdatePayload(ground_updated, out);
    status |= Localise(out);
    FinishEstimate(s, status, t0, out);
    last = *out;
    return status;
  }

  /// Stage 1. Reads s (every field, ValidateSample against sample_limits) and the previous
  /// stamp. Returns false for a rejected sample, the state untouched. Otherwise a stamp jump
  /// beyond limits.max_stamp_gap_s (or backwards) resets every filter (Reset); writes the
  /// stamp and sets kEstimateReset in *status on the first sample after a reset.
  bool CheckInput(const SensorSample& s, uint32_t* status) {
    if (!ValidateSample(s, sample_limits).ok) return false;
    if (have_prev_stamp) {
      const double gap = s.stamp_s - prev_stamp;
      if (gap > config.limits.max_stamp_gap_s || gap < -1e-9) Reset();
    }
    if (reset_pending) {
      *status |= kEstimateReset;
      reset_pending = false;
    }
    prev_stamp = s.stamp_s;
    have_prev_stamp = true;
    return true;
  }

  /// Stage 1, a rejected sample. Reads last (the last good estimate); writes *out = last with
  /// the sample's seq, stamp and robot id and status | kEstimateBadInput. Returns that status.
  uint32_t RejectSample(const SensorSample& s, Clock::time_point t0, ContactEstimate* out) {
    *out = last;
    const uint32_t status = last.status | kEstimateBadInput;
    FinishEstimate(s, status, t0, out);
    return status;
  }

  /// Stage 2. Reads s.q_WB, s.gyro_B; writes the attitude filter, then q[roll, pitch] (rad)
  /// and qd[roll, pitch] (rad/s) after zeroing q and qd.
  void UpdateAttitude(const SensorSample& s) {
    attitude.Update(s.q_WB, s.gyro_B);
    q = VecQ::Zero();
    qd = VecQ::Zero();
    q[kIdxRoll] = attitude.roll_rad();
    q[kIdxPitch] = attitude.pitch_rad();
    qd[kIdxRoll] = attitude.euler_rates().x();
    qd[kIdxPitch] = attitude.euler_rates().y();
  }

  /// Stage 3. Reads s.motor_angle_rad; writes leg_filters, then q[theta_i, beta_i] (theta
  /// clamped to the joint limits, rad) and qd[theta_i, beta_i] (rad/s). q[x, z], qd[x, z]
  /// stay 0: the observer never needs the base translation or its velocity.
  void UpdateVelocities(const SensorSample& s) {
    // Adaptation: encoder noise scale s >= 1 (1 at nominal noise) for the velocity filter and
    // the final detector's thresholds.
    noise_s = 1.0;
    if (adapt) {
      noise_est.Update(s.motor_angle_rad);
      const AdaptationConfig& a = config.adaptation;
      noise_s = std::min(a.noise_max_scale, std::max(1.0, noise_est.scale() / a.noise_dead_band));
    }
    const VelocityFilterGains& vgains =
        adapt && config.adaptation.schedule_velocity_filter ? gain_schedule.At(noise_s) : gains;
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const LegAngles a =
          ToLegAngles({s.motor_angle_rad[2 * leg], s.motor_angle_rad[2 * leg + 1]}, model.theta0);
      AngleRateFilter& ft = leg_filters[2 * leg];
      AngleRateFilter& fb = leg_filters[2 * leg + 1];
      ft.Update(vgains, a.theta_rad);
      fb.Update(vgains, a.beta_rad);
      q[ThetaIndex(leg)] = std::min(std::max(ft.angle, model.theta_min), model.theta_max);
      q[BetaIndex(leg)] = fb.angle;
      qd[ThetaIndex(leg)] = ft.rate;
      qd[BetaIndex(leg)] = fb.rate;
    }
  }

  /// Stage 4. Reads q, qd, s.motor_torque_nm; writes M (mass matrix), dT (dT/dq at qd, with
  /// qd_x = qd_z = 0), g (gravity vector), tau (S^T tau, motor torques on the leg rows).
  void ComputeModelTerms(const SensorSample& s) {
    ComputeMassMatrix(model, q, &M);
    KineticEnergyGradient(model, q, qd, &dT);
    GravityVector(model, q, &g);
    MotorGeneralizedForces(s.motor_torque_nm, &tau);
  }

  /// Stage 5. Reads s.accel_B (specific force in {B}), the attitude, M, qd, dT, g, tau; writes
  /// p, h, both observers (observer.tau_hat(): localisation channel, det_observer.tau_hat():
  /// detector channel), samples and out->w_body (the body rows of tau_hat). Returns
  /// kEstimateWarmUp while within the warm-up.
  uint32_t UpdateObservers(const SensorSample& s, ContactEstimate* out) {
    const Eigen::Matrix3d R = BaseRotation(attitude.roll_rad(), attitude.pitch_rad());
    const Eigen::Vector3d f_W = R * Eigen::Vector3d(s.accel_B[0], s.accel_B[1], s.accel_B[2]);
    const double ax = f_W.x(), az = f_W.z() - model.gravity;
    p.noalias() = M * qd;
    h = dT - g + tau - M.col(kIdxX) * ax - M.col(kIdxZ) * az;
    fz_W = f_W.z();
    if (adapt && payload_est.delta_mass_kg() != 0.0) {
      // Estimated payload dm on the body: M_tt = (m_total + dm) I and its weight (the
      // translation rows' -m f gain -dm f); spread like the body, its roll and pitch inertia
      // grow as I_body (m_body + dm) / m_body (the small roll-pitch coupling of M left as is).
      const double dm = payload_est.delta_mass_kg();
      h[kIdxX] -= dm * ax;
      h[kIdxZ] -= dm * (az + model.gravity);
      const double k = config.adaptation.payload_inertia_fraction * dm / model.m_body;
      p[kIdxRoll] += k * model.I_body.x() * qd[kIdxRoll];
      p[kIdxPitch] += k * model.I_body.y() * qd[kIdxPitch];
    }
    const VecQ& tau_hat = observer.Update(p, h);
    det_observer.Update(p, h);
    for (int i = 0; i < 4; ++i) out->w_body[i] = tau_hat[i];
    ++samples;
    return samples <= warmup_samples ? kEstimateWarmUp : kEstimateOk;
  }

  /// Stage 6. Reads q (theta, beta), both observers' tau_hat; writes stop (legs at the theta0
  /// stop), paper_score (per leg, eq. 12 score on the localisation channel), the detectors,
  /// and per leg out->legs: tau_beta_nm, f_theta_nm, f_rm_n, f_rm_valid, state,
  /// stance_probability. Paper detector (eq. 12): the paper's observer channel (cutoff_hz) and
  /// thresholds. Final detector: the detector channel (detector_cutoff_hz, the same observer
  /// when 0), lag-compensated and normalised by its own thresholds
  /// (LegContactDetector::FinalScore), then the wheel-mode fallback (StopStance).
  void DetectContacts(ContactEstimate* out) {
    const VecQ& tau_hat = observer.tau_hat();
    const VecQ& tau_det = det_observer.tau_hat();
    FindStopLegs(robot.linkage, model, q, stop_tol_rad, config.detector.stop_on_tol_rad, &stop);
    const double thr_scale =
        noise_s > 1.0 ? std::pow(noise_s, config.adaptation.threshold_exponent) : 1.0;
    stop_activity.Update(tau_det);
    const std::array<bool, kNumLegs> stop_stance =
        StopStance(config.detector, model, stop, tau_det, q[kIdxRoll], q[kIdxPitch], stop_activity);
    for (int leg = 0; leg < kNumLegs; ++leg) {
      LegEstimate& le = out->legs[leg];
      le.tau_beta_nm = tau_hat[BetaIndex(leg)];
      le.f_theta_nm = tau_hat[ThetaIndex(leg)];
      bool valid = false;
      const double drm = model.dR_m.Eval(q[ThetaIndex(leg)]);
      const double F = DetectorForce(le.f_theta_nm, drm, config.detector.min_drm_dtheta_m, &valid);
      le.f_rm_valid = valid;
      le.f_rm_n = valid ? F : 0.0;
      bool valid_det = false;
      const double F_det = DetectorForce(tau_det[ThetaIndex(leg)], drm,
                                         config.detector.min_drm_dtheta_m, &valid_det);
      paper_score[leg] = DetectorScore(config.detector, le.tau_beta_nm, F);
      // Final thresholds scaled with the noise (adaptation.threshold_exponent).
      const double s_final =
          detectors[leg].FinalScore(tau_det[BetaIndex(leg)] / thr_scale, F_det / thr_scale);
      double prob = 0.0;
      bool st = detectors[leg].Update(paper_score[leg], s_final, config.detector.mode,
                                      stop.at_stop[leg], &prob);
      if (stop_stance[leg] && !st) {
        st = true;
        prob = 1.0;  // held by the wheel-mode fallback, not by the HMM
      }
      le.state = st ? ContactState::kStance : ContactState::kSwing;
      le.stance_probability = prob;
    }
  }

  /// Stage 7. Reads out->legs (state, wrench), paper_score, stop, q, the attitude and
  /// observer.tau_hat() (body rows); writes the localisers and per leg out->legs: segment,
  /// alpha_rad, p_contact_H, p_contact_B, f_contact_H (cleared, then set for detected stance
  /// legs only), and out->residual. Returns kEstimateNotLocalised when there was nothing to
  /// localise, localisation is off, or a solve failed.
  uint32_t Localise(ContactEstimate* out) {
    // Localisation sets. `loaded`: the legs whose wrench on the localisation channel passes
    // the paper thresholds (paper score > 1); they are solved alone, because a detected
    // stance leg with little load on the 30 Hz channel (just after a touchdown the 55 Hz
    // channel saw first, or held by the HMM) adds freedom that absorbs the body rows and
    // biases the loaded legs' points (trot RMS 8 -> 14 mm when localised together). Detected
    // stance legs outside `loaded` get their points from a second solve of those legs alone
    // against the body wrench the loaded legs' solution leaves (own Localiser: its continuity
    // state stays separate; a joint solve of loaded + light legs gave the same RMS within 0.1
    // mm and cost up to 4x more). Points are output only for detected stance legs.
    int num_stance = 0, num_light = 0;
    for (int leg = 0; leg < kNumLegs; ++leg) {
      LegEstimate& le = out->legs[leg];
      le.segment = RimSegment::kNone;
      le.alpha_rad = 0.0;
      le.p_contact_H = {0.0, 0.0};
      le.p_contact_B = {0.0, 0.0, 0.0};
      le.f_contact_H = {0.0, 0.0};
      const bool st = le.state == ContactState::kStance;
      loc_output[leg] = st;
      StanceLegInput in{leg, q[ThetaIndex(leg)], q[BetaIndex(leg)], le.f_theta_nm, le.tau_beta_nm};
      if (st) still.Input(leg, noise_s, &in);
      if (paper_score[leg] > 1.0) {
        stance[num_stance++] = in;
      } else if (st) {
        light[num_light++] = in;
      }
    }
    still.ForgetContacts();  // remembered again by Output for the legs localised now
    out->residual = 0.0;
    const Vec4 w_body = observer.tau_hat().head<4>();
    const double roll = attitude.roll_rad(), pitch = attitude.pitch_rad();
    localiser.SetGroundNormal(ground.normal_W());
    localiser_light.SetGroundNormal(ground.normal_W());
    // Every leg to localise at the theta0 stop (wheel mode): their torques cannot place the
    // contacts; the geometric assignment gives all of them, no torque search.
    bool geometric_only = config.localisation.stop_point_from_geometry && stop.any;
    for (int k = 0; k < num_stance && geometric_only; ++k)
      geometric_only = stop.at_stop[stance[k].leg];
    for (int k = 0; k < num_light && geometric_only; ++k)
      geometric_only = stop.at_stop[light[k].leg];
    if (!config.localisation.enabled || num_stance + num_light == 0) {
      return kEstimateNotLocalised;
    }
    if (geometric_only) {
      return AssignStopContacts(model, config.localisation, roll, pitch, stop, w_body, out)
                 ? kEstimateOk
                 : kEstimateNotLocalised;
    }
    bool ok = true;
    if (num_stance > 0) {
      ok = localiser.Solve(stance.data(), num_stance, w_body, roll, pitch,
                           config.localisation.search, &loc);
      if (ok) {
        for (int k = 0; k < num_stance; ++k) Output(loc, stance[k].leg, out);
        out->residual = loc.cost;
      }
    }
    if (num_light > 0) {
      // The detected, lightly loaded legs against what the loaded legs leave of the body
      // wrench (their solution fixed).
      Vec4 rest = w_body;
      if (num_stance > 0 && ok) {
        for (int k = 0; k < num_stance; ++k) {
          const LegContactPoint& c = loc.legs[stance[k].leg];
          rest -= localiser.LegWrench(stance[k].leg, c.p_HoC_H, c.f_contact_H);
        }
      }
      const bool ok2 = localiser_light.Solve(light.data(), num_light, rest, roll, pitch,
                                             config.localisation.search, &loc_light);
      if (ok2) {
        for (int k = 0; k < num_light; ++k) Output(loc_light, light[k].leg, out);
        if (num_stance == 0) out->residual = loc_light.cost;
      }
      ok = ok && ok2;
    }
    // Mixed case: the legs at the stop are re-assigned geometrically (their torque-search
    // points are not informative), the others keep theirs.
    if (stop.any && config.localisation.stop_point_from_geometry) {
      AssignStopContacts(model, config.localisation, roll, pitch, stop, w_body, out);
      for (int leg = 0; leg < kNumLegs; ++leg)
        if (stop.at_stop[leg]) still.Forget(leg);
    }
    return ok ? kEstimateOk : kEstimateNotLocalised;
  }

  /// Stage 6a (stillness prior, still_window.hpp). Reads q (theta, beta), s.gyro_B and the
  /// detected states in out->legs; writes the stillness window.
  void UpdateStillWindow(const SensorSample& s, const ContactEstimate* out) {
    std::array<bool, kNumLegs> st{};
    for (int leg = 0; leg < kNumLegs; ++leg)
      st[leg] = out->legs[leg].state == ContactState::kStance;
    still.Update(q, s.gyro_B, st);
  }

  /// Copies leg `leg` of a localisation result into out->legs, for detected stance legs only.
  void Output(const LocalisationResult& r, int leg, ContactEstimate* out) {
    if (!loc_output[leg]) return;
    const LegContactPoint& cp = r.legs[leg];
    LegEstimate& le = out->legs[leg];
    le.segment = cp.segment;
    le.alpha_rad = cp.alpha_rad;
    le.p_contact_H = {cp.p_HoC_H.x(), cp.p_HoC_H.y()};
    le.p_contact_B = {cp.p_BoC_B.x(), cp.p_BoC_B.y(), cp.p_BoC_B.z()};
    le.f_contact_H = {cp.f_contact_H.x(), cp.f_contact_H.y()};
    still.Remember(leg, cp);
  }

  /// Stage 6b. Every kGroundDecimation samples one leg (round robin) gets its tyre point
  /// lowest along the current ground normal (TyrePointAlongNormal) into ground_tp and, in
  /// {W'}, ground_p_W; the ground plane is then refitted through the latest points of the
  /// loaded legs (paper_score). Returns the leg updated, or -1.
  int UpdateGround() {
    if (++ground_tick % kGroundDecimation != 0) return -1;
    const int leg = ground_leg;
    ground_leg = (ground_leg + 1) % kNumLegs;
    const Eigen::Matrix3d R = BaseRotation(attitude.roll_rad(), attitude.pitch_rad());
    const Eigen::Vector3d n_B = R.transpose() * ground.normal_W();
    ground_tp[leg] = TyrePointAlongNormal(robot.linkage, model.p_BoH_B[leg], q[ThetaIndex(leg)],
                                          q[BetaIndex(leg)], n_B);
    const Vec2& p_H = ground_tp[leg].rp.p_H;
    ground_p_W[leg] = R * (model.p_BoH_B[leg] + Eigen::Vector3d(p_H.x(), 0.0, p_H.y()));
    // The loaded legs (paper score > 1 on the 30 Hz channel, the localisation's loaded set):
    // a detected but lightly loaded leg may still be above the ground (touch-down, lift-off).
    std::array<bool, kNumLegs> use{};
    for (int k = 0; k < kNumLegs; ++k) use[k] = paper_score[k] > 1.0;
    ground.Update(ground_p_W, use);
    return leg;
  }

  /// Stage 6c (adaptation). Payload estimate (PayloadEstimator): the leg updated by
  /// UpdateGround (`leg`, -1: none) gets its vertical ground force at that tyre point from its
  /// own 30 Hz wrench; the latest forces of all legs are summed against the vertical specific
  /// force fz_W. The point is the lowest along the ground normal: with the world-lowest point
  /// an 8 deg slope gave +8.3 kg on the hybrid (raw, no payload) and 52 mm contact RMS. All
  /// legs, not only the detected stance legs: the early lift-off of the final detector would
  /// cut the lagging tail of the 30 Hz wrench of every unloading leg, a loss proportional to
  /// the load (trot +4 kg: 3.13 kg found over the stance legs, 3.68 kg over all legs; nominal
  /// -0.21 and -0.03 kg). A swing leg's wrench averages to about zero.
  void UpdatePayload(int leg, const ContactEstimate* out) {
    if (leg >= 0) {
      const LegEstimate& le = out->legs[leg];
      // Localised at the last sample away from its lowest point (a rim on a stair nosing):
      // its force at that contact (PayloadLegForceW).
      const LegEstimate& prev = last.legs[leg];
      leg_fz_W[leg] = PayloadLegForceW(
          ground_tp[leg].rp, le.f_theta_nm, le.tau_beta_nm, prev.segment != RimSegment::kNone,
          Vec2(prev.p_contact_H[0], prev.p_contact_H[1]),
          Vec2(prev.f_contact_H[0], prev.f_contact_H[1]), config.adaptation.mass_force_away_m,
          attitude.roll_rad(), attitude.pitch_rad());
    }
    // A leg at the theta0 stop (wheel mode) carries its ground force through the stop, not
    // through its motor torques: the balance cannot be made then, and the estimate is held.
    double sum = 0.0;
    bool any = false, any_at_stop = false;
    for (int k = 0; k < kNumLegs; ++k) {
      sum += leg_fz_W[k];
      any = any || out->legs[k].state == ContactState::kStance;
      any_at_stop = any_at_stop || stop.at_stop[k];
    }
    payload_est.Update(sum, fz_W, any && !any_at_stop);
  }

  // Set up once.
  RobotDescription robot;
  EstimatorConfig config;
  SampleLimits sample_limits;  // config.limits + the robot's theta range
  DynamicsModel model;
  VelocityFilterGains gains;
  long warmup_samples = 0;
  double stop_tol_rad = 0.0;
  // Filters and per-sample data, in stage order.
  AttitudeFilter attitude;                                // stage 2
  std::array<AngleRateFilter, 2 * kNumLegs> leg_filters;  // stage 3
  VecQ q, qd;                                             // stages 2-3: coordinates, rates
  MatQ M;                                                 // stage 4
  VecQ dT, g, tau;                                        // stage 4
  double lambda_det = 0.0;                                // detector channel cut-off, rad/s
  MomentumObserver observer;                              // stage 5: localisation channel
  MomentumObserver det_observer;                          // stage 5: detector channel
  VecQ p, h;                                              // stage 5
  long samples = 0;                                       // stage 5: since the last reset
  StopLegs stop;                                          // stage 6
  JointRowActivity stop_activity;                         // stage 6
  std::array<double, kNumLegs> paper_score{};             // stage 6
  std::array<LegContactDetector, kNumLegs> detectors;     // stage 6
  Localiser localiser;                                    // stage 7: the loaded legs
  Localiser localiser_light;                              // stage 7: the lightly loaded legs
  std::array<StanceLegInput, kNumLegs> stance, light;     // stage 7
  std::array<bool, kNumLegs> loc_output{};                // stage 7
  LocalisationResult loc, loc_light;                      // stage 7
  StillWindow still;  // stages 6a, 7: the stillness prior's window and remembered contacts
  // Stream state.
  double prev_stamp = 0.0;
  bool have_prev_stamp = false;
  bool reset_pending = true;
  ContactEstimate last;
  // Online adaptation (adaptation.hpp).
  bool adapt = false;
  EncoderNoiseEstimator noise_est;
  VelocityGainSchedule gain_schedule;
  PayloadEstimator payload_est;
  std::array<double, kNumLegs> leg_fz_W{};  ///< latest vertical ground force per leg, N
  // Ground plane (stage 6b): one leg's tyre point every kGroundDecimation samples (each leg
  // every 16 ms: the ground changes over strides; the rim geometry is the costly part).
  static constexpr int kGroundDecimation = 4;
  static constexpr double kMaxGroundSlopeRad = 30.0 * M_PI / 180.0;
  GroundPlaneEstimator ground;
  std::array<TyrePoint, kNumLegs> ground_tp{};       ///< by leg: latest tyre point
  std::array<Eigen::Vector3d, kNumLegs> ground_p_W;  ///< the same in {W'}, m
  int ground_leg = 0;
  long ground_tick = 0;
  double noise_s = 1.0;  ///< noise scale applied in the last step
  double fz_W = 0.0;     ///< vertical specific force of the last sample, m/s^2
};

Estimator::Estimator(const RobotDescription& robot, const EstimatorConfig& config) {
  ValidateEstimatorConfig(config);
  impl_ = std::make_unique<Impl>(robot, config);
}
Estimator::~Estimator() = default;
Estimator::Estimator(Estimator&&) noexcept = default;
Estimator& Estimator::operator=(Estimator&&) noexcept = default;

uint32_t Estimator::Step(const SensorSample& sample, ContactEstimate* out) {
  return impl_->Step(sample, out);
}
void Estimator::Reset() { impl_->Reset(); }
const EstimatorConfig& Estimator::config() const { return impl_->config; }
const SampleLimits& Estimator::sample_limits() const { return impl_->sample_limits; }
AdaptationState Estimator::adaptation_state() const {
  AdaptationState st;
  if (!impl_->adapt) return st;
  st.encoder_sigma_rad = impl_->noise_est.sigma_rad();
  st.noise_scale = impl_->noise_s;
  st.payload_kg = impl_->payload_est.delta_mass_kg();
  st.payload_raw_kg = impl_->payload_est.raw_delta_mass_kg();
  return st;
}

}  // namespace legwheel
