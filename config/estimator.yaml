# Contact estimator (issue 5). One set of values for every gait. SI units except angles in
# degrees (converted at load). Every key is range-checked; unknown keys are rejected.
sample_period_s: 0.001
observer:
  cutoff_hz: 30.0              # GMO cut-off, lambda = 2 pi f
  detector_cutoff_hz: 0.0      # faster channel for the detectors; 0 = cutoff_hz
  warmup_time_constants: 5.0   # status kEstimateWarmUp for this many 1/lambda after a reset
velocity:                      # steady-state Kalman filter per encoder coordinate
  encoder_noise_rad: 0.0015
  accel_noise_radps2: 300.0
attitude:
  time_constant_s: 0.05        # complementary filter gyro/attitude; 0 = raw attitude
detector:
  mode: final                  # paper | final
  eps_tau_beta_nm: 1.5
  eps_force_n: 15.0
  min_drm_dtheta_m: 0.02
  score_slope: 8.0
  exit_score: 0.85              # final: stance kept until the score falls below this
  p_touchdown: 0.3
  p_liftoff: 0.3
  p_enter: 0.7
  p_exit: 0.3
  min_stance_s: 0.0
  min_swing_s: 0.0
localisation:
  enabled: true
  search: fast                 # fast | brute
  grid_step_deg: 5.0
  upper_rim_max_deg: 135.0
  torque_weight: 0.3
  min_jacobian_cond: 0.001
  tangential_force_weight: 0.01 # + kappa F_t^2 per leg (prior: force along the normal); 0 = paper
  height_weight: 20000.0        # + kappa_h max(0, z - z_lowest)^2, N^2/m^2; 0 = off (paper)
  continuity_weight: 1000000.0 # + kappa_p min(|p - p_prev|, cap)^2, N^2/m^2; 0 = off (paper)
  continuity_cap_m: 0.02
  friction_cone_mu: 1.5         # unilateral contact + friction cone on candidates; 0 = off (paper)
  refine: true
  refine_iterations: 8
limits:
  max_abs_torque_nm: 100.0
  max_abs_gyro_radps: 50.0
  max_abs_accel_mps2: 300.0
  max_stamp_gap_s: 0.05
