# Wheel mode (not in the paper): theta held just above theta0 = 17 deg so the four rims form one
# circle of radius R + r; every leg turns beta continuously, speed = (R + r) * |beta_dot|.
name: wheel
kind: wheel
motion:
  speed_mps: 0.3
wheel:
  theta_deg: 17.0           # on the mechanical stop (sim.yaml motor.mechanical_stop): one circle
start:
  delay_s: 0.2
  ramp_s: 1.0
  stop_time_s: 0
