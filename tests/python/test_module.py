"""biped7 from Python: the walk's arrays against the CLI's CSV, bit for bit; the batched dynamics
against the C++ results (the CLI's `dynamics`, %.17g) and against each other (forward after
inverse); bad inputs raising the documented exception with the CLI's message."""
import math

import numpy as np
import pytest

import biped7
from biped7 import dynamics
from biped7.errors import Error, InfeasibleError, InvalidInputError
from helpers import WORD_COLUMNS, read_csv, runs_without_the_gil, same_bits

SHORT_WALK = {"terrain": [{"type": "level", "steps": 3}]}


@pytest.fixture(scope="module")
def model():
    return biped7.load_model()


@pytest.mark.parametrize("detail", [False, True])
def test_walk_arrays_equal_the_cli_csv_bit_for_bit(model, run_cli, tmp_path, detail):
    config = tmp_path / "walk.yaml"
    config.write_text("terrain: [{type: level, steps: 3}]\n")
    status, _, err = run_cli("walk", "-q", "--config", str(config), "-o", "walk.csv", *(["--detail"] if detail else []))
    assert status == 0, err
    header, expected = read_csv(tmp_path / "walk.csv")
    gait = biped7.walk(model, biped7.load_config(config), detail=detail)
    assert gait.columns == header
    assert sorted(gait.keys()) == sorted(header)
    for name in header:
        if name in WORD_COLUMNS:
            assert list(gait[name]) == list(expected[name]), name
        else:
            assert gait[name].dtype == np.float64
            assert same_bits(gait[name], expected[name]), name


def test_walk_summary_is_the_clis(model, run_cli, tmp_path):
    status, _, err = run_cli("walk", "-o", "walk.csv")
    assert status == 0, err
    gait = biped7.walk(model)
    # The CLI prints the stability margin to 0.1 mm and its time to the millisecond.
    line = f"stability margin {gait.summary.min_margin:.4f} m at t = {gait.summary.min_margin_time:.3f} s"
    assert line in err, (line, err)
    assert gait.summary.samples == len(gait["t"])
    assert gait.summary.peak_knee_torque == pytest.approx(np.abs(np.r_[gait["tau_left_knee"], gait["tau_right_knee"]]).max(), rel=0, abs=0)


def test_config_from_dict_is_validated_as_a_file_with_the_same_message(run_cli, tmp_path):
    (tmp_path / "g.yaml").write_text("step_lenght: 0.5\n")
    status, _, err = run_cli("walk", "--config", "g.yaml", "-o", "out.csv")
    assert status == 3
    cli_message = err.strip().removeprefix("biped7-cli: error: ")
    with pytest.raises(InvalidInputError) as e:
        biped7.config_from_dict({"step_lenght": 0.5}, source="g.yaml")
    assert str(e.value) == cli_message
    assert e.value.status == 3 and isinstance(e.value, ValueError)


@pytest.mark.parametrize("yaml_text, values", [
    ("step_length: -0.5\n", {"step_length": -0.5}),
    ("cycle_time: .nan\n", {"cycle_time": float("nan")}),
    ("terrain: [{type: slope, angle: 95}]\n", {"terrain": [{"type": "slope", "angle": 95}]}),
])
def test_bad_values_raise_the_clis_message(run_cli, tmp_path, yaml_text, values):
    (tmp_path / "g.yaml").write_text(yaml_text)
    status, _, err = run_cli("walk", "--config", "g.yaml", "-o", "out.csv")
    assert status == 3, err
    with pytest.raises(InvalidInputError) as e:
        biped7.config_from_dict(values, source="g.yaml")
    assert str(e.value) == err.strip().removeprefix("biped7-cli: error: ")


def test_an_infeasible_walk_raises_infeasible_error_with_the_clis_message(model, run_cli, tmp_path):
    (tmp_path / "g.yaml").write_text("hip_motion: huang\nstep_length: 1.2\n")
    status, _, err = run_cli("walk", "--config", "g.yaml", "-o", "out.csv")
    assert status == 4
    with pytest.raises(InfeasibleError) as e:
        biped7.walk(model, {"hip_motion": "huang", "step_length": 1.2})
    assert str(e.value) == err.strip().removeprefix("biped7-cli: error: ")
    assert e.value.status == 4 and e.value.parameter == "step_length"


def test_a_bad_urdf_raises_the_clis_message(run_cli, tmp_path, monkeypatch):
    urdf = open(biped7.bundled_urdf_path()).read().replace('<mass value="43"/>', '<mass value="nan"/>')
    (tmp_path / "bad.urdf").write_text(urdf)
    status, _, err = run_cli("model", "--urdf", "bad.urdf")
    assert status == 3
    monkeypatch.chdir(tmp_path)
    with pytest.raises(InvalidInputError) as e:
        biped7.load_model("bad.urdf")
    assert str(e.value) == err.strip().removeprefix("biped7-cli: error: ")


