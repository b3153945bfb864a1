# Fig. 1.13: downhill slope lambda = -8 deg, moving ZMP, lowered hip.
# Downhill the front foot lands lower: with the default heel strike q_f = 0.2 rad the 0.6 m
# legs reach only about a 7 deg descent, so this scenario strikes at 0.3 rad (17 deg, within a
# human heel strike's 15-25 deg).
hip_motion: huang  # the chapter's hip, eqs. (9)-(10)
strike_angle: 0.3
hip_height_min: 0.50
hip_height_max: 0.52
terrain:
  - {type: slope, angle_deg: -8, steps: 6}
