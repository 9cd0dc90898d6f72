# Stair climb on toe footholds (the project's first climb; the paper's, with rims on the nosings,
# is climb.yaml): an open-loop static walk (lateral sequence,
# toe stance) whose footholds are planned on the treads, away from the risers and nosings,
# while the hips keep stand_height_m above the line through the tread centres and the body
# pitches with the stair, shifted fore-aft so that the COM stays over the support polygon of
# the three or four planned toes (without the shift the plan tips at the second riser). The stair must match the simulator's (config/sim.yaml
# terrain.stairs); the body COM starts at x = 0.
name: climb_toe
kind: climb
timing:
  period_s: 3.2             # long swings: the toe lifts 0.18 m onto a step
  duty_factor: 0.8
  phase_offset: [0.75, 0.25, 0.5, 0.0]
motion:
  speed_mps: 0.06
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
  com_margin_m: 0.0         #   support polygon of the planned footholds (more needs more reach)
  stance_press_m: 0.0       # toe targets this far below the tread in stance (keeps legs loaded)
  foothold_tilt: 0.0        # 0: footholds below the hips in the world, 1: along body -z
start:
  delay_s: 0.2
  ramp_s: 1.0
limits:                     # measured working range (seed 1, 3 steps); --stair-height /
  stair_rise_m: [0.08, 0.12]  #   --stair-depth outside it is refused. Climbs at run 0.30 m: rise
  stair_run_m: [0.30, 0.30]   #   0.08, 0.10, 0.12; also 0.08 / 0.40. Falls (body pitch over 30
                              #   deg): 0.12 / 0.32, 0.10 / 0.32, 0.12 / 0.40 (planned by the
                              #   adapted stride / stand height), 0.12 / 0.28. Not planned (toe
                              #   targets out of reach): 0.14 and 0.16 at 0.30
