# Hybrid gait (paper Sec. IV: 0.12 m/s, stance mostly on the lower rims): a static walk whose
# legs are tilted back so that the lower L rim (the arc from the toe G up towards F on the
# front side of the leg) rolls on the ground in stance, like a wheel segment.
name: hybrid
kind: legged
timing:
  period_s: 0.8
  duty_factor: 0.75
  phase_offset: [0.75, 0.25, 0.5, 0.0]
motion:
  speed_mps: 0.12
  stand_height_m: 0.178
  swing_height_m: 0.03      # lift of the rim centre in swing
  body_sway_m: 0.03         # fore-aft sway: COM away from the support-triangle diagonal
stance:
  segment: lower_L          # front legs tilted back: the lower L rim (front side) rolls
  segment_hind: lower_R     # hind legs tilted forward (mirror): contacts symmetric about the COM
  theta_deg: 65             # linkage opening at mid-stance
start:
  delay_s: 0.2
  ramp_s: 1.0
  stop_time_s: 0
limits:                     # measured (sim_server, 12 s, seed 1): speed within 12 % over this
  stand_height_m: [0.178, 0.20] # range, but the true stance fraction is 0.4-0.6 against the
  swing_height_m: [0.02, 0.03]  # planned 0.75 at every height (sim_server warns); 0.16 m stand
                            # and 0.05 m swing do not plan (no fold of the linkage lifts the leg)
feedback:                   # IMU pitch only (attitude_feedback.hpp; the terrain is never read)
  foothold_pitch_gain: 1.5  # stance points move fore-aft by 1.5 x stand height x tan(pitch
  pitch_deadband_deg: 2.0   # beyond 2 deg, low-passed over 1 s), at most 4 cm: on a slope the
  filter_s: 1.0             # support follows the COM's line of gravity. Uphill 8 deg (seed 11):
  max_shift_m: 0.04         # trot 0.23 -> 0.37 m/s, hybrid 0.086 -> 0.124 m/s; gain 1.0 gave
                            # 0.34 m/s for the trot. Level ground stays inside the dead band.
  min_rim_clearance_m: 0.010 # a leg's shift is reduced so that its upper rim stays 1 cm above
                            # its lower rim: opened further (front legs uphill, hind legs
                            # downhill) the rim rocks between both rims, ~0.1 m apart (docs/gaits.md;
                            # chosen on slope +-6 deg, seeds 11 / 12: 5 / 7.5 / 10 / 15 mm)