def random_states(n, seed):
    rng = np.random.default_rng(seed)
    q = rng.uniform(-0.6, 0.6, (n, 9))
    q[:, 1] += 0.8
    return q, rng.uniform(-2, 2, (n, 9)), rng.uniform(-5, 5, (n, 9))


def digits(values):
    return [repr(float(v)) for v in values]  # the shortest text that reads back to the same double


def cli_dynamics(run_cli, q, qd, qdd):
    """H, C qd + G... as the CLI prints them (%.17g): the C++ results."""
    status, out, err = run_cli("dynamics", *("--q", *digits(q)), *("--qd", *digits(qd)), *("--qdd", *digits(qdd)))
    assert status == 0, err
    lines = [l for l in out.splitlines() if not l.startswith("#")]
    blocks, name = {}, None
    for line in lines:
        if line[0].isalpha():
            name = line
            blocks[name] = []
        else:
            blocks[name].append([float(x) for x in line.split()])
    return {k: np.array(v) for k, v in blocks.items()}


def test_batched_dynamics_equal_the_cpp_results(model, run_cli):
    q, qd, qdd = random_states(4, 1)
    H = dynamics.mass_matrix(model, q)
    G = dynamics.gravity(model, q)
    b = dynamics.bias(model, q, qd)
    f = dynamics.inverse(model, q, qd, qdd)
    assert H.shape == (4, 9, 9) and G.shape == b.shape == f.shape == (4, 9)
    for k in range(4):
        cpp = cli_dynamics(run_cli, q[k], qd[k], qdd[k])
        assert same_bits(H[k], cpp["H"])
        # gravity() evaluates G alone; the CLI prints the G of the combined H, C qd, G terms.
        assert np.allclose(G[k], cpp["G"][0], rtol=1e-14, atol=1e-12)
        assert same_bits(b[k], cpp["Cqd"][0] + cpp["G"][0])
        # The CLI forms H qdd + C qd + G; inverse never forms H (Pinocchio's rnea): rounding apart.
        assert np.allclose(f[k], cpp["tau"][0], rtol=1e-13, atol=1e-10)


def test_a_batch_is_its_states_one_by_one(model):
    q, qd, qdd = random_states(50, 2)
    H = dynamics.mass_matrix(model, q)
    f = dynamics.inverse(model, q, qd, qdd)
    for k in (0, 17, 49):
        assert same_bits(H[k], dynamics.mass_matrix(model, q[k]))
        assert same_bits(f[k], dynamics.inverse(model, q[k], qd[k], qdd[k]))


def test_inverse_is_h_qdd_plus_bias_and_forward_undoes_it(model):
    q, qd, qdd = random_states(20, 3)
    H = dynamics.mass_matrix(model, q)
    b = dynamics.bias(model, q, qd)
    f = dynamics.inverse(model, q, qd, qdd)
    assert np.allclose(f, np.einsum("nij,nj->ni", H, qdd) + b, rtol=1e-12, atol=1e-9)
    assert np.allclose(H, np.transpose(H, (0, 2, 1)))
    assert np.all(np.linalg.eigvalsh(H) > 0)
    # In the air, the six torques of f move the robot with q̈ only if the base rows of f are
    # zero: forward dynamics returns the q̈ whose H q̈ + bias is [0, 0, 0, tau].
    tau = f[:, 3:]
    qdd_free = dynamics.forward(model, q, qd, tau, left="free", right="free")
    rhs = np.einsum("nij,nj->ni", H, qdd_free) + b
    assert np.allclose(rhs[:, :3], 0, atol=1e-8)
    assert np.allclose(rhs[:, 3:], tau, rtol=1e-10, atol=1e-8)


@pytest.mark.parametrize("q, message", [
    (np.zeros(8), "q has shape (8,): must be (9,) or (N, 9)"),
    (np.zeros((3, 7)), "q has shape (3, 7): must be (9,) or (N, 9)"),
    (np.array([0, 0.8, 0, 0, math.nan, 0, 0, 0, 0]), "q = nan (value 5 of 9) must be a finite number"),
    (np.array([[0, 0.8, 0, 0, 0, 0, 0, 0, 0]] * 3 + [[0, 0.8, 0, 0, 0, 0, 0, math.inf, 0]]),
     "q[3] = inf (value 8 of 9) must be a finite number"),
])
def test_bad_states_raise_invalid_input(model, q, message):
    with pytest.raises(InvalidInputError) as e:
        dynamics.mass_matrix(model, q)
    assert str(e.value) == message


