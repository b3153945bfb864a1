"""The floating-base dynamics of the seven-link biped, H(q) q̈ + C(q, q̇) q̇ + G(q) = Sᵀτ + Jᵀλ
(the closed forms derived from the Lagrangian, eq. 31 of the chapter), on NumPy arrays.

q = [base_x, base_z, base_pitch, left_hip, left_knee, left_ankle, right_hip, right_knee,
right_ankle] in SI units and the URDF's joint convention. Every function takes one state, a (9,)
array, or a batch, an (N, 9) array, and loops over the batch in C++ (without the GIL for a batch
of 16 or more). A wrong shape or a value that is not finite raises
biped7.errors.InvalidInputError with the message biped7-cli gives ("q = nan (value 5 of 9) must
be a finite number"; in a batch "q[3] = ...").

    mass_matrix(model, q)              H(q): (9, 9) or (N, 9, 9)
    gravity(model, q)                  G(q): (9,) or (N, 9), at model.gravity
    bias(model, q, qd)                 C(q, q̇) q̇ + G(q)
    inverse(model, q, qd, qdd)         H q̈ + C q̇ + G, the generalized forces without contact
    forward(model, q, qd, tau, left="flat", right="flat")
                                       q̈ from the six joint torques, each foot free, flat,
                                       heel or toe (that point held by the ground)

Each takes `out=`: an array of the result's shape (float64, C-contiguous, writable) to write
the result into, and returns it. A new result of 10^5 mass matrices is 65 MB, and touching
fresh memory costs about half of computing them: a loop over batches should pass one `out`.
"""
from ._biped7 import bias, forward, gravity, inverse, mass_matrix

__all__ = ["mass_matrix", "gravity", "bias", "inverse", "forward"]
