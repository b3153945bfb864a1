# Stairs down: riser -0.1 m (a negative riser descends), clearance 0.15 m.
hip_motion: huang  # the chapter's hip, eqs. (9)-(10)
terrain:
  - {type: level, steps: 2}
  - {type: stairs, riser: -0.1, clearance: 0.15, steps: 4}
  - {type: level, steps: 2}