def test_a_nan_state_has_the_clis_message_with_the_argument_name(model, run_cli):
    status, _, err = run_cli("dynamics", "--q", "0", "0", "0", "0", "nan", "0", "0", "0", "0", "--qd", *["0"] * 9)
    assert status == 3
    with pytest.raises(InvalidInputError) as e:
        dynamics.bias(model, np.array([0, 0, 0, 0, math.nan, 0, 0, 0, 0.0]), np.zeros(9))
    assert "--" + str(e.value) == err.strip().removeprefix("biped7-cli: error: ")


def test_mismatched_batches_and_contacts_are_refused(model):
    q, qd, _ = random_states(3, 4)
    with pytest.raises(InvalidInputError, match=r"qd holds 2 states: must match q's 3"):
        dynamics.bias(model, q, qd[:2])
    with pytest.raises(InvalidInputError, match=r"left = 'hover': valid contacts are free, flat, heel and toe"):
        dynamics.forward(model, q, qd, np.zeros((3, 6)), left="hover")


def test_errors_are_one_family():
    assert issubclass(InvalidInputError, Error) and issubclass(InfeasibleError, Error)
    assert InvalidInputError.status == 3 and InfeasibleError.status == 4


def test_the_walk_releases_the_gil(model):
    runs_without_the_gil(lambda: biped7.walk(model, {"terrain": [{"type": "level", "steps": 10}]}))


def test_to_pandas_keeps_the_csv_order(model):
    pandas = pytest.importorskip("pandas")
    frame = biped7.walk(model, SHORT_WALK).to_pandas()
    assert isinstance(frame, pandas.DataFrame)
    assert list(frame.columns)[:4] == ["t", "step", "phase", "support"]


def test_the_compiled_module_has_type_stubs_and_the_package_is_typed():
    import ast
    import os
    from biped7 import _biped7
    here = os.path.dirname(_biped7.__file__)
    with open(os.path.join(here, "_biped7.pyi")) as f:
        stub = ast.parse(f.read())
    declared = {n.name for n in stub.body if isinstance(n, (ast.FunctionDef, ast.ClassDef))}
    public = {n for n in dir(_biped7) if not n.startswith("_")}
    assert public and public <= declared, sorted(public - declared)
    assert os.path.exists(os.path.join(here, "py.typed"))


@pytest.mark.parametrize("function", [biped7.load_model, biped7.load_config, biped7.config_from_dict, biped7.walk,
                                      biped7.optimize, biped7.simulate, biped7.sweep])
def test_the_public_functions_are_annotated_and_documented(function):
    import inspect
    signature = inspect.signature(function)
    assert signature.return_annotation is not inspect.Signature.empty, function.__name__
    for name, parameter in signature.parameters.items():
        assert parameter.annotation is not inspect.Parameter.empty, f"{function.__name__}({name})"
    assert function.__doc__ and len(function.__doc__) > 80


def test_out_receives_the_result_bit_for_bit_and_is_returned(model):
    rng = np.random.default_rng(5)
    q, qd, qdd = (rng.uniform(-0.5, 0.5, (20, 9)) + [0, 0.8, 0, 0, 0, 0, 0, 0, 0] for _ in range(3))
    tau = rng.uniform(-10, 10, (20, 6))
    for call, shape in [(lambda out: dynamics.mass_matrix(model, q, out=out), (20, 9, 9)),
                        (lambda out: dynamics.gravity(model, q, out=out), (20, 9)),
                        (lambda out: dynamics.bias(model, q, qd, out=out), (20, 9)),
                        (lambda out: dynamics.inverse(model, q, qd, qdd, out=out), (20, 9)),
                        (lambda out: dynamics.forward(model, q, qd, tau, "flat", "free", out=out), (20, 9))]:
        fresh = call(None)
        out = np.full(shape, np.nan)
        assert call(out) is out
        assert same_bits(out, fresh)


@pytest.mark.parametrize("out, message", [
    (np.zeros((3, 9, 9)), r"out has shape \(3, 9, 9\) and format 'd': must be a writable, C-contiguous float64 array of shape \(4, 9, 9\)"),
    (np.zeros((4, 9, 9), dtype=np.float32), r"out has shape \(4, 9, 9\) and format 'f'"),
    (np.zeros((4, 9, 18))[:, :, ::2], "out = a numpy.ndarray object, not a writable, C-contiguous buffer"),
    ([0.0] * 324, "out = a list object, not a writable, C-contiguous buffer"),
])
def test_a_bad_out_is_refused_naming_what_is_valid(model, out, message):
    q = np.tile([0, 0.8, 0, 0, 0, 0, 0, 0, 0.0], (4, 1))
    with pytest.raises(InvalidInputError, match=message):
        dynamics.mass_matrix(model, q, out=out)


def test_a_read_only_out_is_refused(model):
    out = np.zeros((9, 9))
    out.flags.writeable = False
    with pytest.raises(InvalidInputError, match="out = a numpy.ndarray object, not a writable"):
        dynamics.mass_matrix(model, np.array([0, 0.8, 0, 0, 0, 0, 0, 0, 0.0]), out=out)
