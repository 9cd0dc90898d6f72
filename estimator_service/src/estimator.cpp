// The estimator pipeline per 1 kHz sample (estimator_math.md):
//   1. input check (finite, in range) -> kEstimateBadInput, state kept
//   2. attitude: roll/pitch from q_WB (ZYX, yaw dropped), complementary-filtered with the gyro;
//      roll/pitch rates from the gyro (Euler-rate kinematics)
//   3. encoder angles -> (theta, beta) -> steady-state Kalman filter -> angles and rates
//   4. simplified model: M(q), dT_r/dq (qd_x = qd_z = 0), g(q), S^T tau
//   5. accelerometer formulation of the GMO (estimator_math.md sec. 3): the base's linear
//      velocity is never needed. p~ = M [0, 0, qd_r], h~ = dT_r/dq - g + S^T tau - M[:, t] a,
//      a = R_W'B f_B - g e_z (IMU at the body COM), then the discrete GMO (eq. 11)
//   6. per-leg wrench -> detector (paper eq. 12 or the HMM)
//   7. stance legs -> localisation (eqs. 13-18), fast exact grid search + refinement
#include "legwheel/estimator/estimator.hpp"

#include <Eigen/Cholesky>
#include <chrono>
#include <cmath>

#include "legwheel/estimator/adaptation.hpp"
#include "legwheel/estimator/detector.hpp"
#include "legwheel/estimator/dynamics.hpp"
#include "legwheel/estimator/localisation.hpp"
#include "legwheel/estimator/observer.hpp"
#include "legwheel/linkage.hpp"
#include "legwheel/rim.hpp"

namespace legwheel {

struct Estimator::Impl {
  Impl(const RobotDescription& r, const EstimatorConfig& c)
      : robot(r),
        config(c),
        model(MakeDynamicsModel(r)),
        observer(2.0 * M_PI * c.observer.cutoff_hz, c.sample_period_s),
        det_observer(2.0 * M_PI *
                         (c.observer.detector_cutoff_hz > 0.0 ? c.observer.detector_cutoff_hz
                                                              : c.observer.cutoff_hz),
                     c.sample_period_s),
        localiser(r, model, c.localisation),
        localiser_light(r, model, c.localisation) {
    // theta and beta are half-sums of two encoders: their noise is sigma / sqrt(2).
    gains = MakeVelocityFilterGains(c.velocity.encoder_noise_rad / std::sqrt(2.0),
                                    c.velocity.accel_noise_radps2, c.sample_period_s);
    const double lambda_det = 2.0 * M_PI *
                              (c.observer.detector_cutoff_hz > 0.0 ? c.observer.detector_cutoff_hz
                                                                   : c.observer.cutoff_hz);
    for (auto& d : detectors) d = LegContactDetector(c.detector, c.sample_period_s, lambda_det);
    const double lambda = 2.0 * M_PI * c.observer.cutoff_hz;
    warmup_samples =
        static_cast<long>(std::ceil(c.observer.warmup_time_constants / lambda / c.sample_period_s));
    theta_margin = 5.0 * M_PI / 180.0;
    // Online adaptation (adaptation.hpp): the final detector's pipeline only.
    const AdaptationConfig& a = c.adaptation;
    adapt = a.enabled && c.detector.mode == DetectorMode::kFinal;
    noise_est = EncoderNoiseEstimator(c.velocity.encoder_noise_rad, a.noise_time_constant_s,
                                      c.sample_period_s);
    gain_schedule =
        VelocityGainSchedule(c.velocity.encoder_noise_rad / std::sqrt(2.0),
                             c.velocity.accel_noise_radps2, c.sample_period_s, a.noise_max_scale);
    payload_est = PayloadEstimator(a, model.m_total, c.sample_period_s);
    Reset();
  }

