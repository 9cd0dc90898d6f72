# Static walk (paper Sec. IV: 0.1 m/s, toe contact). Lateral sequence LF -> RH -> RF -> LH with
# one leg in the air at a time (duty 0.85 > 0.75), so at least three legs are always in stance.
# Phases: a leg is in stance for phase in [0, duty), in swing after; phase_offset is the phase
# of each leg at t = 0 (order LF, RF, RH, LH).
name: walk
kind: legged
timing:
  period_s: 1.6
  duty_factor: 0.85
  phase_offset: [0.75, 0.25, 0.5, 0.0]
motion:
  speed_mps: 0.1
  stand_height_m: 0.25      # hip above the ground
  swing_height_m: 0.04      # toe clearance in swing
  body_sway_m: 0.05         # fore-aft sway: COM away from the support-triangle diagonal. With
                            # 0.04 the front toe diagonal to a hind leg that lifts off dropped to
                            # 5-10 N for ~40 ms (the body tips onto the other diagonal), below what
                            # the torques resolve; downhill -8 deg it lost contact (2.4-2.9
                            # touch-downs per cycle). 0.05 (tuning seeds 11, 12): slope -6 deg
                            # 95.7 -> 97.7 % overall, nominal 97.5 -> 98.7 %; 0.045: 97.2 %;
                            # 0.06: RMS 2.7 mm, rough 1.5 cm worse. Works 0.04-0.06.
stance:
  segment: toe              # toe tyre about G rolls on the ground
  foot_x_m: 0.0             # toe below the hip at mid-stance
start:
  delay_s: 0.2
  ramp_s: 1.0
  stop_time_s: 0            # 0: run until the simulation ends
swing:                      # toe swing shape (fractions of the swing), see ToeSwingProfile
  lift_fraction: 0.25       # faster lift: >= 12 mm within the first 10 % of the swing
  match_ground_speed: true  # toe keeps the stance's ground speed at lift-off / touch-down
  touchdown_height_m: 0.005 # soft loading: in the simulator the hip of a landing leg is ~5.5 mm
  load_fraction: 0.1        # low (3-leg sag); planned 5 mm high, lowered over 10 % of stance
limits:                     # measured (sim_server, 12 s, seed 1, sway 0.05): speed within 6 %, stance as planned
  stand_height_m: [0.20, 0.30]
  swing_height_m: [0.02, 0.08]
feedback:                   # IMU pitch only (attitude_feedback.hpp; the terrain is never read)
  foothold_pitch_gain: 1.5  # stance points move fore-aft by 1.5 x stand height x tan(pitch
  pitch_deadband_deg: 2.0   # beyond 2 deg, low-passed over 1 s), at most 4 cm: on a slope the
  filter_s: 1.0             # support follows the COM's line of gravity. Uphill 8 deg (seed 11):
  max_shift_m: 0.04         # trot 0.23 -> 0.37 m/s, hybrid 0.086 -> 0.124 m/s; gain 1.0 gave
                            # 0.34 m/s for the trot. Level ground stays inside the dead band.
  # Load feedback (load_feedback.hpp): each leg's vertical force from its torques (F = -J^-T tau),
  # against the mean of the planned stance legs. Tuned on rough_1cm / rough_2cm, seeds 11, 12.
  load_extend_rate_mps: 0.15 # a stance leg under 0.18 x the mean (from 6 % of its stance on)
  load_low_share: 0.18       # extends at up to 0.15 m/s until it carries 0.6 x the mean, at
  load_target_share: 0.6     # most 2.5 cm; above 2.5 x the mean it shortens (at most 1.5 cm).
  load_high_share: 2.5       # Level ground stays inside: a toe lands by 1 % of its stance and
  load_stance_from: 0.06     # is not below 0.18 x the mean from 3 % on (from 0: nominal -0.8
  load_stance_to: 1.0        # points), the fronts dip to 0.19 x at 16-18 % (low share 0.2:
  load_early_contact_n: 12   # nominal -0.4). Rough 1 cm lands late on a dip: from 6 % instead
  load_early_from: 0.5       # of 12 % cuts its truth gaps in planned stance by 60 %. Late
                             # swing: a toe above 12 N stops descending (level: < 6 N in swing).
                             # Low share 0.15 -> 0.18 and target 0.8 -> 0.6 (rough 1 cm, seeds
                             # 11 / 12): 97.17 / 97.14 -> 97.38 / 97.70 % overall; 0.18 / 0.8
                             # 97.15 / 97.34, 0.18 / 0.7 97.46 / 97.31, 0.17 / 0.8 97.16 / 97.10.
