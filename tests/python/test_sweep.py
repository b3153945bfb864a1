"""biped7.sweep on Dask: a LocalCluster of two worker processes returns the rows a plain loop
of biped7.walk computes here, value for value, in the grid's order; an infeasible or invalid
point is a row with its error's text; a given client runs the sweep unchanged. Skipped (saying
so) where dask.distributed or pandas is not installed: the optional extra pip install .[sweep]."""
import math

import pytest

import biped7
from biped7.sweeps import JOINTS, grid_points

distributed = pytest.importorskip("dask.distributed", reason="dask.distributed not installed (pip install .[sweep])")
pandas = pytest.importorskip("pandas", reason="pandas not installed (pip install .[sweep])")
import dask  # noqa: E402 (with dask.distributed)

BASE = {"terrain": [{"type": "level", "steps": 2}], "sample_period": 0.002}
TERRAINS = {
    "level": [{"type": "level", "steps": 2}],
    "up 10": [{"type": "slope", "angle_deg": 10, "steps": 2}],
}
GRID = {"hip_height_min": [0.55, 0.6], "hip_height_max": [0.62], "terrain": TERRAINS}


@pytest.fixture(scope="module")
def client(tmp_path_factory):
    scratch = str(tmp_path_factory.mktemp("dask"))
    with dask.config.set({"temporary-directory": scratch}), distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None,
                                  local_directory=scratch) as cluster, distributed.Client(cluster) as c:
        yield c


def expected_row(model, base, labels, changes):
    """The row of one point, computed here with biped7.walk: the sweep's witness."""
    row = dict(labels)
    try:
        s = biped7.walk(model, base.replace(**changes)).summary
    except biped7.Error as e:
        return {**row, "feasible": False, "error": str(e)}
    row.update(steps=s.steps, min_margin=s.min_margin, least_margin=s.least_margin, balanced=s.balanced,
               peak_knee_torque=s.peak_knee_torque, knee_rms=s.knee_rms)
    row.update({f"peak_tau_{j}": v for j, v in zip(JOINTS, s.peak_tau)})
    row.update({f"rms_tau_{j}": v for j, v in zip(JOINTS, s.rms_tau)})
    row.update(impact_energy_lost=s.impact_energy_lost, max_eom_residual=s.max_eom_residual,
               peak_friction_ratio=s.peak_friction_ratio, feasible=True, error="")
    return row


def same(a, b):
    if isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b):
        return True
    return a == b


def check_table(table, expected):
    assert len(table) == len(expected)
    for k, (got, want) in enumerate(zip(table.to_dict("records"), expected)):
        for key, value in want.items():
            assert same(got[key], value), f"row {k}, {key}: {got[key]!r} != {value!r}"
        for key in set(got) - set(want):  # an infeasible row's numbers, another point's keys
            assert math.isnan(got[key]), f"row {k}, {key}: {got[key]!r}"


def test_a_local_cluster_of_two_returns_the_rows_of_a_plain_loop():
    model, base = biped7.load_model(), biped7.config_from_dict(BASE)
    table = biped7.sweep(GRID, config=base, workers=2)
    expected = [expected_row(model, base, labels, changes) for labels, changes in grid_points(GRID)]
    assert list(table["terrain"]) == ["level", "up 10", "level", "up 10"]
    assert list(table["hip_height_min"]) == [0.55, 0.55, 0.6, 0.6]
    assert table["feasible"].all()
    check_table(table, expected)
    assert list(table.columns[-2:]) == ["feasible", "error"]


def test_infeasible_and_invalid_points_are_rows_with_their_error(client):
    model, base = biped7.load_model(), biped7.config_from_dict(BASE)
    points = [{"step_length": 0.52}, {"hip_motion": "huang", "step_length": 1.2}, {"step_length": -1}]
    table = biped7.sweep(points, client=client, config=base)
    expected = [expected_row(model, base, p, p) for p in points]
    assert list(table["feasible"]) == [True, False, False]
    with pytest.raises(biped7.InfeasibleError) as infeasible:
        biped7.walk(model, base.replace(hip_motion="huang", step_length=1.2))
    assert table["error"][1] == str(infeasible.value)
    assert "step_length" in table["error"][2]
    check_table(table, expected)


def test_a_function_of_ones_own_runs_on_the_client(client):
    def knee_ratio(model, config):
        s = biped7.walk(model, config).summary
        return {"ratio": s.peak_knee_torque / s.knee_rms}
    table = biped7.sweep({"step_length": [0.48, 0.52]}, fn=knee_ratio, client=client, config=BASE)
    model = biped7.load_model()
    for length, ratio in zip(table["step_length"], table["ratio"]):
        s = biped7.walk(model, biped7.config_from_dict({**BASE, "step_length": length})).summary
        assert ratio == s.peak_knee_torque / s.knee_rms


def test_an_optimization_sweep_has_the_optimum_per_point(client):
    options = {"algorithm": "cobyla", "search_period": 0.02, "joint_limits": False,
               "bounds": {"x_ed": (0.1, 0.3)}}
    base = {**BASE, "sample_period": 0.005}
    table = biped7.sweep({"hip_height_max": [0.62, 0.63]}, fn="optimize", client=client, config=base, **options)
    model = biped7.load_model()
    for height, row in zip([0.62, 0.63], table.to_dict("records")):
        best = biped7.optimize(model, biped7.config_from_dict({**base, "hip_height_max": height}), **options)
        assert row["knee_peak"] == best.after.knee_peak
        assert row["opt_x_ed"] == best.config["x_ed"]
        assert row["feasible"]


@pytest.mark.parametrize("grid, fn, message", [
    ({"step_length": 0.4}, "walk", "must be a list of values"),
    ({"step_length": []}, "walk", "is empty"),
    ("step_length", "walk", "must be a dict of keys"),
    ({"step_length": [0.4]}, "run", "valid functions are"),
])
def test_a_bad_grid_or_function_is_refused_before_any_work(grid, fn, message):
    with pytest.raises(biped7.InvalidInputError, match=message):
        biped7.sweep(grid, fn=fn, client=object())  # never reached: no cluster is started
