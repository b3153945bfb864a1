# Fig. 1.10: uphill slope lambda = +10 deg, moving ZMP, nominal hip.
hip_motion: huang  # the chapter's hip, eqs. (9)-(10)
terrain:
  - {type: slope, angle_deg: 10, steps: 6}
