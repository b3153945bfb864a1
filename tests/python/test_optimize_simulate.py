"""biped7.Config, biped7.optimize and biped7.simulate against biped7-cli: the configuration's
dict and pickle read back to the same YAML; the simulation's arrays equal the CLI's CSV bit for
bit, overrides included; the optimum is the CLI's YAML, text for text; bad options and
infeasible problems raise the documented exception with the CLI's message."""
import pickle

import numpy as np
import pytest

import biped7
from biped7.errors import InfeasibleError, InvalidInputError
from helpers import WORD_COLUMNS, read_csv, runs_without_the_gil, same_bits

SHORT_SIMULATION = "terrain: [{type: level, steps: 2}]\ncontrol: {controller: adaptive, kp: 300}\n"


@pytest.fixture(scope="module")
def model():
    return biped7.load_model()


def cli_message(err):
    return err.strip().removeprefix("biped7-cli: error: ")


def test_a_config_is_its_dict_and_its_pickle(tmp_path):
    (tmp_path / "g.yaml").write_text("step_length: 0.55\nterrain: [{type: stairs, steps: 2, riser: 0.05}]\n"
                                     "control: {controller: computed-torque, kp: 350}\n")
    config = biped7.load_config(tmp_path / "g.yaml")
    values = config.to_dict()
    assert values["step_length"] == 0.55 and isinstance(values["step_length"], float)
    assert values["terrain"][0]["type"] == "stairs" and values["terrain"][0]["steps"] == 2
    assert values["control"]["controller"] == "computed-torque" and values["control"]["kp"] == 350
    assert values["control"]["projection"] is True
    again = biped7.config_from_dict(values)
    assert again.to_yaml() == config.to_yaml() and again == config
    assert pickle.loads(pickle.dumps(config)) == config
    assert config != biped7.load_config()


def test_replace_changes_only_what_it_names():
    base = biped7.load_config()
    changed = base.replace(hip_height_min=0.55, control={"kp": 500}, **{"control.kv": 45})
    d, b = changed.to_dict(), base.to_dict()
    assert d["hip_height_min"] == 0.55 and d["control"]["kp"] == 500 and d["control"]["kv"] == 45
    assert d["control"]["controller"] == b["control"]["controller"]
    assert {k: v for k, v in d.items() if k not in ("hip_height_min", "control")} == \
        {k: v for k, v in b.items() if k not in ("hip_height_min", "control")}
    with pytest.raises(InvalidInputError, match="hip_height_mni"):
        base.replace(hip_height_mni=0.5)


def test_a_model_pickles_with_its_urdf(model):
    again = pickle.loads(pickle.dumps(model))
    assert again.name == model.name and again.total_mass == model.total_mass and again.urdf == model.urdf
    q = np.linspace(-0.3, 0.4, 9)
    assert same_bits(biped7.dynamics.mass_matrix(again, q), biped7.dynamics.mass_matrix(model, q))


@pytest.mark.parametrize("overrides, args", [
    ({}, []),
    ({"controller": "computed-torque", "mass_error": 0.3}, ["--controller", "computed-torque", "--mass-error", "0.3"]),
])
def test_simulation_arrays_equal_the_cli_csv_bit_for_bit(model, run_cli, tmp_path, overrides, args):
    (tmp_path / "s.yaml").write_text(SHORT_SIMULATION)
    status, _, err = run_cli("simulate", "-q", "--config", "s.yaml", "-o", "sim.csv", *args)
    assert status == 0, err
    header, expected = read_csv(tmp_path / "sim.csv")
    run = biped7.simulate(model, biped7.load_config(tmp_path / "s.yaml"), **overrides)
    assert run.columns == header
    assert sorted(run.keys()) == sorted(header)
    for name in header:
        if name in WORD_COLUMNS:
            assert list(run[name]) == list(expected[name]), name
        else:
            assert same_bits(run[name], expected[name]), name
    assert run.controller == overrides.get("controller", "adaptive")
    assert run.samples == len(run["t"]) and len(run.steps) == 3
    assert run.work == run["work"][-1] or run.steps[-1].samples > 0
    if run.controller == "computed-torque":
        assert np.isnan(run["lyapunov"]).all()
    else:
        assert np.isfinite(run["lyapunov"]).all()


