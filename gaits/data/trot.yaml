# Trot (paper Sec. IV: 0.4 m/s): diagonal pairs LF+RH and RF+LH, half a period apart. Duty 0.65
# (both pairs down for 0.15 of each half cycle): in the simulator duty 0.55-0.62 pitched and
# slipped (0.25-0.32 m/s for 0.4 commanded), 0.65 tracks the speed within 5 %.
name: trot
kind: legged
timing:
  period_s: 0.5
  duty_factor: 0.65
  phase_offset: [0.0, 0.5, 0.0, 0.5]   # LF, RF, RH, LH
motion:
  speed_mps: 0.4
  stand_height_m: 0.25
  swing_height_m: 0.04
stance:
  segment: toe
  foot_x_m: 0.0
start:
  delay_s: 0.2
  ramp_s: 1.0
  stop_time_s: 0
swing:                      # toe swing shape (fractions of the swing), see ToeSwingProfile
  lift_fraction: 0.25       # faster lift: >= 12 mm within the first 10 % of the swing
  match_ground_speed: true  # toe keeps the stance's ground speed at lift-off / touch-down
  approach_height_m: 0.005  # touch-down approach: the last 10 % of the swing lowers the toe
  approach_fraction: 0.1    # slowly from 5 mm (an early touch-down is soft). Without it the trot
                            # was on the edge of a bouncing mode (2 touch-downs per cycle, hind
                            # toes ramming ~750 N, front toes slipping back): with a 2-4 kg
                            # payload or friction 1.2 it fell into it and ran 0.19-0.23 m/s.
  touchdown_height_hind_m: 0.006  # soft loading of the hind legs: the body pitches nose-up and
  load_fraction: 0.3        # sags, a hind hip is ~6 mm low at touch-down; the hind swing ends
                            # 6 mm high and the toe is lowered over 30 % of the stance (fronts:
                            # no offset). Without it the hind toes rammed the ground (~265 N) and
                            # bounced (2 touch-downs per cycle). Raising the front touch-down
                            # (4 mm) instead also ends the bouncing, but the fronts then land
                            # late (true stance 0.50) and the diagonals agree only 67 %.
limits:                     # measured (sim_server, 12 s, seed 1): at stand height 0.26 the trot
  stand_height_m: [0.22, 0.25]  # runs 0.22 m/s for 0.4 (hind legs in stance 0.38 of 0.65)
  swing_height_m: [0.02, 0.08]
