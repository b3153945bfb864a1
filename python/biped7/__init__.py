"""biped7: gait planning, dynamics and control of a planar seven-link biped, from Python.

The same library as biped7-cli, called directly: the gait as NumPy arrays keyed by the gait
CSV's column names, the dynamics as functions on batches of states, the hip optimization and
the closed-loop simulation as calls, with the CLI's validation and error texts
(biped7.errors); parameter sweeps on Dask (biped7.sweep, `pip install .[sweep]`).

    import biped7
    model = biped7.load_model()                  # the bundled robot
    config = biped7.config_from_dict({"step_length": 0.48, "terrain": [{"type": "level", "steps": 6}]})
    gait = biped7.walk(model, config)            # gait["t"], gait["tau_left_knee"], ...
    print(gait.summary.min_margin)
    H = biped7.dynamics.mass_matrix(model, q)    # q: (9,) or (N, 9)
    best = biped7.optimize(model, config)        # best.config, best.after.knee_peak, best.gait
    run = biped7.simulate(model, config, controller="computed-torque", mass_error=0.3)
    table = biped7.sweep({"hip_height_min": [0.55, 0.6]})   # a pandas DataFrame, one row a point
"""
from __future__ import annotations

import dataclasses
import json
import math
import os
from typing import TYPE_CHECKING, Any, Callable, Mapping, Optional, Sequence, Union

import numpy as np

from . import _biped7, dynamics, errors
from ._biped7 import Model
from .errors import Error, InfeasibleError, InvalidInputError

if TYPE_CHECKING:
    import pandas

__all__ = ["load_model", "load_config", "config_from_dict", "walk", "optimize", "simulate", "sweep",
           "Config", "Model", "WalkResult", "WalkSummary", "Objectives", "OptimizeResult",
           "SimulationResult", "StepSummary", "dynamics", "errors", "Error", "InvalidInputError",
           "InfeasibleError", "bundled_urdf_path", "DEFAULT_GRAVITY"]

_PACKAGE = os.path.dirname(os.path.abspath(__file__))

# The chapter's gravity [m/s^2], the default of the gait's `gravity` key.
DEFAULT_GRAVITY = 9.81

PathLike = Union[str, "os.PathLike[str]"]


def bundled_urdf_path() -> str:
    """The path of the bundled robot (Table 1 of the chapter): the wheel's copy, else the one
    the library was built with."""
    installed = os.path.join(_PACKAGE, "data", "biped7.urdf")
    return installed if os.path.exists(installed) else _biped7.default_urdf_path()


def load_model(path: Optional[PathLike] = None, gravity: float = DEFAULT_GRAVITY) -> Model:
    """The robot of the URDF at `path` (the bundled one by default), with its floating-base
    dynamics at `gravity` [m/s^2]. Raises InvalidInputError as biped7-cli --urdf does. A Model
    pickles with its URDF's text, so that Dask workers rebuild it without the file."""
    return _biped7.load_model(bundled_urdf_path() if path is None else os.fspath(path), float(gravity))


class Config:
    """A gait configuration, as one YAML file holds it: the gait's keys, the terrain and the
    `control:` section of the closed-loop simulation (docs/conventions.md), validated.
    Immutable: replace() makes a changed copy. Equal when their YAML is; pickles as its YAML."""

    __slots__ = ("_native",)

    def __init__(self, native: "_biped7.Config"):
        self._native = native

    def to_yaml(self) -> str:
        """The configuration as the YAML biped7-cli reads (every key spelled out)."""
        return self._native.to_yaml()

    def to_dict(self) -> dict:
        """Every key as a dict: numbers, strings, bools, the terrain as a list of dicts and
        `control` as a dict; config_from_dict of it is this configuration again."""
        return self._native.to_dict()

    def __getitem__(self, key: str) -> Any:
        return self.to_dict()[key]

    def replace(self, **changes: Any) -> "Config":
        """A copy with `changes` (YAML keys) applied and validated as a file would be.
        `control` merges key by key into the present section; a dotted key sets one key of a
        section ("control.kp"); `terrain` replaces the whole list."""
        values = self.to_dict()
        for key, value in changes.items():
            section, _, name = key.partition(".")
            if name:
                values.setdefault(section, {})[name] = value
            elif key == "control" and isinstance(value, Mapping):
                values["control"] = {**values.get("control", {}), **value}
            else:
                values[key] = value
        return config_from_dict(values)

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Config) and self.to_yaml() == other.to_yaml()

    def __hash__(self) -> int:
        return hash(self.to_yaml())

    def __reduce__(self):
        return (_config_from_yaml, (self.to_yaml(),))

    def __repr__(self) -> str:
        keys = self.to_dict()
        return f"Config(step_length={keys['step_length']}, hip_motion={keys['hip_motion']!r}, terrain={keys['terrain']})"


