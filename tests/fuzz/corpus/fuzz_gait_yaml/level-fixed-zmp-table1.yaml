# (In scenarios/infeasible/: the walks here end with exit status 4 on purpose; tests that walk
# every scenarios/*.yaml do not look in this folder.)
# Level ground, fixed ZMP with Table 1's hip motion (x_ed = x_sd = 0.23 m, H 0.60/0.62 m): the
# status-4 example. No torso motion within the torso's range (+-0.35 rad, narrowed by the hip
# joint limits) keeps the ZMP in the central 80 % of the stance sole: biped7-cli walk ends with
# status 4 naming the step, the time and how far out the ZMP stays. level-fixed-zmp.yaml is the
# same walk with x_ed = x_sd = 0.20 m, which the torso can balance.
hip_motion: huang  # the chapter's hip, eqs. (9)-(10)
zmp_mode: fixed
zmp_region: auto
terrain:
  - {type: level, steps: 6}
