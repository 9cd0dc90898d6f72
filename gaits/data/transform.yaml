# Transform scenario (not in the paper; the robot's own move, as its group's transform code
# does it while moving): roll in wheel mode at speed_mps, slow to transform.speed_mps and, still
# rolling, open all four linkages together (the contact runs wheel rim -> upper R -> lower R ->
# toe while the body rises to the legged gait's stand height and comes to rest), run the legged
# gait, then close the linkages while moving off (toe -> lower L -> upper L -> wheel rim) and
# roll on. No leg leaves the ground during a transformation.
name: transform
kind: transform
motion:
  speed_mps: 0.3            # wheel-mode speed
wheel:
  theta_deg: 17.0           # on the mechanical stop
transform:
  legged_gait: walk         # gait file run between the transformations
  speed_mps: 0.15           # body speed when the opening starts / the closing ends
  wheel_time_s: 3.0         # full-speed rolling before the first transformation
  legged_time_s: 8.0        # legged gait time, its start to its stop
  wheel_after_s: 4.0        # rolling after the second transformation
  contact_deg: 70           # wheel contact 70 deg round the rim when opening starts
  accel_mps2: 0.3
start:
  delay_s: 0.2
  ramp_s: 1.0