def _config_from_yaml(text: str) -> Config:
    return Config(_biped7.parse_config(text, "pickled config"))


def load_config(path: Optional[PathLike] = None) -> Config:
    """The configuration of the YAML file at `path` (biped7-cli --config), validated; the
    defaults (the chapter's Table 1 walk) without a path. The control: section is validated
    too, as biped7-cli simulate and optimize do (walk reads only the gait)."""
    if path is None:
        return Config(_biped7.default_config())
    return Config(_biped7.load_config(os.fspath(path)))


def _yaml_value(value, where):
    # YAML's flow style: JSON for everything but the floats that JSON has no word for.
    if isinstance(value, Mapping):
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


def config_from_dict(values: Mapping[str, Any], source: str = "config") -> Config:
    """The configuration of a dict with the YAML file's keys (nested dicts for the terrain's
    segments and `control`), validated exactly as a file: the same errors, with `source` in
    place of the file's name."""
    if not isinstance(values, Mapping):
        raise InvalidInputError(f"{source}: a {type(values).__name__}: a configuration is a dict of "
                                "the YAML file's keys", source, repr(values))
    return Config(_biped7.parse_config(_yaml_value(values, source), source))


ConfigLike = Union[Config, Mapping[str, Any], PathLike, None]


def _config(config: ConfigLike) -> Config:
    if config is None:
        return load_config()
    if isinstance(config, Config):
        return config
    if isinstance(config, Mapping):
        return config_from_dict(config)
    if isinstance(config, (str, os.PathLike)):
        return load_config(config)
    raise InvalidInputError(f"config = {config!r}: must be a Config, a dict of the YAML keys, a "
                            "path or None", "config", repr(config))


class _Columns(dict):
    """Columns keyed by a CSV's column names, as NumPy arrays: float64 for the numbers (NaN
    where the CSV's cell is empty), str for `phase`, `support` and the simulation's
    `contact_left` and `contact_right`; `columns` holds the names in the CSV's order."""

    def __init__(self, raw):
        columns = dict(raw["columns"])
        columns["phase"] = np.array(["double", "single"])[raw["phase_single"]]
        columns["support"] = np.array(["left", "right"])[raw["support_right"]]
        for side in ("left", "right"):
            if "contact_" + side in raw:  # FootContact's codes: free, flat, heel, toe
                columns["contact_" + side] = np.array(["none", "flat", "heel", "toe"])[raw["contact_" + side]]
        super().__init__(columns)
        self.columns = list(raw["names"])

    def to_pandas(self):
        """The columns as a pandas DataFrame, in the CSV's order (needs pandas)."""
        import pandas
        return pandas.DataFrame({name: self[name] for name in self.columns})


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

    @classmethod
    def _of(cls, raw) -> "WalkSummary":
        s = dict(raw)
        s["peak_tau"] = tuple(s["peak_tau"])
        s["rms_tau"] = tuple(s["rms_tau"])
        return cls(**s)


