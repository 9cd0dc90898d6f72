# Wheel mode over obstacles (not in the paper): the wheel gait at 0.3 m/s over the simulator's
# obstacle course (sim_server picks terrain.type obstacles for this scenario, drawn from the
# run's seed: a 2 cm full-width bump, 4 and 6 cm bumps under one wheel track, then two 4 cm
# platforms with a 10 cm gap; docs/simulation.md), where wheels really leave the ground at the
# drops and while one track climbs (the rigid chassis then rests on three wheels).
name: wheel_obstacles
kind: wheel
motion:
  speed_mps: 0.3
wheel:
  theta_deg: 17.3           # held 0.3 deg off the mechanical stop by the motors: the theta
                            # motors then carry the rim's normal load (a torque signature)
                            # and the robot rests less on one diagonal (measured, seed 11)
start:
  delay_s: 0.2
  ramp_s: 1.0
  stop_time_s: 0
