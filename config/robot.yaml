# Robot description: the leg-wheel transformable quadruped of leg_geometry.md / paper Table I.
# Read by every process (sim_server, estimator_service, tools). Lengths in m, masses in kg,
# angles in degrees (converted to radians at load). Every value is range-checked at load, and
# the linkage must close over [theta_min, theta_max]. Keys, ranges, units: docs/config.md.
linkage:
  R: 0.1                 # rim pitch radius
  r: 0.019               # tyre thickness (contact surface at R + r)
  rim_width: 0.03        # tyre width along y (simulation contact geometry)
  theta0_deg: 17         # wheel mode
  arc_HF_deg: 130        # upper rim arc
  arc_BC_deg: 101
  l1_over_R: 0.8         # OA
  l4_over_R: 0.882966335 # CD
  l5_over_R: 0.9         # AD
  l6_over_R: 0.4         # DE
leg_mass:                # per side of one leg; the leg is 2 x the sum
  crank: 0.04
  ade_bar: 0.03
  dc_bar: 0.04
  upper_rim: 0.17
  lower_rim: 0.06
body:
  mass: 19.0
  size: [0.62, 0.33, 0.17]
hips:                    # hip O_i at (+-x, +-y, z) from the body COM; order LF, RF, RH, LH
  x: 0.222
  y: 0.193
  z: 0.0
joint_limits:
  theta_min_deg: 17
  theta_max_deg: 160
  beta_min_deg: -180
  beta_max_deg: 180
motor:
  torque_limit_nm: 35.0
  speed_limit_radps: 30.0
gravity: 9.81