def test_the_simulation_summary_is_the_clis(model, run_cli, tmp_path):
    (tmp_path / "s.yaml").write_text(SHORT_SIMULATION)
    status, _, err = run_cli("simulate", "--config", "s.yaml", "-o", "sim.csv")
    assert status == 0, err
    run = biped7.simulate(model, tmp_path / "s.yaml")
    lines = [line for line in err.splitlines() if line.startswith("step ")]
    assert len(lines) == len(run.steps)
    for line, step in zip(lines, run.steps):
        assert line.startswith(f"step {step.step:2d}: rms error {step.rms_error:.3g} rad, peak {step.peak_error:.3g} rad")
    assert f"work of the joint torques {run.work:.6g} J, impact losses {run.impact_energy_lost:.6g} J" in err
    assert run.theta_true["total_mass"] == pytest.approx(model.total_mass, rel=1e-12)


def test_the_contact_plants_summary_and_fall_are_the_clis(model, run_cli, tmp_path):
    # Table 1's gait tips and falls on real feet: the fall and the contact fields of every step
    # are the CLI's summary.
    (tmp_path / "s.yaml").write_text("hip_motion: huang\ncontrol: {controller: feedforward-pd}\n")
    status, _, err = run_cli("simulate", "--config", "s.yaml", "-o", "sim.csv")
    assert status == 0, err
    run = biped7.simulate(model, tmp_path / "s.yaml")
    assert run.plant == "contact" and run.controller == "feedforward-pd"
    assert run.fall is not None and run.fall_time == run["t"][-1]
    assert f"fell at t = {run.fall_time:.4f} s in step {run.fall_step}: {run.fall}; the CSV ends there" in err
    assert [s.fell for s in run.steps] == [s.step == run.fall_step for s in run.steps]
    assert run.friction_energy_lost >= 0
    assert f"friction losses {run.friction_energy_lost:.6g} J" in err
    lines = [line for line in err.splitlines() if line.startswith("step ")]
    for line, step in zip(lines, run.steps):
        assert set(step.contact_offset) == {"heel strike", "foot flat", "heel lift", "toe off"}
        for kind, offset in step.contact_offset.items():
            assert (f"{kind} {1e3 * offset:+.1f} ms" in line) == (not np.isnan(offset)), (kind, line)
        assert (f"; {step.unplanned_contacts} unplanned" in line) == (step.unplanned_contacts > 0)
        assert (f"; {step.missed_contacts} planned contact changes missed" in line) == (step.missed_contacts > 0)
        if np.isfinite(step.least_normal_force):
            assert f"least normal force {step.least_normal_force:.1f} N" in line
        assert (f"slid {step.slip_distance:.3g} m" in line) == (step.slip_distance > 0)
    # The held plant has no fall and says so.
    held = biped7.simulate(model, biped7.load_config(tmp_path / "s.yaml").replace(control={"plant": "held"}))
    assert held.plant == "held" and held.fall is None and held.fall_time is None and held.fall_step is None


@pytest.mark.parametrize("args, kwargs", [
    (["--mass-error", "-1"], {"mass_error": -1.0}),
    (["--mass-error", "nan"], {"mass_error": float("nan")}),
])
def test_bad_simulation_options_raise_the_clis_message(model, run_cli, tmp_path, args, kwargs):
    (tmp_path / "s.yaml").write_text(SHORT_SIMULATION)
    status, _, err = run_cli("simulate", "--config", "s.yaml", "-o", "sim.csv", *args)
    assert status == 3, err
    with pytest.raises(InvalidInputError) as e:
        biped7.simulate(model, tmp_path / "s.yaml", **kwargs)
    assert str(e.value) == cli_message(err)


def test_an_unknown_controller_names_the_valid_ones(model):
    with pytest.raises(InvalidInputError, match="valid controllers are adaptive, computed-torque and feedforward-pd"):
        biped7.simulate(model, {"terrain": [{"type": "level", "steps": 1}]}, controller="pid")


