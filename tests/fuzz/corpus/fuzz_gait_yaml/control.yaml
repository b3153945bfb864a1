control:
  controller: computed-torque
  mass_error: {torso: 0.3, left_thigh: -0.1}
  initial_error: {q: [0.01, 0, 0, 0, 0, 0], qd: [0, 0, 0, 0, 0, 0.1]}
  kp: 400
  kd: 40
  substeps: 4