  void Reset() {
    observer.Reset();
    det_observer.Reset();
    for (auto& f : leg_filters) f = AngleRateFilter{};
    for (auto& d : detectors) d.Reset();
    noise_est.Reset();
    payload_est.Reset();
    leg_fz_W.fill(0.0);
    payload_tick = 0;
    attitude_init = false;
    samples = 0;
    have_prev_stamp = false;
    reset_pending = true;
    last = ContactEstimate{};
    for (auto& l : last.legs) l = LegEstimate{};
  }

  bool InputOk(const SensorSample& s) const {
    const InputLimits& lim = config.limits;
    if (!std::isfinite(s.stamp_s)) return false;
    for (double v : s.motor_angle_rad)
      if (!std::isfinite(v) || std::abs(v) > 100.0) return false;
    for (double v : s.motor_torque_nm)
      if (!std::isfinite(v) || std::abs(v) > lim.max_abs_torque_nm) return false;
    for (double v : s.gyro_B)
      if (!std::isfinite(v) || std::abs(v) > lim.max_abs_gyro_radps) return false;
    for (double v : s.accel_B)
      if (!std::isfinite(v) || std::abs(v) > lim.max_abs_accel_mps2) return false;
    double n2 = 0.0;
    for (double v : s.q_WB) {
      if (!std::isfinite(v)) return false;
      n2 += v * v;
    }
    if (n2 < 0.25 || n2 > 2.25) return false;
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const double th =
          0.5 * (s.motor_angle_rad[2 * leg] - s.motor_angle_rad[2 * leg + 1]) + model.theta0;
      if (th < model.theta_min - theta_margin || th > model.theta_max + theta_margin) return false;
    }
    return true;
  }

