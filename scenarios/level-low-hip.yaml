# Fig. 1.9: level ground, moving ZMP, lowered hip (H_min 0.50, H_max 0.52).
hip_height_min: 0.50
hip_height_max: 0.52
terrain:
  - {type: level, steps: 6}
