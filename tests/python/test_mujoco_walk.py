"""biped7's contact plant against MuJoCo's over whole walks: the same robot (the URDF as MJCF,
tools/mujoco/urdf_to_mjcf.py, with a ground plane and a sphere on each heel and toe), the same
start (the simulation's first row), the same torques: the feed-forward + PD controller
(control: {controller: feedforward-pd}), its feed-forward the plan's torques that biped7 applied
(recovered from the simulation's rows as tau - K_P (q_ref - q) - K_D (qd_ref - qd), the planned
rate qd_ref from the walk at the same instants) and its PD applied by this test to MuJoCo's own
state at the same 1 kHz, held over each period. Nothing of biped7's plant enters MuJoCo's run.

MuJoCo's contacts are soft (a spring-damper of time constant 2 ms on the penetration, solref):
a loaded point sinks (about 0.1 mm under the robot's weight here), a touchdown takes a few
milliseconds instead of biped7's instant rigid impact, and its friction cone is regularized
(a sticking foot creeps). The two runs therefore cannot agree to rounding; what the test
states is how near they stay:
- on the balanced gait neither falls, and over the whole walk MuJoCo's joints stay within
  JOINT_BOUND of biped7's and its base within BASE_BOUND: 1.6 to 2.5 times the largest
  differences measured (joints 0.0092 rad; the base's x 0.015 m, z 0.0012 m, pitch 0.0071 rad;
  a feed-forward 10 % too large in MuJoCo's run breaks them, pitch 0.025 rad), which changed
  by less than 10 % across MuJoCo's step (0.1 to 0.2 ms), contact time constant (1 to 4 ms) and
  sphere radius (0.5 to 2 mm): they come from the double supports, where the closed chain's
  internal force, which the rigid and the soft contacts resolve differently, moves the feet
  and the joints a little (docs/reproduction.md);
- on Table 1's gait (Huang's hip, the moving ZMP, which leaves the sole at t = 0.9 s) both
  fall, by the same test of a fall (contact_plant.hpp: the torso beyond fall_pitch, a knee,
  hip or the torso's top below the ground, a joint beyond its URDF velocity limit), within
  FALL_TIME_BOUND of each other (measured: the same control instant, 1.801 s, where the plan
  puts the robot's weight on a foot that is in the air and the feed-forward swings it away).
MuJoCo (PyPI mujoco-core) is a test-only dependency that .ci/run installs; where it is not
installed this test skips, saying so."""
import os
import sys
import xml.etree.ElementTree as ET

import numpy as np
import pytest

import biped7

mujoco = pytest.importorskip("mujoco", reason="MuJoCo not installed (pip install mujoco-core): the cross-check needs it")
sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "tools", "mujoco"))
from urdf_to_mjcf import Contacts, mjcf  # noqa: E402

JOINTS = ["left_hip", "left_knee", "left_ankle", "right_hip", "right_knee", "right_ankle"]
BASE = ["base_x", "base_z", "base_pitch"]
JOINT_BOUND = 0.015                  # [rad]
BASE_BOUND = np.array([0.03, 0.003, 0.015])  # base x, z [m], pitch [rad]
FALL_TIME_BOUND = 0.05               # [s]


def urdf_limits(path):
    """The torso's length (its visual cylinder) and each joint's velocity limit, from the URDF."""
    robot = ET.parse(path).getroot()
    torso = next(link for link in robot.findall("link") if link.get("name") == "torso")
    length = float(torso.find("visual/geometry/cylinder").get("length"))
    speed = {j.get("name"): float(j.find("limit").get("velocity")) for j in robot.findall("joint")
             if j.get("type") == "revolute"}
    return length, np.array([speed[j] for j in JOINTS])


def fallen(mj, data, torso_length, speed_limits, fall_pitch):
    """biped7's test of a fall (ContactPlant::fallen) on MuJoCo's state, on level ground."""
    q, qd = data.qpos, data.qvel
    if abs(q[2]) > fall_pitch or np.any(np.abs(qd[3:]) > speed_limits):
        return True
    top_z = q[1] + torso_length * np.cos(q[2])  # the pitch turns +z towards +x
    knees = [data.body(f"{side}_shank").xpos[2] for side in ("left", "right")]
    return top_z < 0 or data.body("torso").xpos[2] < 0 or min(knees) < 0


