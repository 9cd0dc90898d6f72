# Simulation settings for sim_server (physics, solver, motors, sensors, terrain). Angles in
# degrees at this edge only; everything else SI. Every value is range-checked at load.
# Keys, defaults, ranges and units: docs/config.md (this file sets every key).
physics:
  control_rate_hz: 1000      # sensor / command / truth rate (one Step())
  substeps: 1                # physics steps per control tick (dt = 1 / (rate * substeps))
  solver_iterations: 20       # PGS iterations (warm-started; the maximum when adaptive)
                              # (off the stops; on a stop see stop_solver)
  min_solver_iterations: 10   # < solver_iterations: adaptive (minimum while closures are good)
  adaptive_closure_threshold_m: 3.0e-5  # closure error that switches to the full count
  adaptive_hold_steps: 50     # steps the full count is kept after that
  erp_closure: 0.9           # solver m_erp: loop closures and the hip fixed constraints
  erp_contact: 0.2           # solver m_erp2: contacts
  erp_friction: 0.2          # solver m_frictionERP
  two_friction_directions: true
  closure_max_impulse_ns: 1.0  # blow-up guard only (impulse = force x dt)
  residual_threshold_ns: 0.0 # stop PGS early when no row impulse changes more than this, N s
  friction_warmstart: 0.0    # friction rows also start from this fraction of last impulse
  warmstart: 0.85           # articulated warm starting factor of all multibody rows (0: off)
  wheel_warmstart: 0.2       # the same while a leg rests on its theta_min stop (wheel mode):
                             # warm-started closures pump the rolling linkage (contact chatter)
  solver: pgs                # pgs | adaptive (Dantzig instead of the full PGS count) | dantzig
  stop_solver: dantzig       # while a leg rests on a mechanical stop (wheel mode, theta_max):
                             # the direct Dantzig MLCP solver, exact closures (or pgs)
  wheel_solver_iterations: 80  # PGS iterations on the theta_min stop (stop_solver pgs, or
                             # Dantzig's fallback; the rim junction G needs converged closures)
  dantzig_cfm: 1.0e-6        # CFM while Dantzig runs: the rows on the stop are nearly
                             # dependent (1e-8: inaccurate impulses, rolling ripple 50-70 %)
  hip_mount_mass: 0.5        # part of the 19 kg body carried by each leg's hip mount, kg
motor:
  kp: 200.0                  # N m / rad
  ki: 0.0                    # N m / (rad s)
  kd: 2.0                    # N m s / rad
  integral_limit_nm: 5.0     # |ki * integral| clamp
  mechanical_stop: true      # hard stop row at theta_min (wheel mode rests on it)
  theta_stop_preload_deg: 0.0  # a command at theta_min: PID target this far below the stop
                             # (preloads of 0.5-2 deg measured: rolling ripple 12 -> 14 %)
  theta_stop_margin_deg: 0.0 # commands are clamped to theta >= theta_min + margin (wheel
                             # mode is held by the PID); a hard stop at theta_max is simulated
  # Friction in every motor joint, against the crank velocity phidot (robustness tests; the
  # torque sensors read the motor torque before it): coulomb tanh(phidot / smoothing) +
  # viscous phidot. 0: none.
  joint_friction:
    coulomb_nm: 0.0          # N m, [0, 2]
    viscous_nms: 0.0         # N m s/rad, [0, 1]
    coulomb_smoothing_radps: 0.2  # rad/s
sensors:
  seed: 1
  gyro_sigma: 0.01           # rad/s (paper Table III)
  accel_sigma: 0.008         # m/s^2
  attitude_sigma: 0.00873    # rad
  encoder_sigma: 0.0015      # rad
  torque_sigma: 0.01         # N m
  # Sensor conditions (robustness tests, scripts/robustness); these defaults are the ideal
  # sensors above. Each sigma times its scale (>= 0, <= 20):
  noise_scale: {encoder: 1.0, torque: 1.0, gyro: 1.0, accel: 1.0, attitude: 1.0}
  gyro_bias_radps: 0.0       # constant bias on every gyro axis, rad/s, [-1, 1]
  accel_bias_mps2: 0.0       # constant bias on every accelerometer axis, m/s^2, [-5, 5]
  # Torque feedback = (1 + torque_constant_error) applied + torque_offset_nm + noise; a list of
  # 8 (order of the motor angles): N m in [-5, 5], [-0.5, 0.5]
  torque_offset_nm: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
  torque_constant_error: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
terrain:
  type: flat                 # flat | stairs | obstacles
  friction: 0.8              # ground friction coefficient, [0.05, 3]
  restitution: 0.0
  slope_deg: 0.0             # flat type: ground z = tan(slope) x, > 0 uphill along +x, [-20, 20]
  rough:                     # flat type: seeded heightfield (heights from the run's seed)
    rms_m: 0.0               # RMS height, m, [0, 0.05]; 0: smooth ground
    correlation_m: 0.2       # heights' correlation falls to 1/e over this distance, m
    grid_m: 0.02             # grid spacing, m (<= correlation / 2)
    x_min_m: -3.0            # extent of the grid in {W}, m
    x_max_m: 12.0
    half_width_m: 1.5
    flat_until_x_m: 0.4      # flat before this x (the spawn), rough from x + blend on
    blend_m: 0.6
  stairs:
    count: 3
    height: 0.12
    depth: 0.30
    start_x: 0.6             # x of the first riser in {W}
    edge_radius: 0.01        # box collision margin (rounded edges)
payload:                     # fixed to the body, simulator only (the estimator is never told)
  mass_kg: 0.0               # kg, [0, the robot's mass]; 0: none
  com_offset_m: [0.0, 0.0, 0.0]  # its centre of mass in {B}, m
  size_m: [0.1, 0.1, 0.1]    # its inertia: a solid box of this size in {B}, m (concentrated)
motion_variation:            # seeded speed profile / gait timing jitter (from the run's seed)
  rate_amplitude: 0.0        # the command clock's rate stays within 1 +- this, [0, 0.2]; 0: off
  period_s: 4.0              # mean period of the variation, s
truth:
  contact_threshold_n: 1.0
  fall_tilt_deg: 30
  fall_height_m: 0.08
