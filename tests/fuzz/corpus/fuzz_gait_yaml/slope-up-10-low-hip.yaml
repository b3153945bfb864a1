# Fig. 1.11: uphill slope lambda = +10 deg, moving ZMP, lowered hip.
hip_motion: huang  # the chapter's hip, eqs. (9)-(10)
hip_height_min: 0.50
hip_height_max: 0.52
terrain:
  - {type: slope, angle_deg: 10, steps: 6}
