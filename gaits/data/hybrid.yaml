# Hybrid gait (paper Sec. IV: 0.12 m/s, stance mostly on the lower rims): a static walk whose
# legs are tilted back so that the lower L rim (the arc from the toe G up towards F on the
# front side of the leg) rolls on the ground in stance, like a wheel segment.
name: hybrid
kind: legged
timing:
  period_s: 1.1             # 0.8 s (before): true stance 0.4-0.5 of the cycle, 2-3 touch-downs
                            # per leg per cycle; it stalled at ground friction 0.4 (docs/gaits.md,
                            # "The hybrid's period and sway")
  duty_factor: 0.75
  phase_offset: [0.75, 0.25, 0.5, 0.0]
motion:
  speed_mps: 0.12
  stand_height_m: 0.178
  swing_height_m: 0.03      # lift of the rim centre in swing
  body_sway_m: 0.015        # fore-aft sway: COM away from the support-triangle diagonal
                            # (peak planned body acceleration 0.015 (4 pi / 1.1 s)^2 = 0.2 g)
stance:
  segment: lower_L          # front legs tilted back: the lower L rim (front side) rolls
  segment_hind: lower_R     # hind legs tilted forward (mirror): contacts symmetric about the COM
  theta_deg: 65             # linkage opening at mid-stance
start:
  delay_s: 0.2
  ramp_s: 1.0
  stop_time_s: 0
limits:                     # measured (sim_server, 12 s, seed 1, the 1.1 s period): 0.112 /
  stand_height_m: [0.178, 0.20] # 0.119 m/s at stand 0.178 / 0.20 m, 0.113 m/s at swing 0.02 m;
  swing_height_m: [0.02, 0.03]  # above 0.178 m the contact moves onto the toe (60 / 88 % of
                            # the contacts at 0.19 / 0.20 m; 76 % at 0.20 m with the 0.8 s
                            # period). With the 0.8 s period 0.16 m stand and 0.05 m swing did
                            # not plan (no fold of the linkage lifts the leg)
feedback:                   # IMU pitch only (attitude_feedback.hpp; the terrain is never read)
  foothold_pitch_gain: 0.35 # stance points move fore-aft by 0.35 x stand height x tan(pitch
  pitch_deadband_deg: 2.0   # beyond 2 deg, low-passed over 1 s), at most 4 cm: on a slope the
  filter_s: 1.0             # support follows the COM's line of gravity. Level ground stays
  max_shift_m: 0.04         # inside the dead band. Gain chosen with the 1.1 s period on slope
                            # +-6 deg, seed 11 (0 / 0.35 / 0.5 / 1.0 / 1.5: up 0.112 / 0.106 /
                            # 0.103 / 0.091 / 0.082 m/s, down 0.098 / 0.111 / 0.123 / 0.112 /
                            # 0.107 m/s; the slowest of the two is fastest at 0.25-0.35)
  min_rim_clearance_m: 0.010 # a leg's shift is reduced so that its upper rim stays 1 cm above
                            # its lower rim: opened further (front legs uphill, hind legs
                            # downhill) the rim rocks between both rims, ~0.1 m apart (docs/gaits.md;
                            # chosen on slope +-6 deg, seeds 11 / 12: 5 / 7.5 / 10 / 15 mm)
  # Load feedback (load_feedback.hpp): each leg's vertical force from its torques (F = -J^-T tau),
  # against the mean of the planned stance legs. Tuned on rough_2cm / rough_1.5cm, seeds 11, 12.
  load_extend_rate_mps: 0.8  # a stance leg under 0.15 x the mean extends at up to 0.8 m/s
  load_low_share: 0.15       # (proportional to the shortfall) until it carries 0.8 x the mean,
  load_target_share: 0.8     # at most 2 cm. Level ground stays outside the windows' triggers:
  load_high_share: 0         # the fronts bounce off after touch-down (about 0 from 5 to 20 % of
  load_max_extend_m: 0.02    # their stance), then carry at least 0.57 x the mean; the hinds carry
  load_stance_from: 0.25     # at least 0.52 x up to 60 % of their stance, then dip to 0 at 65-75 %
  load_stance_to: 1.0        # (the other hind lands): front window 25-100 %, hind 0-60 %. From
  load_stance_from_hind: 0.0 # 3 cm on, downhill 8 deg puts the hind legs on the toe (76-79 % of
  load_stance_to_hind: 0.6   # their contacts, RMS 11 mm against 3.6 mm with 2 cm)
  load_swing_contact_n: 30   # mid-swing (10-90 % of the swing): a leg above 30 N drags over a
  load_swing_lift_rate_mps: 0.2 # bump (rough 2 cm: a front leg's upper rim, 100-300 N) and lifts
  load_max_shorten_m: 0.02   # at 0.2 m/s, at most 2 cm (level ground: below 10 N there)