class WalkResult(_Columns):
    """The walk's columns, keyed by the gait CSV's column names (docs/conventions.md), as NumPy
    arrays: float64 for the numbers (NaN where the CSV's cell is empty: the centre of pressure
    of a foot in the air), str for `phase` and `support`. `summary` is the WalkSummary;
    `columns` the names in the CSV's order."""

    def __init__(self, raw):
        super().__init__(raw)
        self.summary = WalkSummary._of(raw["summary"])


def walk(model: Model, config: ConfigLike = None, detail: bool = False) -> WalkResult:
    """The walk of `model` and `config` (a Config, a dict of YAML keys, a path, or None for
    the defaults) as biped7-cli walk computes it; with `detail`, also the links' columns of
    --detail. Raises InvalidInputError or InfeasibleError with the CLI's message."""
    return WalkResult(_biped7.walk(model, _config(config)._native, bool(detail)))


@dataclasses.dataclass(frozen=True)
class Objectives:
    """A walk as the optimizer scores it, at the configuration's sample_period."""
    knee_peak: float    # peak |knee torque| [N m]
    knee_rms: float     # RMS knee torque [N m]
    energy: float       # the integral of sum |tau qd| dt [J]
    min_margin: float   # the stability margin [m]
    summary: WalkSummary

    @classmethod
    def _of(cls, raw) -> "Objectives":
        d = dict(raw)
        d["summary"] = WalkSummary._of(d["summary"])
        return cls(**d)


@dataclasses.dataclass(frozen=True)
class OptimizeResult:
    """What biped7.optimize found: the optimized configuration (its control: section the
    start's), the objectives before and after (before is None when the start could not be
    walked), each design variable as (start, optimum), and the optimum's walk."""
    config: Config
    message: str
    evaluations: int
    before: Optional[Objectives]
    after: Objectives
    variables: dict
    gait: WalkResult


def optimize(model: Model, config: ConfigLike = None, objective: str = "knee-peak", min_margin: float = 0.02,
             algorithm: str = "auto", bounds: Optional[Mapping[str, Sequence[float]]] = None,
             torso_pitch: bool = False, joint_limits: bool = True, search_period: float = 0.01) -> OptimizeResult:
    """The hip optimization of biped7-cli optimize, its options as keyword arguments:
    `objective` knee-peak, knee-rms, energy or margin; `min_margin` [m]; `algorithm` auto,
    direct-cobyla, multistart, cobyla, isres, direct-slsqp, slsqp or mma; `bounds`
    {"x_ed": (lower, upper), ...} [m, rad] (--bounds); `torso_pitch` (--torso-pitch);
    `joint_limits` False for --no-joint-limits; `search_period` [s] (--search-period).
    Raises InvalidInputError for a bad option and InfeasibleError when no point meets the
    constraints, with the CLI's messages. Runs without the GIL."""
    pairs = {}
    for name, interval in (bounds or {}).items():
        try:
            lower, upper = interval
            pairs[str(name)] = (float(lower), float(upper))
        except (TypeError, ValueError):
            raise InvalidInputError(f"bounds[{name!r}] = {interval!r}: must be (lower, upper), two numbers "
                                    "[m or rad], e.g. bounds={'x_ed': (0.1, 0.3)}", "bounds", repr(interval)) from None
    start = _config(config)
    raw = _biped7.optimize(model, start._native, str(objective), float(min_margin), str(algorithm), pairs,
                           bool(torso_pitch), bool(joint_limits), float(search_period))
    best = Config(raw["config"])
    return OptimizeResult(config=best, message=raw["message"], evaluations=raw["evaluations"],
                          before=None if raw["before"] is None else Objectives._of(raw["before"]),
                          after=Objectives._of(raw["after"]), variables=dict(raw["variables"]),
                          gait=walk(model, best))


