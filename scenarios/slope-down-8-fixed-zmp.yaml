# Fig. 1.14: downhill slope lambda = -8 deg, fixed ZMP (torso pitch found automatically), nominal hip.
# Downhill the front foot lands lower: with the default heel strike q_f = 0.2 rad the 0.6 m
# legs reach only about a 7 deg descent, so this scenario strikes at 0.3 rad (17 deg, within a
# human heel strike's 15-25 deg).
strike_angle: 0.3
zmp_mode: fixed
zmp_region: auto
terrain:
  - {type: slope, angle_deg: -8, steps: 6}
