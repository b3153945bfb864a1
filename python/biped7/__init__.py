"""biped7: gait planning, dynamics and control of a planar seven-link biped, from Python.

The same library as biped7-cli, called directly: the gait as NumPy arrays keyed by the gait
CSV's column names, the dynamics as functions on batches of states, with the CLI's validation
and error texts (biped7.errors).

    import biped7
    model = biped7.load_model()                  # the bundled robot
    config = biped7.config_from_dict({"step_length": 0.4, "terrain": [{"type": "level", "steps": 6}]})
    gait = biped7.walk(model, config)            # gait["t"], gait["tau_left_knee"], ...
    print(gait.summary.min_margin)
    H = biped7.dynamics.mass_matrix(model, q)    # q: (9,) or (N, 9)
"""
import dataclasses
import json
import math
import os

import numpy as np

from . import _biped7, dynamics, errors
from ._biped7 import GaitParams, Model
from .errors import Error, InfeasibleError, InvalidInputError

__all__ = ["load_model", "load_config", "config_from_dict", "walk", "WalkResult", "WalkSummary",
           "Model", "GaitParams", "dynamics", "errors", "Error", "InvalidInputError",
           "InfeasibleError"]

_PACKAGE = os.path.dirname(os.path.abspath(__file__))

# The chapter's gravity [m/s^2], the default of the gait's `gravity` key.
DEFAULT_GRAVITY = 9.81


def bundled_urdf_path():
    """The path of the bundled robot (Table 1 of the chapter): the wheel's copy, else the one
    the library was built with."""
    installed = os.path.join(_PACKAGE, "data", "biped7.urdf")
    return installed if os.path.exists(installed) else _biped7.default_urdf_path()


def load_model(path=None, gravity=DEFAULT_GRAVITY):
    """The robot of the URDF at `path` (the bundled one by default), with its floating-base
    dynamics at `gravity` [m/s^2]. Raises InvalidInputError as biped7-cli --urdf does."""
    return _biped7.load_model(bundled_urdf_path() if path is None else os.fspath(path), float(gravity))


def load_config(path=None):
    """The gait configuration of the YAML file at `path` (biped7-cli --config), validated;
    the defaults (the chapter's Table 1 walk) without a path."""
    if path is None:
        return _biped7.default_gait_params()
    return _biped7.load_gait_config(os.fspath(path))


def _yaml_value(value, where):
    # YAML's flow style: JSON for everything but the floats that JSON has no word for.
    if isinstance(value, dict):
        return "{" + ", ".join(f"{json.dumps(str(k))}: {_yaml_value(v, where)}" for k, v in value.items()) + "}"
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_yaml_value(v, where) for v in value) + "]"
    if isinstance(value, (bool, np.bool_)):
        return "true" if value else "false"
    if isinstance(value, (int, np.integer)):
        return str(int(value))
    if isinstance(value, (float, np.floating)):
        v = float(value)
        if math.isnan(v):
            return ".nan"
        if math.isinf(v):
            return ".inf" if v > 0 else "-.inf"
        return repr(v)
    if value is None:
        return "null"
    if isinstance(value, str):
        return json.dumps(value)
    raise InvalidInputError(f"{where}: a value of type {type(value).__name__} ({value!r}): "
                            "valid values are numbers, strings, lists and dicts", where, repr(value))


def config_from_dict(values, source="config"):
    """The gait configuration of a dict with the YAML file's keys (nested dicts for `terrain`
    and `control`), validated exactly as a file: the same errors, with `source` in place of the
    file's name."""
    if not isinstance(values, dict):
        raise InvalidInputError(f"{source}: a {type(values).__name__}: a configuration is a dict of "
                                "the YAML file's keys", source, repr(values))
    return _biped7.parse_gait_config(_yaml_value(values, source), source)


@dataclasses.dataclass(frozen=True)
class WalkSummary:
    """What a whole walk comes to (what biped7-cli walk prints on standard error)."""
    steps: int
    duration: float            # [s]
    samples: int
    min_margin: float          # the stability margin: least ZMP margin in single support [m]
    min_margin_time: float     # [s]
    least_margin: float        # least ZMP margin over every sample [m]
    balanced: bool             # the ZMP never leaves the support polygon
    peak_tau: tuple            # largest |tau| per joint, joint_names order [N m]
    rms_tau: tuple             # RMS tau per joint [N m]
    peak_knee_torque: float    # [N m]
    knee_rms: float            # [N m]
    peak_friction_ratio: float
    max_eom_residual: float    # [N or N m]
    impact_energy_lost: float  # [J]


class WalkResult(dict):
    """The walk's columns, keyed by the gait CSV's column names (docs/conventions.md), as NumPy
    arrays: float64 for the numbers (NaN where the CSV's cell is empty: the centre of pressure
    of a foot in the air), str for `phase` and `support`. `summary` is the WalkSummary;
    `columns` the names in the CSV's order."""

    def __init__(self, columns, names, summary):
        super().__init__(columns)
        self.columns = list(names)
        self.summary = summary

    def to_pandas(self):
        """The walk as a pandas DataFrame, columns in the CSV's order (needs pandas)."""
        import pandas
        return pandas.DataFrame({name: self[name] for name in self.columns})


def walk(model, config=None, detail=False):
    """The walk of `model` and `config` (a GaitParams, a dict of YAML keys, a path, or None for
    the defaults) as biped7-cli walk computes it; with `detail`, also the links' columns of
    --detail. Raises InvalidInputError or InfeasibleError with the CLI's message."""
    params = _params(config)
    raw = _biped7.walk(model, params, bool(detail))
    columns = dict(raw["columns"])
    columns["phase"] = np.array(["double", "single"])[raw["phase_single"]]
    columns["support"] = np.array(["left", "right"])[raw["support_right"]]
    s = dict(raw["summary"])
    s["peak_tau"] = tuple(s["peak_tau"])
    s["rms_tau"] = tuple(s["rms_tau"])
    return WalkResult(columns, raw["names"], WalkSummary(**s))


def _params(config):
    if config is None:
        return load_config()
    if isinstance(config, GaitParams):
        return config
    if isinstance(config, dict):
        return config_from_dict(config)
    if isinstance(config, (str, os.PathLike)):
        return load_config(config)
    raise InvalidInputError(f"config = {config!r}: must be a GaitParams, a dict of the YAML keys, a "
                            "path or None", "config", repr(config))