@dataclasses.dataclass(frozen=True)
class StepSummary:
    """One step of a simulated walk (a line of biped7-cli simulate's summary)."""
    step: int
    begin: float                 # [s]
    end: float                   # [s]
    samples: int                 # control instants in the step
    rms_error: float             # RMS of q - q_ref over the step and the six joints [rad]
    peak_error: float            # [rad]
    end_error: float             # at the step's last instant [rad]
    end_velocity_error: float    # [rad/s]
    peak_velocity_error: float   # [rad/s]
    parameter_error: float       # |theta_hat - theta| / |theta| at the step's end
    peak_tau: float              # [N m] ...
    peak_tau_joint: str          # ... of this joint
    struck: bool                 # a heel strike began the step
    striking: Optional[str]      # its foot, left or right
    heel_speed: float            # [m/s]
    heel_gap: float              # [m]
    strike_energy_lost: float    # [J]
    strike_pulls: bool           # the strike's impulse would pull the heel down
    flat_energy_lost: float      # [J]
    pull_samples: int            # instants with a contact pulling on the ground
    cop_outside_samples: int     # instants with a flat foot's centre of pressure off its sole
    max_constraint_drift: float  # [m, rad]
    # The contact plant's (plant: contact): when each planned contact change happened against
    # the plan [s], keyed "heel strike", "foot flat", "heel lift", "toe off" (NaN: none in this
    # step, or missed); changes missed and unplanned; how far the feet slid [m]; the least
    # normal force on a foot on the ground [N] (inf: none); whether the robot fell in the step.
    contact_offset: dict
    missed_contacts: int
    unplanned_contacts: int
    slip_distance: float
    least_normal_force: float
    fell: bool


class SimulationResult(_Columns):
    """The closed-loop run's columns, keyed by the simulation CSV's column names
    (docs/conventions.md), as NumPy arrays; `steps` the StepSummary of each step; `controller`,
    `plant`, `duration` [s], `samples`, `work`, `impact_energy_lost` and `friction_energy_lost`
    [J]; on the contact plant `fall` (why the robot fell, or None), `fall_time` [s] and
    `fall_step` (None without a fall); the base parameters `theta_true`, `theta_initial` and
    `theta_final` as dicts by name."""

    def __init__(self, raw):
        super().__init__(raw)
        self.steps = [StepSummary(**s) for s in raw["steps"]]
        self.controller = raw["controller"]
        self.duration = raw["duration"]
        self.samples = raw["samples"]
        self.work = raw["work"]
        self.impact_energy_lost = raw["impact_energy_lost"]
        self.friction_energy_lost = raw["friction_energy_lost"]
        self.plant = raw["plant"]
        self.fall = raw["fall"]
        self.fall_time = raw["fall_time"]
        self.fall_step = raw["fall_step"]
        names = raw["base_parameter_names"]
        self.theta_true = dict(zip(names, raw["theta_true"]))
        self.theta_initial = dict(zip(names, raw["theta_initial"]))
        self.theta_final = dict(zip(names, raw["theta_final"]))


def simulate(model: Model, config: ConfigLike = None, controller: Optional[str] = None,
             mass_error: Optional[float] = None) -> SimulationResult:
    """The closed-loop simulation of biped7-cli simulate: the configuration's control:
    section, with `controller` (adaptive, computed-torque or feedforward-pd) and `mass_error`
    (every link's relative mass error in the controller's model) overriding it as --controller
    and --mass-error do. Raises InvalidInputError or InfeasibleError with the CLI's messages.
    Runs without the GIL."""
    return SimulationResult(_biped7.simulate(model, _config(config)._native,
                                             None if controller is None else str(controller),
                                             None if mass_error is None else float(mass_error)))


def sweep(grid: Union[Mapping[Any, Any], Sequence[Mapping[str, Any]]], fn: Union[str, Callable[..., dict]] = "walk",
          client: Any = None, model: Optional[Model] = None, config: ConfigLike = None,
          workers: Optional[int] = None, **options: Any) -> "pandas.DataFrame":
    """Maps `fn` over the points of `grid` on Dask and returns one pandas DataFrame, a row per
    point (biped7.sweeps documents the grid, the functions and the columns)."""
    from .sweeps import sweep as run
    return run(grid, fn=fn, client=client, model=model, config=config, workers=workers, **options)
