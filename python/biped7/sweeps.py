"""Parameter sweeps on Dask: biped7.sweep(grid, fn=..., client=None) maps walks, optimizations
or a function of your own over the points of a grid and returns one pandas DataFrame, one row a
point. Needs the optional extra: pip install .[sweep] (dask.distributed and pandas).

The grid
    A dict of YAML keys (docs/conventions.md; "control.kp" for one key of the control section),
    each with a list of values, swept as their Cartesian product in the dict's order; or a dict
    {label: value} in place of a list, when the values are long (a terrain) and the table should
    show a name; a tuple of keys with a list of tuples of values varies those keys together
    (("hip_height_min", "hip_height_max"): [(0.5, 0.52), (0.6, 0.62)]); or a list of dicts, one
    per point. Each point changes the base configuration
    (`config`, the defaults without it) through Config.replace: validated as a file would be.

The functions (`fn`)
    "walk" (default): biped7.walk; the row holds the stability margin (min_margin, least_margin,
    balanced), peak_knee_torque and knee_rms, peak_tau_<joint> and rms_tau_<joint> for the six
    joints, impact_energy_lost, max_eom_residual and peak_friction_ratio.
    "optimize": biped7.optimize with **options (objective=, min_margin=, ...); the row holds the
    optimum's knee_peak, knee_rms, energy and min_margin, its design variables as opt_<name> and
    the evaluations.
    A callable fn(model, config) -> dict of numbers: your own (it must pickle: cloudpickle,
    which Dask uses, sends lambdas and local functions).

The rows
    The point's labels (its values, or the labels of a {label: value} grid), the function's
    numbers, `feasible` and `error`. A point whose configuration is invalid or whose walk or
    optimization is infeasible is a row with feasible False and the error's text (the CLI's
    message), its numbers NaN: never an exception that stops the sweep. Rows come back in the
    grid's order, whichever worker ran them.

Where it runs
    Without a client, on a LocalCluster started for the sweep on this machine (`workers`
    processes, default one per core, one thread each, its scratch space a temporary directory)
    and closed after it, leaving nothing behind; with a
    dask.distributed Client, on whatever cluster that client names, unchanged. The model goes to
    each worker once, pickled with its URDF's text.
"""
from __future__ import annotations

import itertools
import os
import tempfile
from typing import Any, Callable, Mapping, Optional, Sequence

from .errors import Error, InvalidInputError

JOINTS = ("left_hip", "left_knee", "left_ankle", "right_hip", "right_knee", "right_ankle")


def grid_points(grid) -> list:
    """The points of `grid` as (labels, changes) pairs, in the sweep's order: labels are what the
    table shows for each key, changes what Config.replace is given."""
    if isinstance(grid, Mapping):
        axes = []
        for key, values in grid.items():
            if not (isinstance(key, str) or (isinstance(key, tuple) and key and all(isinstance(k, str) for k in key))):
                raise InvalidInputError(f"grid key {key!r}: must be a YAML key or a tuple of them", "grid", repr(key))
            if isinstance(values, Mapping):
                axis = [((key,), (label,), (value,)) for label, value in values.items()]
            elif isinstance(values, (list, tuple, range)) or hasattr(values, "tolist"):
                values = values.tolist() if hasattr(values, "tolist") else list(values)
                axis = [_together(key, value) for value in values]
            else:
                raise InvalidInputError(f"grid[{key!r}] = {values!r}: must be a list of values or a dict "
                                        "{label: value}", f"grid[{key!r}]", repr(values))
            if not axis:
                raise InvalidInputError(f"grid[{key!r}] is empty: give it at least one value", f"grid[{key!r}]", "[]")
            axes.append(axis)
        points = []
        for point in itertools.product(*axes):
            labels, changes = {}, {}
            for keys, key_labels, values in point:
                labels.update(zip(keys, key_labels))
                changes.update(zip(keys, values))
            points.append((labels, changes))
        return points
    if isinstance(grid, (list, tuple)) and all(isinstance(p, Mapping) for p in grid):
        return [(dict(p), dict(p)) for p in grid]
    raise InvalidInputError(f"grid = {grid!r}: must be a dict of keys to value lists or a list of dicts",
                            "grid", repr(grid))


def _together(key, value):
    # One value of an axis as (keys, labels, values): a tuple key varies its keys together.
    if not isinstance(key, tuple):
        return (key,), (value,), (value,)
    if not isinstance(value, (list, tuple)) or len(value) != len(key):
        raise InvalidInputError(f"grid[{key!r}] value {value!r}: must give {len(key)} values, one per key",
                                f"grid[{key!r}]", repr(value))
    return key, tuple(value), tuple(value)


