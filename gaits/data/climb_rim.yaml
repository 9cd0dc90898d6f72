# Stair climb with the rim on the edge, as the paper's climb (Sec. IV: "the robot utilizes its
# upper rim for contact"): the static walk of climb.yaml, but at every riser each leg lays its
# front upper rim on the nosing for one stance and pivots over it (climb.rim_on_edge); the other
# footholds are toes on the treads. Planned on the default 3 x 0.12 m stair (all twelve rim
# stances, 19 % of the planned stance samples on an upper rim); in the simulator it does NOT
# climb: seeds 1-3 (open loop, so alike), no fall, steps_climbed 0, 13.3 % upper-rim stance; the
# front legs get over the first riser, then the body slides back at the second. Measured in
# truth.csv: the robot stands on a diagonal pair half the time on the flat (the three-leg COM
# sits on the support triangle's diagonal, com_margin_m 0; 0.03-0.05 does not plan), and the
# pivoting rims push back on the nosings (mean (-40, 65) N in x, z; backward 89 % of the time).
# climb.closed_loop (leg odometry, re-anchored stances, waits for touch-downs) falls on seeds
# 1-3, so it is off. Details: docs/gaits.md, "The climbs".
# The stair must match the simulator's (config/sim.yaml terrain.stairs); the body COM
# starts at x = 0.
name: climb_rim
kind: climb
timing:
  period_s: 2.0             # short strides: a rim pinned on a nosing pivots over ~0.1 m of hip travel
  duty_factor: 0.8
  phase_offset: [0.75, 0.25, 0.5, 0.0]
motion:
  speed_mps: 0.10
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
  edge_margin_m: 0.13       # toe centre at least this far in front of a riser face
  nosing_margin_m: 0.04     # and this far behind a tread's front edge
  end_x_m: 0                # 0: stop with the rear hips 0.15 m past the last nosing
  pitch_gain: 1.0
  keep_com_inside: true     # shift the body fore-aft so the COM stays com_margin_m inside the
  com_margin_m: 0.04        #   support polygon of the planned footholds (more needs more reach)
  stance_press_m: 0.0       # toe targets this far below the tread in stance (keeps legs loaded)
  foothold_tilt: 0.0        # 0: footholds below the hips in the world, 1: along body -z
  rim_on_edge: true         # a leg whose touch-down hip is within [-edge_before_m, edge_after_m]
  edge_before_m: 0.06       #   of a riser it has not climbed rests an upper rim on its nosing
  edge_after_m: 0.10
  edge_radius_m: 0.01       # nosing rounding (sim.yaml terrain.stairs.edge_radius)
  stride_m: 0.12
  swing_time_s: 1.0
  edge_normal_deg: 25
  closed_loop: false        # true: re-anchor stances on leg odometry, wait for touch-downs (measured worse)
start:
  delay_s: 0.2
  ramp_s: 1.0
limits:                     # the stairs it plans on (it climbs none yet); others are refused
  stair_rise_m: [0.10, 0.12]  # below 0.12 no upper rim rests on a nosing or the toes go out
  stair_run_m: [0.30, 0.30]   #   of reach; 0.28 and 0.32 fail at some rise in that range
