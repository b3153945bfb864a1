# Level ground, fixed ZMP (torso pitch found automatically, zmp_region auto: the central 80 % of
# the stance sole in single support), nominal hip heights H_min 0.60 m, H_max 0.62 m.
# Why x_ed = x_sd = 0.20 m and not Table 1's 0.23 m: with 0.23 m the hip sweeps 0.46 m of the
# 0.5 m step inside the double support and must brake and speed up hard in single support; no
# torso motion within +-0.35 rad can then keep the ZMP on the foot (biped7-cli walk on
# infeasible/level-fixed-zmp-table1.yaml ends with status 4: the ZMP stays 0.064 m outside the
# region in single support). With 0.20 m the hip accelerates less and the torso holds the region
# at every sample.
hip_motion: huang  # the chapter's hip, eqs. (9)-(10)
x_ed: 0.20
x_sd: 0.20
zmp_mode: fixed
zmp_region: auto
terrain:
  - {type: level, steps: 6}
