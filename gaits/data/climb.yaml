# Stair climb with the rim on the edge, as the paper's climb (Sec. IV: "the robot utilizes its
# upper rim for contact"), planned as a stop-and-shift sequence after the robot group's
# StairClimb (gaits/src/rim_climb_plan.cpp): one leg swings at a time while the body stands;
# before each swing the body shifts on all four legs until the COM is com_margin_m inside the
# other three's triangle. At every riser a leg lays an upper rim on the nosing from above (the
# contact normal within edge_normal_deg of the vertical) or, where its waiting toe's rim runs
# into the nosing, takes the nosing on that rim in stance and turns over it; toes on the treads
# in between. Measured (seeds 1-3, 11, 12; open loop, so the seeds change only the noise): the
# default 3 x 0.12 m stair climbed, steps_climbed 3, no fall, 106.5 s; 13.0 % of the stance
# samples on an upper rim; final detector 98.0 / 92.3-92.5 %, contact RMS 28-29 mm. Rises 0.11 and
# 0.12 m at runs 0.25-0.30 m climb too (seed 11; 0.12 / 0.25 m seeds 1-3: 13.0 % upper rim, final
# 98.3 / 93.5-93.6 %, RMS 42-43 mm). Details and what does not plan: docs/gaits.md, "The climbs".
# The stair must match the simulator's (config/sim.yaml terrain.stairs); the body COM
# starts at x = 0.
name: climb
kind: climb
timing:
  period_s: 2.0             # unused by the sequence (timing: climb.swing_time_s, speed_mps)
  duty_factor: 0.8
  phase_offset: [0.75, 0.25, 0.5, 0.0]
motion:
  speed_mps: 0.10           # body speed in the shifts (the plan's mean, 0.015, is reported)
  stand_height_m: 0.27
  swing_height_m: 0.03      # toe clearance above the higher of the two treads
stance:
  segment: toe
  foot_x_m: 0.0
stairs:
  num_steps: 3
  rise_m: 0.12
  depth_m: 0.30
  start_x_m: 0.6            # x of the first riser in the world
  top_depth_m: 1.5
climb:
  edge_margin_m: 0.13       # a waiting toe's centre this far in front of a riser face
  nosing_margin_m: 0.04     # and this far behind a tread's front edge
  end_x_m: 0                # 0: stop with the rear hips 0.15 m past the last nosing
  pitch_gain: 1.0
  keep_com_inside: true     # (the sequence always does)
  com_margin_m: 0.04        # COM this far inside the three stance legs' triangle at every swing
  stance_press_m: 0.0       # toe targets this far below the tread in stance (keeps legs loaded)
  foothold_tilt: 0.0        # 0: footholds below the hips in the world, 1: along body -z
  rim_on_edge: true         # the stop-and-shift sequence with rims on the nosings
  edge_before_m: 0.10       # a rim is laid on a nosing from above once the hip is within
  edge_after_m: 0.10        #   [-edge_before_m, +edge_after_m] of the riser
  edge_radius_m: 0.01       # nosing rounding (sim.yaml terrain.stairs.edge_radius)
  stride_m: 0.12            # a new foothold lies stride_m / 2 ahead of the hip
  swing_time_s: 1.0
  edge_normal_deg: 25       # rim laid from above: nosing normal within this of the vertical
  closed_loop: false        # the closed loop does not follow a rim met in stance: keep off
start:
  delay_s: 0.2
  ramp_s: 1.0
limits:                     # measured (seed 11, 3 steps, no fall); others are refused
  stair_rise_m: [0.11, 0.12]  # runs 0.25-0.30 at both; 0.10 climbs at 0.25, 0.28-0.30 but falls
                              #   at 0.26 and 0.27; 0.14, 0.16 at 0.30 do not plan (stalls)
  stair_run_m: [0.25, 0.30]   # 0.35, 0.40 do not plan; on stairs over 22 deg the body pitches 22
