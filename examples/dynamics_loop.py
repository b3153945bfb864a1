"""The floating-base dynamics on a batch of states, one call, the loop in C++: the inertia
matrices of 100,000 random poses, the generalized forces of a motion, and forward dynamics that
undoes them (a check any user can run).

    python examples/dynamics_loop.py
"""
import sys
import time

import numpy as np

import biped7
from biped7 import dynamics


def main():
    model = biped7.load_model()
    rng = np.random.default_rng(0)
    n = 100_000
    q = rng.uniform(-0.5, 0.5, (n, 9))
    q[:, 1] += 0.8  # the torso frame 0.8 m up
    qd = rng.uniform(-1, 1, (n, 9))
    qdd = rng.uniform(-3, 3, (n, 9))
    start = time.perf_counter()
    H = dynamics.mass_matrix(model, q)
    elapsed = time.perf_counter() - start
    print(f"H(q) of {n} states in {elapsed * 1e3:.1f} ms ({elapsed / n * 1e9:.0f} ns a state)")
    forces = dynamics.inverse(model, q, qd, qdd)
    # In the air the base is free: the joint torques of `forces` drive the robot with q̈ only when
    # its base rows are zero, so forward dynamics gives back q̈ only for the joint rows' share.
    qdd_back = dynamics.forward(model, q, qd, forces[:, 3:], left="free", right="free")
    residual = np.einsum("nij,nj->ni", H, qdd_back) + dynamics.bias(model, q, qd)
    worst = np.abs(residual[:, 3:] - forces[:, 3:]).max()
    print(f"forward after inverse: joint rows agree to {worst:.1e} N m, base rows {np.abs(residual[:, :3]).max():.1e}")
    return 0 if worst < 1e-6 else 1


if __name__ == "__main__":
    sys.exit(main())