def test_a_bad_control_key_raises_the_clis_message(model, run_cli, tmp_path):
    (tmp_path / "s.yaml").write_text("control: {kp: -4}\n")
    status, _, err = run_cli("simulate", "--config", "s.yaml", "-o", "sim.csv")
    assert status == 3, err
    with pytest.raises(InvalidInputError) as e:
        biped7.config_from_dict({"control": {"kp": -4}}, source="s.yaml")
    assert str(e.value) == cli_message(err)


def test_the_simulation_releases_the_gil(model):
    runs_without_the_gil(lambda: biped7.simulate(model, {"terrain": [{"type": "level", "steps": 4}]}))


# A short local optimization: COBYLA from the start (balanced hip), two steps, coarse sampling.
OPTIMIZE_YAML = ("sample_period: 0.005\nterrain: [{type: level, steps: 2}]\n"
                 "control: {controller: computed-torque}\n")
OPTIMIZE_ARGS = ["--algorithm", "cobyla", "--bounds", "x_ed=0.1:0.3", "--search-period", "0.02",
                 "--no-joint-limits"]
OPTIMIZE_KWARGS = {"algorithm": "cobyla", "bounds": {"x_ed": (0.1, 0.3)}, "search_period": 0.02,
                   "joint_limits": False}


def test_the_optimum_is_the_clis_yaml(model, run_cli, tmp_path):
    (tmp_path / "o.yaml").write_text(OPTIMIZE_YAML)
    status, out, err = run_cli("optimize", "--config", "o.yaml", "-o", "best.yaml", *OPTIMIZE_ARGS)
    assert status == 0, err
    best = biped7.optimize(model, tmp_path / "o.yaml", **OPTIMIZE_KWARGS)
    assert best.config.to_yaml() == (tmp_path / "best.yaml").read_text()
    assert best.config["control"]["controller"] == "computed-torque"  # the start's control: section
    assert best.after.knee_peak <= best.before.knee_peak
    assert f"{best.after.knee_peak:.3f}" in out and f"{best.before.knee_peak:.3f}" in out
    assert best.after.min_margin >= 0.02
    assert set(best.variables) == {"x_ed", "x_sd", "hip_height_min", "hip_height_max"}
    assert best.variables["x_ed"][1] == best.config["x_ed"]
    assert best.gait.summary.peak_knee_torque == best.after.knee_peak
    assert best.message in out


@pytest.mark.parametrize("args, kwargs, error", [
    (["--objective", "knee"], {"objective": "knee"}, InvalidInputError),
    (["--algorithm", "newton"], {"algorithm": "newton"}, InvalidInputError),
    (["--bounds", "x_ed=0.3:0.1"], {"bounds": {"x_ed": (0.3, 0.1)}}, InvalidInputError),
    (["--bounds", "hip=0.3:0.4"], {"bounds": {"hip": (0.3, 0.4)}}, InvalidInputError),
    (["--search-period", "-1"], {"search_period": -1.0}, InvalidInputError),
    (["--min-margin", "0.2"], {"min_margin": 0.2}, InfeasibleError),
])
def test_bad_optimize_options_raise_the_clis_message(model, run_cli, tmp_path, args, kwargs, error):
    (tmp_path / "o.yaml").write_text(OPTIMIZE_YAML)
    base = [a for a in OPTIMIZE_ARGS]
    options = dict(OPTIMIZE_KWARGS)
    for flag, key in (("--algorithm", "algorithm"), ("--bounds", "bounds"), ("--search-period", "search_period")):
        if flag in args:
            i = base.index(flag)
            del base[i:i + 2]
            options.pop(key)
    status, _, err = run_cli("optimize", "--config", "o.yaml", "-o", "best.yaml", *base, *args)
    assert status == (4 if error is InfeasibleError else 3), err
    with pytest.raises(error) as e:
        biped7.optimize(model, tmp_path / "o.yaml", **options, **kwargs)
    assert str(e.value) == cli_message(err)


@pytest.mark.parametrize("bounds", [{"x_ed": 0.3}, {"x_ed": (0.1, "high")}, {"x_ed": (0.1, 0.2, 0.3)}])
def test_a_bound_that_is_not_two_numbers_names_the_form(model, bounds):
    with pytest.raises(InvalidInputError, match=r"bounds\['x_ed'\] = .*: must be \(lower, upper\), two numbers"):
        biped7.optimize(model, bounds=bounds)
