# Uphill slope lambda = +10 deg, fixed ZMP (torso pitch found automatically, zmp_region auto:
# the central 80 % of the stance sole in single support).
# Why x_ed = x_sd = 0.20 m and H 0.55/0.57 m rather than Table 1's 0.23 m and 0.60/0.62 m: with
# Table 1's hip no torso motion within its range keeps the ZMP on the foot (it stays about 0.06 m
# behind the region in single support, every step); with x = 0.20 m the legs reach the 0.5 m step
# up the slope only with the hip lowered to 0.55/0.57 m (at 0.57/0.59 m they fall short).
# Uphill the hip joint limits also narrow the torso's range (the swing thigh lifts far forward).
hip_motion: huang  # the chapter's hip, eqs. (9)-(10)
x_ed: 0.20
x_sd: 0.20
hip_height_min: 0.55
hip_height_max: 0.57
zmp_mode: fixed
zmp_region: auto
terrain:
  - {type: slope, angle_deg: 10, steps: 6}
