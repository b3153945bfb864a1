# A balanced walk the combined path of Fig. 1.15 (level, -8 deg slope, level, stairs up, level), beside the chapter's combined.yaml: the hip's horizontal
# motion keeps the ZMP in the central 80 % of the stance sole (hip_motion: balanced, zmp_region:
# auto) at Table 1's T_c, T_d and D_s. The hip is lowered to H_min 0.55 m, H_max 0.57 m, which leaves
# the legs room to move it (Table 1's 0.60 / 0.62 m balance too: docs/reproduction.md).
hip_motion: balanced
hip_height_min: 0.55
hip_height_max: 0.57
strike_angle: 0.3
terrain:
  - {type: level, steps: 2}
  - {type: slope, angle_deg: -8, steps: 4}
  - {type: level, steps: 2}
  - {type: stairs, riser: 0.1, clearance: 0.2, steps: 3}
  - {type: level, steps: 2}
