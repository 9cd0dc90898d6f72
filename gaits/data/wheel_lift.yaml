# Wheel mode with one leg lifted on purpose (not in the paper; the robot does it before a
# transformation): roll, stop after whole wheel turns, the three other legs open and tilt so the
# body rises by lift.height_m with the COM inside their support triangle (the two legs beside
# the lifted one move their contacts lift.shift_m towards its end), the lifted wheel leaves the
# ground, is held there, put down again, and the robot rolls on.
name: wheel_lift
kind: wheel_lift
motion:
  speed_mps: 0.3
wheel:
  theta_deg: 17.0           # on the mechanical stop
lift:
  leg: LF
  height_m: 0.03            # body rise = clearance of the lifted wheel
  shift_m: 0.05
  roll_time_s: 2.0
  open_s: 1.5
  hold_s: 2.0
  roll_after_s: 2.0
  accel_mps2: 0.3
  # beta back at the rolling phase after 0.8 of the closing, before the lifted wheel touches
  # (the support legs' theta sags under the load: it touches at about 0.85 of the closing, and
  # with 1.0 the two legs beside it stayed 1.4 deg behind, their diagonal rocking while rolling
  # on; 0.7-0.85 give 0.01-0.05 deg, 0.9 0.27 deg)
  beta_return_fraction: 0.8
start:
  delay_s: 0.2
  ramp_s: 1.0
