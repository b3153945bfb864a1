# Fig. 1.8: level ground, moving ZMP, nominal hip (H_min 0.60, H_max 0.62). Table 1 otherwise.
hip_motion: huang  # the chapter's hip, eqs. (9)-(10)
terrain:
  - {type: level, steps: 6}
