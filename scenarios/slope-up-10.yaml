# Fig. 1.10: uphill slope lambda = +10 deg, moving ZMP, nominal hip.
terrain:
  - {type: slope, angle_deg: 10, steps: 6}