def walk_numbers(model, config) -> dict:
    """The row of fn="walk": the walk's margin and torques."""
    from . import walk
    s = walk(model, config).summary
    row = {"steps": s.steps, "min_margin": s.min_margin, "least_margin": s.least_margin, "balanced": s.balanced,
           "peak_knee_torque": s.peak_knee_torque, "knee_rms": s.knee_rms}
    row.update({f"peak_tau_{j}": v for j, v in zip(JOINTS, s.peak_tau)})
    row.update({f"rms_tau_{j}": v for j, v in zip(JOINTS, s.rms_tau)})
    row.update(impact_energy_lost=s.impact_energy_lost, max_eom_residual=s.max_eom_residual,
               peak_friction_ratio=s.peak_friction_ratio)
    return row


class OptimizeNumbers:
    """The row of fn="optimize": the optimum's objectives and design variables."""

    def __init__(self, options: Mapping[str, Any]):
        self.options = dict(options)

    def __call__(self, model, config) -> dict:
        from . import optimize
        r = optimize(model, config, **self.options)
        row = {"knee_peak": r.after.knee_peak, "knee_rms": r.after.knee_rms, "energy": r.after.energy,
               "min_margin": r.after.min_margin}
        row.update({f"opt_{name}": after for name, (_, after) in r.variables.items()})
        row["evaluations"] = r.evaluations
        return row


def point_row(point, model, base, task: Callable) -> dict:
    """One point's row (run on a worker): the labels, the task's numbers, feasible and error."""
    labels, changes = point
    row = dict(labels)
    try:
        numbers = task(model, base.replace(**changes))
    except Error as e:
        row.update(feasible=False, error=str(e))
    else:
        row.update(numbers)
        row.update(feasible=True, error="")
    return row


def _task(fn, options) -> Callable:
    if fn == "walk":
        if options:
            raise InvalidInputError(f"sweep options {sorted(options)}: fn='walk' takes none", "options",
                                    repr(sorted(options)))
        return walk_numbers
    if fn == "optimize":
        return OptimizeNumbers(options)
    if callable(fn):
        if options:
            return lambda model, config: fn(model, config, **options)
        return fn
    raise InvalidInputError(f"fn = {fn!r}: valid functions are 'walk', 'optimize' or a callable "
                            "fn(model, config) -> dict", "fn", repr(fn))


def _table(rows: Sequence[dict]):
    import pandas
    columns = []
    for row in rows:  # the union of the rows' keys, in first-seen order, feasible and error last
        columns += [k for k in row if k not in columns and k not in ("feasible", "error")]
    return pandas.DataFrame(rows, columns=columns + ["feasible", "error"])


def sweep(grid, fn="walk", client=None, model=None, config=None, workers: Optional[int] = None, **options):
    """Maps `fn` over the points of `grid` (module docstring) and returns a pandas DataFrame,
    one row per point in the grid's order. Without `client`, a LocalCluster of `workers`
    processes (default: one per core) runs it; with one, its cluster does."""
    from . import _config, load_model
    points = grid_points(grid)
    task = _task(fn, options)
    model = load_model() if model is None else model
    base = _config(config)
    if workers is not None and (not isinstance(workers, int) or workers < 1):
        raise InvalidInputError(f"workers = {workers!r}: must be a whole number of at least 1", "workers", repr(workers))
    if client is not None:
        return _table(_run(client, points, model, base, task))
    import dask
    from dask.distributed import Client, LocalCluster
    # The cluster's scratch space in a directory of the sweep's own, gone with the cluster.
    with tempfile.TemporaryDirectory(prefix="biped7-sweep-") as scratch, \
            dask.config.set({"temporary-directory": scratch}), \
            LocalCluster(n_workers=workers or os.cpu_count() or 1, threads_per_worker=1, processes=True,
                         dashboard_address=None, local_directory=scratch) as cluster, Client(cluster) as local:
        return _table(_run(local, points, model, base, task))


def _run(client, points, model, base, task) -> list:
    # hash=False: keys of this sweep's own, so that a later sweep of the same model never finds
    # them released under it.
    model_on_workers, base_on_workers = client.scatter([model, base], broadcast=True, hash=False)
    futures = client.map(point_row, points, model=model_on_workers, base=base_on_workers, task=task, pure=False)
    return client.gather(futures)