def mujoco_walk(model, config, run):
    """MuJoCo's run of `config`'s feed-forward + PD from `run`'s start: its base and joint
    trajectories at the control instants, up to its fall, and the fall's time (None)."""
    control = config.to_dict()["control"]
    period = control["control_period"]
    kp, kd = np.array(control["pd_kp"]), np.array(control["pd_kd"])
    t = run["t"]
    q = np.column_stack([run[c] for c in BASE] + [run[f"q_{j}"] for j in JOINTS])
    qd = np.column_stack([run[c + "d"] for c in BASE] + [run[f"qd_{j}"] for j in JOINTS])
    q_ref = np.column_stack([run[f"q_{j}_ref"] for j in JOINTS])
    plan = biped7.walk(model, config.replace(sample_period=period))
    assert np.array_equal(plan["t"][:len(t)], t)
    assert np.array_equal(np.column_stack([plan[f"q_{j}"] for j in JOINTS])[:len(t)], q_ref)
    qd_ref = np.column_stack([plan[f"qd_{j}"] for j in JOINTS])[:len(t)]
    tau = np.column_stack([run[f"tau_{j}"] for j in JOINTS])
    feedforward = tau - kp * (q_ref - q[:, 3:]) - kd * (qd_ref - qd[:, 3:])

    contacts = Contacts(friction=control["friction"])
    mj = mujoco.MjModel.from_xml_string(mjcf(biped7.bundled_urdf_path(), model.gravity, contacts))
    data = mujoco.MjData(mj)
    torso_length, speed_limits = urdf_limits(biped7.bundled_urdf_path())
    substeps = round(period / mj.opt.timestep)
    assert abs(substeps * mj.opt.timestep - period) < 1e-12
    data.qpos[:], data.qvel[:] = q[0], qd[0]
    mujoco.mj_forward(mj, data)
    states = []
    for k in range(len(t)):
        states.append(data.qpos.copy())
        if fallen(mj, data, torso_length, speed_limits, control["fall_pitch"]):
            return np.array(states), t[k]
        data.ctrl[:] = feedforward[k] + kp * (q_ref[k] - data.qpos[3:]) + kd * (qd_ref[k] - data.qvel[3:])
        for _ in range(substeps):
            mujoco.mj_step(mj, data)
    return np.array(states), None


def both(model, **gait):
    config = biped7.load_config().replace(control={"controller": "feedforward-pd", "plant": "contact"}, **gait)
    run = biped7.simulate(model, config)
    states, fall = mujoco_walk(model, config, run)
    ours = np.column_stack([run[c] for c in BASE] + [run[f"q_{j}"] for j in JOINTS])
    return run, ours, states, fall


@pytest.fixture(scope="module")
def model():
    return biped7.load_model()


def test_the_balanced_gait_walks_in_both_and_the_trajectories_agree(model):
    run, ours, theirs, fall = both(model)
    assert run.fall is None, f"biped7: {run.fall} at {run.fall_time} s"
    assert fall is None, f"MuJoCo fell at {fall} s"
    assert max(s.rms_error for s in run.steps) < 1e-3
    difference = np.abs(theirs - ours)
    print(f"balanced gait, {run['t'][-1]:.3f} s: largest difference joints {difference[:, 3:].max():.3g} rad, "
          f"base x {difference[:, 0].max():.3g} m, z {difference[:, 1].max():.3g} m, "
          f"pitch {difference[:, 2].max():.3g} rad")
    assert difference[:, 3:].max() < JOINT_BOUND
    assert np.all(difference[:, :3].max(axis=0) < BASE_BOUND)


def test_table_1s_gait_falls_in_both_near_the_same_time(model):
    run, ours, theirs, fall = both(model, hip_motion="huang")
    print(f"Table 1's gait: biped7 fell at {run.fall_time} s in step {run.fall_step} ({run.fall}), MuJoCo at {fall} s")
    assert run.fall is not None and fall is not None
    # The stance foot tips where the ZMP leaves the sole (0.9 s, step 0), the robot is lost
    # before the next step ends.
    assert 0.9 < run.fall_time and run.fall_step <= 1
    assert abs(fall - run.fall_time) < FALL_TIME_BOUND
    # Until then the two agree as on the balanced gait.
    before = run["t"][:len(theirs)] < 0.9
    assert np.abs(theirs - ours[:len(theirs)])[before, 3:].max() < JOINT_BOUND
