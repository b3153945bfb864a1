# A balanced walk up a +10 deg slope, beside the chapter's slope-up-10.yaml: the hip's horizontal
# motion keeps the ZMP in the central 80 % of the stance sole (hip_motion: balanced, zmp_region:
# auto) at Table 1's T_c, T_d and D_s. The hip is lowered to H_min 0.55 m, H_max 0.57 m, which leaves
# the legs room to move it (Table 1's 0.60 / 0.62 m balance too: docs/reproduction.md).
hip_motion: balanced
hip_height_min: 0.55
hip_height_max: 0.57
terrain:
  - {type: slope, angle_deg: 10, steps: 6}
