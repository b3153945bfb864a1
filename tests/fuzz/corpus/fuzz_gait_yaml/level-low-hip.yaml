# Fig. 1.9: level ground, moving ZMP, lowered hip (H_min 0.50, H_max 0.52).
hip_motion: huang  # the chapter's hip, eqs. (9)-(10)
hip_height_min: 0.50
hip_height_max: 0.52
terrain:
  - {type: level, steps: 6}
