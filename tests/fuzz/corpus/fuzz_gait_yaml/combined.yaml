# Fig. 1.15: a combined path, nominal hip, moving ZMP: level ground, down a -8 deg slope,
# level again, up a flight of stairs, and level to the end.
# As in slope-down-8.yaml the descent needs the steeper heel strike q_f = 0.3 rad; with it the
# swing heel needs a little more stair clearance (0.2 m instead of Table 1's 0.15 m) to land on
# the top tread without grazing it.
hip_motion: huang  # the chapter's hip, eqs. (9)-(10)
strike_angle: 0.3
terrain:
  - {type: level, steps: 2}
  - {type: slope, angle_deg: -8, steps: 4}
  - {type: level, steps: 2}
  - {type: stairs, riser: 0.1, clearance: 0.2, steps: 3}
  - {type: level, steps: 2}
