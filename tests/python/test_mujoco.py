"""biped7's dynamics against MuJoCo's, an independent implementation (recursive, in its own
generalized coordinates): the URDF as MJCF (tools/mujoco/urdf_to_mjcf.py), and at random states
MuJoCo's joint-space inertia M(q) and bias forces C(q, q̇) q̇ + G(q) against biped7's
mass_matrix and bias, to 1e-12 of their size. MuJoCo (PyPI mujoco-core) is a test-only
dependency that .ci/run installs; where it is not installed this test skips, saying so."""
import os
import sys

import numpy as np
import pytest

import biped7

mujoco = pytest.importorskip("mujoco", reason="MuJoCo not installed (pip install mujoco-core): the cross-check needs it")
sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "tools", "mujoco"))
from urdf_to_mjcf import mjcf  # noqa: E402


@pytest.fixture(scope="module")
def models():
    model = biped7.load_model()
    mj = mujoco.MjModel.from_xml_string(mjcf(biped7.bundled_urdf_path(), model.gravity))
    return model, mj, mujoco.MjData(mj)


def test_the_mjcf_has_biped7s_coordinates_and_masses(models):
    model, mj, _ = models
    names = [mj.joint(i).name for i in range(mj.njnt)]
    assert names == ["base_x", "base_z", "base_pitch", "left_hip", "left_knee", "left_ankle",
                     "right_hip", "right_knee", "right_ankle"]
    assert mj.nq == mj.nv == 9
    assert sum(mj.body_mass) == pytest.approx(model.total_mass, rel=1e-15)


def test_mass_matrix_and_bias_equal_mujocos(models):
    model, mj, data = models
    rng = np.random.default_rng(17)
    q = rng.uniform(-1.2, 1.2, (300, 9))
    qd = rng.uniform(-3, 3, (300, 9))
    H = biped7.dynamics.mass_matrix(model, q)
    bias = biped7.dynamics.bias(model, q, qd)
    gravity = biped7.dynamics.gravity(model, q)
    M = np.zeros((9, 9))
    for k in range(len(q)):
        data.qpos[:], data.qvel[:] = q[k], qd[k]
        mujoco.mj_forward(mj, data)
        mujoco.mj_fullM(mj, data, M)
        assert np.abs(M - H[k]).max() <= 1e-12 * np.abs(H[k]).max(), k
        assert np.abs(data.qfrc_bias - bias[k]).max() <= 1e-12 * max(1.0, np.abs(bias[k]).max()), k
        data.qvel[:] = 0
        mujoco.mj_forward(mj, data)
        assert np.abs(data.qfrc_bias - gravity[k]).max() <= 1e-12 * max(1.0, np.abs(gravity[k]).max()), k
