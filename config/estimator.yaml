# Contact estimator. One set of values for every gait. SI units except angles in degrees
# (converted to radians at load). Every key is range-checked; unknown keys are rejected.
# Keys, defaults, ranges and units: docs/config.md (this file sets every key).
sample_period_s: 0.001
observer:
  cutoff_hz: 30.0              # GMO cut-off, lambda = 2 pi f
  detector_cutoff_hz: 55.0     # faster channel for the final detector; 0 = cutoff_hz
  warmup_time_constants: 5.0   # status kEstimateWarmUp for this many 1/lambda after a reset
velocity:                      # steady-state Kalman filter per encoder coordinate
  encoder_noise_rad: 0.0015
  accel_noise_radps2: 300.0
attitude:
  time_constant_s: 0.05        # complementary filter gyro/attitude; 0 = raw attitude
detector:
  mode: final                  # paper | final
  eps_tau_beta_nm: 1.5         # paper detector (eq. 12) on the cutoff_hz channel
  eps_force_n: 15.0
  min_drm_dtheta_m: 0.02
  # Final detector: HMM on the Euclidean norm of (tau_beta / 2.12 N m, F_Rm / 10 N) from the
  # 55 Hz channel; tuned with detector_tune --search on the tuning set (walk/hybrid/trot x
  # nominal, noise x1.5 and x2.5, payload +3 kg, seed 11; estimator_service/README.md).
  final_eps_tau_beta_nm: 2.12   # 0 = eps_tau_beta_nm
  final_eps_force_n: 10.0      # 0 = eps_force_n
  score_euclidean: true        # sqrt(a^2 + b^2) instead of max(a, b)
  score_slope: 3.6
  exit_score: 1.39              # stance kept until the score falls below this (> 1: early lift-off)
  p_touchdown: 0.038
  p_liftoff: 0.05
  p_enter: 0.9
  p_exit: 0.3
  min_stance_s: 0.0
  min_swing_s: 0.0
  lead_gain: 0.0               # lag compensation in stance (measured: no gain, off)
  lead_gain_swing: 0.0         # lag compensation in swing (measured: more false touchdowns)
  # Final detector only: wheel-mode fallback for legs at the theta0 stop (their motor torques
  # carry almost no load). Stance when w_body F_z > fraction * m g, theta <= theta0 + tol, the
  # leg's share of the body wrench exceeds stop_min_force_n and its lowest tyre point is within
  # the band of the lowest of all legs. The share is a least-squares split of the body wrench
  # with each leg's beta row and, for a leg held off the stop by its motors (theta above
  # theta0 + stop_on_tol_deg), its theta row, weighted stop_theta_row_weight (on the stop the
  # theta row is a bound: the load at least the motors' torque). stop_theta_row_min_m: where a
  # held-off leg's |dz/dtheta| is at least this the torque detector decides alone (1 = never).
  # Tuned on the wheel_obstacles recordings of seeds 11 and 12 (estimator_service/README.md).
  stop_weight_fraction: 0.5
  stop_theta_tol_deg: 1.0
  stop_height_band_m: 0.08
  stop_min_force_n: 35.0
  stop_on_tol_deg: 0.15
  stop_theta_row_min_m: 1.0
  stop_theta_row_weight: 30.0
  # A leg off the stop is held by its share only while its joint rows move (a wheel in the air
  # turns freely: activity = |(tau_theta, tau_beta)|, each row averaged with its sign over the
  # window, so the observer's zero-mean noise averages out); at the lowest level (stop_low_band_m)
  # a positive share and the low minimum do (a lightly loaded leg: the third wheel of a
  # tripod). Tuned on wheel_obstacles seeds 11 and 12 (estimator_service/README.md).
  stop_activity_min_nm: 0.1
  stop_activity_window_s: 0.025
  stop_low_band_m: 0.002
  stop_low_activity_min_nm: 0.08
  # The HMM's score references for a leg at the stop (instead of 1 in swing and exit_score in
  # stance): the stop and the motors' torque against it take part of the theta row, and a
  # wheel just off the ground keeps that torque for 20-40 ms. Tuned on wheel_obstacles seeds 11
  # and 12 (estimator_service/README.md).
  stop_enter_score: 0.4
  stop_exit_score: 1.7
adaptation:                    # online noise and payload estimates (final detector only;
                               # estimator_service/README.md)
  enabled: true
  noise_time_constant_s: 1.0   # averaging of the encoder noise variance
  noise_dead_band: 1.1         # noise scale s = max(1, k / band), k = sigma_hat / nominal
  noise_max_scale: 4.0         # s clamped to [1, this]
  threshold_exponent: 0.08     # final thresholds x s^this
  schedule_velocity_filter: true  # velocity filter gains for sigma_z = s * nominal
  mass_time_constant_s: 3.0    # averaging of the payload estimate
  mass_min_time_s: 2.0         # stance time before the estimate is used
  mass_dead_band_kg: 0.5       # |payload| below this is zero (and this much is taken off)
  mass_max_kg: 20.0            # |payload| clamp
  mass_force_away_m: 0.03      # a leg localised this far from its lowest tyre point: its force there
  payload_inertia_fraction: 0.0 # payload roll/pitch inertia: x (dm / m_body) I_body; 0 = point mass
localisation:
  enabled: true
  search: fast                 # fast | brute
  grid_step_deg: 5.0
  upper_rim_max_deg: 135.0
  roll_torque_weight: 0.3       # W = diag(1, 1, w_roll, w_pitch) of eq. 18 (paper: one w > 1);
  pitch_torque_weight: 9.0      # the roll row is the noisier one here (replays: README.md)
  min_jacobian_cond: 0.001
  tangential_force_weight: 0.01 # + kappa F_t^2 per leg (prior: force along the normal); 0 = paper
  height_weight: 2.0e7          # + kappa_h min(max(0, z - z_lowest), cap)^2, N^2/m^2; 0 = off (paper)
  height_cap_m: 0.005           # heights above this cost the same as this, m
  ground_time_constant_s: 0.5   # ground plane through the loaded legs' tyre points: "lowest"
                                # along its normal (height prior, payload); 0 = flat ground
  continuity_weight: 1000000.0 # + kappa_p min(|p - p_prev|, cap)^2, N^2/m^2; 0 = off (paper)
  continuity_cap_m: 0.02
  still_weight: 5.0e7           # + kappa_s min(|e|, cap)^2, e: displacement of the candidate's
                                # material point over the window, N^2/m^2; 0 = off (paper)
  still_cap_m: 0.005
  still_window_s: 0.1
  still_average_s: 0.02         # each end of the window: the mean angles over this long
  still_force_n: 40.0           # the term scales with the leg's last contact force below this
  still_rolling_tol_m: 0.0005   # ... and fades with a rolling rim's second-order displacement
  friction_cone_mu: 1.5         # unilateral contact + friction cone on candidates; 0 = off (paper)
  refine: true
  refine_iterations: 3
  stop_point_from_geometry: true # legs at the theta0 stop (wheel mode): lowest tyre point and
                                 # least-squares forces; false = eqs. 13-18 (the paper)
limits:
  max_abs_torque_nm: 100.0
  max_abs_gyro_radps: 50.0
  max_abs_accel_mps2: 300.0
  max_stamp_gap_s: 0.05