  uint32_t Step(const SensorSample& s, ContactEstimate* out) {
    const auto t0 = std::chrono::steady_clock::now();
    uint32_t status = kEstimateOk;
    if (!InputOk(s)) {
      *out = last;
      out->seq = s.seq;
      out->stamp_s = s.stamp_s;
      out->robot_id = s.robot_id;
      status = last.status | kEstimateBadInput;
      out->status = status;
      out->compute_time_us =
          std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
      return status;
    }
    const double dt = config.sample_period_s;
    if (have_prev_stamp) {
      const double gap = s.stamp_s - prev_stamp;
      if (gap > config.limits.max_stamp_gap_s || gap < -1e-9) Reset();
    }
    if (reset_pending) {
      status |= kEstimateReset;
      reset_pending = false;
    }
    prev_stamp = s.stamp_s;
    have_prev_stamp = true;

    // 2. Attitude.
    const double qw = s.q_WB[0], qx = s.q_WB[1], qy = s.q_WB[2], qz = s.q_WB[3];
    const double qn = std::sqrt(qw * qw + qx * qx + qy * qy + qz * qz);
    const double w = qw / qn, x = qx / qn, y = qy / qn, z = qz / qn;
    const double roll_meas = std::atan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y));
    const double sp = std::max(-1.0, std::min(1.0, 2.0 * (w * y - z * x)));
    const double pitch_meas = std::asin(sp);
    const Eigen::Vector3d w_B(s.gyro_B[0], s.gyro_B[1], s.gyro_B[2]);
    if (!attitude_init) {
      roll = roll_meas;
      pitch = pitch_meas;
      attitude_init = true;
    } else {
      const Eigen::Vector2d rates = EulerRatesFromGyro(roll, pitch, w_B);
      const double k = dt / (config.attitude.time_constant_s + dt);
      const double r_pred = roll + dt * rates.x(), p_pred = pitch + dt * rates.y();
      roll = r_pred + k * std::remainder(roll_meas - r_pred, 2.0 * M_PI);
      pitch = p_pred + k * (pitch_meas - p_pred);
    }
    const Eigen::Vector2d euler_rates = EulerRatesFromGyro(roll, pitch, w_B);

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

    // 3. Encoders -> (theta, beta), filtered.
    VecQ q = VecQ::Zero(), qd = VecQ::Zero();
    q[kIdxRoll] = roll;
    q[kIdxPitch] = pitch;
    qd[kIdxRoll] = euler_rates.x();
    qd[kIdxPitch] = euler_rates.y();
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

    // 4. Model terms.
    ComputeMassMatrix(model, q, &M);
    KineticEnergyGradient(model, q, qd, &dT);
    GravityVector(model, q, &g);
    MotorGeneralizedForces(s.motor_torque_nm, &tau);

    // 5. Accelerometer formulation.
    const Eigen::Matrix3d R = BaseRotation(roll, pitch);
    const Eigen::Vector3d f_W = R * Eigen::Vector3d(s.accel_B[0], s.accel_B[1], s.accel_B[2]);
    const double ax = f_W.x(), az = f_W.z() - model.gravity;
    p.noalias() = M * qd;
    if (adapt && payload_est.delta_mass_kg() != 0.0) {
      // The payload spread like the body: its roll and pitch inertia grow with the mass
      // (I_body (m_body + dm) / m_body; the small roll-pitch coupling of M is left as is).
      const double k = payload_est.delta_mass_kg() / model.m_body;
      p[kIdxRoll] += k * model.I_body.x() * qd[kIdxRoll];
      p[kIdxPitch] += k * model.I_body.y() * qd[kIdxPitch];
    }
    h = dT - g + tau - M.col(kIdxX) * ax - M.col(kIdxZ) * az;
    if (adapt) {
      // Estimated payload dm on the body: M_tt = (m_total + dm) I and its weight, i.e. the
      // translation rows' -m f gain -dm f.
      const double dm = payload_est.delta_mass_kg();
      h[kIdxX] -= dm * ax;
      h[kIdxZ] -= dm * (az + model.gravity);
    }
    const VecQ& tau_hat = observer.Update(p, h);
    const VecQ& tau_det = det_observer.Update(p, h);
    ++samples;
    if (samples <= warmup_samples) status |= kEstimateWarmUp;

    // 6. Detection.
    // Legs at the theta0 stop and their lowest tyre point (wheel mode: the stop carries the
    // theta row, so the motor torques say little about the contact there).
    const double stop_tol = config.detector.stop_theta_tol_deg * M_PI / 180.0;
    std::array<bool, kNumLegs> at_stop{};
    bool any_stop = false;
    for (int leg = 0; leg < kNumLegs; ++leg) {
      at_stop[leg] = q[ThetaIndex(leg)] <= model.theta0 + stop_tol;
      any_stop = any_stop || at_stop[leg];
    }
    std::array<TyrePoint, kNumLegs> lowest;
    if (any_stop) {
      for (int leg = 0; leg < kNumLegs; ++leg)
        lowest[leg] = LowestTyrePoint(leg, q[ThetaIndex(leg)], q[BetaIndex(leg)], roll, pitch);
    }
    // Wheel-mode fallback of the final detector (DetectorConfig::stop_weight_fraction): legs
    // at the theta0 stop, held in stance when the body carries the weight and their lowest
    // tyre point is on the common ground plane (within the band of the lowest of all legs).
    std::array<bool, kNumLegs> stop_stance{};
    if (any_stop && config.detector.mode == DetectorMode::kFinal &&
        config.detector.stop_weight_fraction > 0.0 &&
        tau_hat[kIdxZ] > config.detector.stop_weight_fraction * model.m_total * model.gravity) {
      double z_min = 1e300;
      for (int leg = 0; leg < kNumLegs; ++leg) z_min = std::min(z_min, lowest[leg].z_W);
      for (int leg = 0; leg < kNumLegs; ++leg)
        stop_stance[leg] =
            at_stop[leg] && lowest[leg].z_W - z_min <= config.detector.stop_height_band_m;
    }
    // Final thresholds scaled with the noise (adaptation.threshold_exponent).
    const double thr_scale =
        noise_s > 1.0 ? std::pow(noise_s, config.adaptation.threshold_exponent) : 1.0;
    int num_stance = 0, num_light = 0;
    for (int leg = 0; leg < kNumLegs; ++leg) {
      LegEstimate& le = out->legs[leg];
      const double th = q[ThetaIndex(leg)];
      le.tau_beta_nm = tau_hat[BetaIndex(leg)];
      le.f_theta_nm = tau_hat[ThetaIndex(leg)];
      bool valid = false;
      const double drm = model.dR_m.Eval(th);
      const double F = DetectorForce(le.f_theta_nm, drm, config.detector.min_drm_dtheta_m, &valid);
      le.f_rm_valid = valid;
      le.f_rm_n = valid ? F : 0.0;
      // Paper detector (eq. 12): the paper's observer channel (cutoff_hz) and thresholds.
      // Final detector: the detector channel (detector_cutoff_hz, the same observer when 0),
      // lag-compensated and normalised by its own thresholds (LegContactDetector::FinalScore).
      bool valid_det = false;
      const double F_det = DetectorForce(tau_det[ThetaIndex(leg)], drm,
                                         config.detector.min_drm_dtheta_m, &valid_det);
      const double s_paper = DetectorScore(config.detector, le.tau_beta_nm, F);
      const double s_final =
          detectors[leg].FinalScore(tau_det[BetaIndex(leg)] / thr_scale, F_det / thr_scale);
      double prob = 0.0;
      bool st = detectors[leg].Update(s_paper, s_final, config.detector.mode, &prob);
      if (stop_stance[leg] && !st) {
        st = true;
        prob = 1.0;  // held by the wheel-mode fallback, not by the HMM
      }
      le.state = st ? ContactState::kStance : ContactState::kSwing;
      le.stance_probability = prob;
      le.segment = RimSegment::kNone;
      le.alpha_rad = 0.0;
      le.p_contact_H = {0.0, 0.0};
      le.p_contact_B = {0.0, 0.0, 0.0};
      le.f_contact_H = {0.0, 0.0};
      // Localisation sets. `loaded`: the legs whose wrench on the localisation channel passes
      // the paper thresholds (s_paper > 1); they are solved alone, because a detected stance
      // leg with little load on the 30 Hz channel (just after a touchdown the 55 Hz channel saw
      // first, or held by the HMM) adds freedom that absorbs the body rows and biases the
      // loaded legs' points (trot RMS 8 -> 14 mm when localised together). Detected stance
      // legs outside `loaded` get their points from a second solve of those legs alone
      // against the body wrench the loaded legs' solution leaves (own Localiser: its
      // continuity state stays separate; a joint solve of loaded + light legs gave the same
      // RMS within 0.1 mm and cost up to 4x more). Points are output only for detected stance
      // legs.
      loc_output[leg] = st;
      const StanceLegInput in{leg, th, q[BetaIndex(leg)], le.f_theta_nm, le.tau_beta_nm};
      if (s_paper > 1.0) {
        stance[num_stance++] = in;
      } else if (st) {
        light[num_light++] = in;
      }
    }
    for (int i = 0; i < 4; ++i) out->w_body[i] = tau_hat[i];
    if (adapt && samples > warmup_samples) UpdatePayload(q, f_W.z(), out);

    // 7. Localisation.
    out->residual = 0.0;
    // Every leg to localise at the theta0 stop (wheel mode): their torques cannot place the
    // contacts; the geometric assignment gives all of them, no torque search.
    bool geometric_only = config.localisation.stop_point_from_geometry && any_stop;
    for (int k = 0; k < num_stance && geometric_only; ++k) geometric_only = at_stop[stance[k].leg];
    for (int k = 0; k < num_light && geometric_only; ++k) geometric_only = at_stop[light[k].leg];
    if (!config.localisation.enabled || num_stance + num_light == 0) {
      status |= kEstimateNotLocalised;
    } else if (geometric_only) {
      if (!AssignStopContacts(at_stop, lowest, tau_hat.head<4>(), out))
        status |= kEstimateNotLocalised;
    } else {
      const Vec4 w_body = tau_hat.head<4>();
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
      if (any_stop && config.localisation.stop_point_from_geometry)
        AssignStopContacts(at_stop, lowest, w_body, out);
      if (!ok) status |= kEstimateNotLocalised;
    }
    out->seq = s.seq;
    out->stamp_s = s.stamp_s;
    out->robot_id = s.robot_id;
    out->status = status;
    out->compute_time_us =
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
    last = *out;
    return status;
  }

  /// Payload estimate (PayloadEstimator): one leg (round robin) gets its vertical
  /// ground force at its lowest tyre point from its own 30 Hz wrench; the latest forces of all
  /// legs are summed against the vertical specific force fz_W. All legs, not only the
  /// detected stance legs: the early lift-off of the final detector would cut the lagging
  /// tail of the 30 Hz wrench of every unloading leg, a loss proportional to the load (trot
  /// +4 kg: 3.13 kg found over the stance legs, 3.68 kg over all legs; nominal -0.21 and
  /// -0.03 kg). A swing leg's wrench averages to about zero.
  void UpdatePayload(const VecQ& q, double fz_W, const ContactEstimate* out) {
    // One leg's force every kPayloadDecimation samples (each leg every 16 ms: the estimate
    // averages over seconds; the rim geometry is the costly part of this stage).
    constexpr int kPayloadDecimation = 4;
    if (++payload_tick % kPayloadDecimation == 0) {
      const int leg = payload_leg;
      payload_leg = (payload_leg + 1) % kNumLegs;
      const LegEstimate& le = out->legs[leg];
      const TyrePoint tp = LowestTyrePoint(leg, q[ThetaIndex(leg)], q[BetaIndex(leg)], roll, pitch);
      leg_fz_W[leg] = VerticalGroundForceW(tp.rp.J_eta, le.f_theta_nm, le.tau_beta_nm, roll, pitch);
    }
    double sum = 0.0;
    bool any = false;
    for (int k = 0; k < kNumLegs; ++k) {
      sum += leg_fz_W[k];
      any = any || out->legs[k].state == ContactState::kStance;
    }
    payload_est.Update(sum, fz_W, any);
  }

  /// A leg's tyre point lowest in {W'} (world-aligned, from the estimated roll/pitch): the rim
  /// point nearest a far point straight below the hip (ProjectOntoRim). z_W: its height
  /// relative to the body COM, m. No allocation.
  struct TyrePoint {
    RimSegment segment = RimSegment::kNone;
    double alpha_rad = 0.0;
    RimPoint rp;
    double z_W = 0.0;
  };
  TyrePoint LowestTyrePoint(int leg, double theta, double beta, double r, double p) const {
    const double sr = std::sin(r), cr = std::cos(r), sp = std::sin(p), cp = std::cos(p);
    // World down (0, 0, -1) in {B} is -(third row of R_W'B) = (sp, -cp sr, -cp cr); the hip
    // frame's (x, z) are the body's x and z.
    Vec2 down(sp, -cp * cr);
    const double n = down.norm();
    down = n > 1e-9 ? Vec2(down / n) : Vec2(0.0, -1.0);
    const RimGeometry geom = ComputeRimGeometry(robot.linkage, theta);
    const RimProjection pr = ProjectOntoRim(geom, beta, Vec2(10.0 * down));
    TyrePoint tp;
    tp.segment = pr.segment;
    tp.alpha_rad = pr.alpha_rad;
    tp.rp = EvaluateRimPoint(geom, pr.segment, pr.alpha_rad, beta);
    const Eigen::Vector3d& h = model.p_BoH_B[leg];
    const double cx = h.x() + tp.rp.p_H.x(), cy = h.y(), cz = h.z() + tp.rp.p_H.y();
    tp.z_W = -sp * cx + cp * (sr * cy + cr * cz);
    return tp;
  }

  /// Contacts of the stance legs at the theta0 stop (LocalisationConfig::
  /// stop_point_from_geometry): point = the lowest tyre point; forces = least squares of the
  /// body rows left by the other stance legs' localised forces, weighted diag(1, 1, w_roll,
  /// w_pitch), plus each stop leg's beta row (tau_beta = -z F_x + x F_z in the hip frame, a
  /// torque about y like pitch: weight w_pitch; the stop does not act on beta). Writes the legs'
  /// outputs; returns true if any leg was assigned.
  bool AssignStopContacts(const std::array<bool, kNumLegs>& at_stop,
                          const std::array<TyrePoint, kNumLegs>& lowest, const Vec4& w_body,
                          ContactEstimate* out) const {
    const double sr = std::sin(roll), cr = std::cos(roll), sp = std::sin(pitch),
                 cp = std::cos(pitch);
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
      if (at_stop[leg]) {
        legs[m++] = leg;
      } else if (le.segment != RimSegment::kNone) {
        target -= wrench_map(leg, Vec2(le.p_contact_H[0], le.p_contact_H[1])) *
                  Vec2(le.f_contact_H[0], le.f_contact_H[1]);
      }
    }
    if (m == 0) return false;
    const double s_roll = std::sqrt(config.localisation.roll_torque_weight);
    const double sw = std::sqrt(config.localisation.pitch_torque_weight);  // beta: about y too
    const Vec4 row_scale(1.0, 1.0, s_roll, sw);
    // Rows: 4 base rows, then one beta row per stop leg; unknowns (F_x, F_z) per stop leg.
    Eigen::Matrix<double, 4 + kNumLegs, 2 * kNumLegs> A =
        Eigen::Matrix<double, 4 + kNumLegs, 2 * kNumLegs>::Zero();
    Eigen::Matrix<double, 4 + kNumLegs, 1> b = Eigen::Matrix<double, 4 + kNumLegs, 1>::Zero();
    b.head<4>() = row_scale.cwiseProduct(target);
    for (int k = 0; k < m; ++k) {
      const Vec2& p = lowest[legs[k]].rp.p_H;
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
      const TyrePoint& tp = lowest[leg];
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

  void Output(const LocalisationResult& r, int leg, ContactEstimate* out) const {
    if (!loc_output[leg]) return;
    const LegContactPoint& cp = r.legs[leg];
    LegEstimate& le = out->legs[leg];
    le.segment = cp.segment;
    le.alpha_rad = cp.alpha_rad;
    le.p_contact_H = {cp.p_HoC_H.x(), cp.p_HoC_H.y()};
    le.p_contact_B = {cp.p_BoC_B.x(), cp.p_BoC_B.y(), cp.p_BoC_B.z()};
    le.f_contact_H = {cp.f_contact_H.x(), cp.f_contact_H.y()};
  }

  RobotDescription robot;
  EstimatorConfig config;
  DynamicsModel model;
  MomentumObserver observer;
  MomentumObserver det_observer;
  Localiser localiser;
  Localiser localiser_light;
  VelocityFilterGains gains;
  std::array<AngleRateFilter, 2 * kNumLegs> leg_filters;
  std::array<LegContactDetector, kNumLegs> detectors;
  std::array<StanceLegInput, kNumLegs> stance, light;
  std::array<bool, kNumLegs> loc_output{};
  LocalisationResult loc, loc_light;
  MatQ M;
  VecQ dT, g, tau, p, h;
  double roll = 0.0, pitch = 0.0;
  bool attitude_init = false;
  long samples = 0, warmup_samples = 0;
  double prev_stamp = 0.0;
  bool have_prev_stamp = false;
  bool reset_pending = true;
  double theta_margin = 0.0;
  ContactEstimate last;
  // Online adaptation (adaptation.hpp).
  bool adapt = false;
  EncoderNoiseEstimator noise_est;
  VelocityGainSchedule gain_schedule;
  PayloadEstimator payload_est;
  std::array<double, kNumLegs> leg_fz_W{};  ///< latest vertical ground force per leg, N
  int payload_leg = 0;
  long payload_tick = 0;
  double noise_s = 1.0;  ///< noise scale applied in the last step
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
