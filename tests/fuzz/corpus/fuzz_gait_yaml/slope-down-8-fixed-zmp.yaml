# Fig. 1.14: downhill slope lambda = -8 deg, fixed ZMP (torso pitch found automatically,
# zmp_region auto: the central 80 % of the stance sole in single support).
# Downhill the front foot lands lower: with the default heel strike q_f = 0.2 rad the 0.6 m
# legs reach only about a 7 deg descent, so this scenario strikes at 0.3 rad (17 deg, within a
# human heel strike's 15-25 deg).
# Why x_ed = x_sd = 0.20 m and H 0.57/0.59 m rather than the chapter's nominal hip (Table 1:
# 0.23 m, 0.60/0.62 m): with the nominal hip no torso motion within its range keeps the ZMP on
# the foot (it stays about 0.06 m outside the region in single support, every step); with
# x = 0.20 m at H 0.60/0.62 m the legs cannot reach the step down the slope.
hip_motion: huang  # the chapter's hip, eqs. (9)-(10)
strike_angle: 0.3
x_ed: 0.20
x_sd: 0.20
hip_height_min: 0.57
hip_height_max: 0.59
zmp_mode: fixed
zmp_region: auto
terrain:
  - {type: slope, angle_deg: -8, steps: 6}
