"""Experiment files: YAML in, a checked ``Experiment`` out.

Every key is known: an unknown one, a wrong type or length, a non-positive
gain, stiffness or inertia, or a missing file is a ``ConfigError`` that names
the file, the key and what was expected. YAML is read with ``safe_load``.
See ``configs/paper/baseline.yaml`` for a commented example of every section.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from .controllers.dsc_gains import DSCGains
from .errors import ConfigError, FjdscError
from .model.rigid import RobotSpec
from .resources import configs_dir
from .schedule import Constant, Schedule, Sinusoidal
from .simulation import SimulationOptions

GAIN_NAMES = ("Lambda1", "Lambda2", "Lambda3", "Lambda4", "tau1", "tau2",
              "Gamma1", "Gamma2", "Gamma3", "Gamma4", "eta1", "eta2", "eta3", "eta4")
#: Options of ``controller.gains: {suggest: {...}}`` (arguments of ``fjdsc.tuning.suggest_gains``).
SUGGEST_OPTIONS = ("bandwidth", "ratio", "error_budget", "adaptation_time", "leakage_bias", "drift_fraction")
_SECTIONS = {
    "name": False, "description": False, "robot": True, "joints": True, "initial_state": False,
    "reference": True, "disturbance": False, "controller": True, "simulation": False,
}


@dataclass(frozen=True)
class InitialEstimate:
    """θ̂(0): a fraction of the nominal values, or explicit vectors (None where not given)."""

    fraction: float | None = None
    theta1: np.ndarray | None = None
    theta2: np.ndarray | None = None
    theta3: np.ndarray | None = None
    theta4: np.ndarray | None = None


@dataclass(frozen=True)
class Experiment:
    """A checked experiment; sizes that depend on the robot are checked by ``experiment.build``.

    Attributes:
        name: short name (the file stem unless given).
        description: free text.
        source: the file it came from.
        raw: the YAML as a dict, with relative URDF paths made absolute.
        robot: which arm.
        stiffness: K per joint or scalar [N.m/rad].
        motor_inertia: J per joint or scalar [kg.m^2].
        initial_state: q, dq, q_m, dq_m (each a list, or None for zeros / q_m = q).
        reference: the reference section (type, amplitude [rad], frequency [Hz], phase [rad], offset [rad]).
        disturbance: the disturbance section or None.
        gains: the gains section (values or schedules, sizes not yet checked), or
            ``{"suggest": {...}}`` for gains from ``fjdsc.tuning.suggest_gains``.
        theta_hat0: initial estimates.
        options: simulation options.
    """

    name: str
    description: str
    source: Path | None
    raw: dict
    robot: RobotSpec
    stiffness: Any
    motor_inertia: Any
    initial_state: dict
    reference: dict
    disturbance: dict | None
    gains: dict
    theta_hat0: InitialEstimate
    options: SimulationOptions


def resolve_config_path(name_or_path: str | Path) -> Path:
    """A config file from a path, or a bundled config by name (``paper/baseline``).

    Raises:
        ConfigError: neither a file nor a bundled config of that name exists.
    """
    path = Path(name_or_path)
    if path.is_file():
        return path
    bundled = configs_dir() / (str(name_or_path) if str(name_or_path).endswith((".yaml", ".yml")) else f"{name_or_path}.yaml")
    if bundled.is_file():
        return bundled
    names = sorted(str(p.relative_to(configs_dir()).with_suffix("")) for p in configs_dir().rglob("*.yaml"))
    raise ConfigError(f"no such config file; bundled configs are: {', '.join(names)}", source=str(name_or_path))


def load_experiment(path: str | Path, overrides: dict | None = None) -> Experiment:
    """Read and check an experiment file.

    Args:
        path: a YAML file, or a bundled config name such as ``paper/baseline``.
        overrides: values laid over the file, e.g. ``{"simulation": {"duration": 0.5}}``.

    Raises:
        ConfigError: naming the file, the key and what was expected.
    """
    path = resolve_config_path(path)
    src = str(path)
    try:
        data = yaml.safe_load(path.read_text())
    except yaml.YAMLError as e:
        raise ConfigError(f"not valid YAML: {str(e).splitlines()[0]}", source=src) from e
    except OSError as e:
        raise ConfigError(f"cannot read: {e.strerror}", source=src) from e
    if not isinstance(data, dict):
        raise ConfigError("expected a mapping of sections at the top level", source=src)
    merge_overrides(data, overrides or {})
    return parse_experiment(data, source=path)


def merge_overrides(data: dict, overrides: dict) -> None:
    """Lay ``overrides`` over ``data`` in place, mapping into mapping, any other value replacing."""
    for key, value in overrides.items():
        if isinstance(value, dict) and isinstance(data.get(key), dict):
            merge_overrides(data[key], value)
        else:
            data[key] = value


def parse_assignment(text: str) -> dict:
    """``"controller.theta_hat0.fraction=0"`` as ``{"controller": {"theta_hat0": {"fraction": 0}}}``.

    The value is read as YAML (safe_load): ``0.5``, ``[1, 2]``, ``{schedule: sin, amplitude: 1}``.

    Raises:
        ConfigError: no ``=``, an empty key, or a value that is not YAML.
    """
    key, sep, value = text.partition("=")
    parts = key.strip().split(".")
    if not sep or not all(parts):
        raise ConfigError(f"expected KEY=VALUE with a dotted KEY such as simulation.duration=2, got {text!r}", key="--set")
    try:
        parsed = yaml.safe_load(value)
    except yaml.YAMLError as e:
        raise ConfigError(f"value of {key} is not valid YAML: {str(e).splitlines()[0]}", key="--set") from e
    out: dict = {parts[-1]: parsed}
    for part in reversed(parts[:-1]):
        out = {part: out}
    return out


def parse_experiment(data: dict, source: Path | None = None) -> Experiment:
    """Check an experiment given as a dict (the parsed YAML); see ``load_experiment``."""
    src = str(source) if source else "<config>"
    base_dir = source.parent if source else Path.cwd()
    data = copy.deepcopy(data)
    _keys(data, _SECTIONS, src, "")

    robot_d = _section(data, "robot", src)
    _keys(robot_d, {"urdf": False, "name": False, "locked_joints": False, "locked_positions": False, "gravity": False}, src, "robot")
    if ("urdf" in robot_d) == ("name" in robot_d):
        raise ConfigError("give exactly one of 'urdf' (a path) or 'name' (a robot name)", source=src, key="robot")
    urdf = None
    if "urdf" in robot_d:
        urdf_path = Path(_string(robot_d["urdf"], src, "robot.urdf"))
        urdf_path = urdf_path if urdf_path.is_absolute() else (base_dir / urdf_path).resolve()
        if not urdf_path.is_file():
            raise ConfigError(f"URDF file not found: {urdf_path}", source=src, key="robot.urdf")
        urdf = str(urdf_path)
        robot_d["urdf"] = urdf
    locked = tuple(_string(j, src, "robot.locked_joints") for j in _list(robot_d.get("locked_joints", []), src, "robot.locked_joints"))
    locked_pos = tuple(_vector(robot_d.get("locked_positions", [0.0] * len(locked)), src, "robot.locked_positions", len(locked)))
    gravity = tuple(_vector(robot_d.get("gravity", [0.0, 0.0, -9.81]), src, "robot.gravity", 3))
    robot = RobotSpec(urdf=urdf, name=robot_d.get("name"), locked_joints=locked, locked_positions=locked_pos, gravity=gravity)

    joints = _section(data, "joints", src)
    _keys(joints, {"stiffness": True, "motor_inertia": True}, src, "joints")
    stiffness = _positive(joints["stiffness"], src, "joints.stiffness")
    motor_inertia = _positive(joints["motor_inertia"], src, "joints.motor_inertia")

    init = data.get("initial_state") or {}
    _keys(init, {"q": False, "dq": False, "q_m": False, "dq_m": False}, src, "initial_state")
    init = {k: _vector(v, src, f"initial_state.{k}") for k, v in init.items()}

    reference = _section(data, "reference", src)
    _keys(reference, {"type": False, "amplitude": True, "frequency": True, "phase": False, "offset": False}, src, "reference")
    _type(reference, "sinusoid", src, "reference")
    _positive(reference["frequency"], src, "reference.frequency")
    for key in ("amplitude", "phase", "offset"):
        if key in reference:
            _vector(reference[key], src, f"reference.{key}")

    disturbance = data.get("disturbance")
    if disturbance is not None:
        _keys(disturbance, {"type": False, "amplitude": True, "frequency": True, "phase": False}, src, "disturbance")
        _type(disturbance, "sinusoid", src, "disturbance")
        _positive(disturbance["frequency"], src, "disturbance.frequency")
        _vector(disturbance["amplitude"], src, "disturbance.amplitude")

    controller = _section(data, "controller", src)
    _keys(controller, {"type": False, "gains": True, "theta_hat0": False}, src, "controller")
    _type(controller, "adaptive_dsc", src, "controller")
    gains = _section(controller, "gains", src, "controller.gains")
    if "suggest" in gains:  # gains from fjdsc.tuning.suggest_gains, computed when the arm is built
        _keys(gains, {"suggest": True}, src, "controller.gains")
        suggest = gains["suggest"] if gains["suggest"] is not None else {}
        _keys(suggest, {k: False for k in SUGGEST_OPTIONS}, src, "controller.gains.suggest")
        for k, v in suggest.items():
            _positive(v, src, f"controller.gains.suggest.{k}")
        gains = {"suggest": {k: float(v) for k, v in suggest.items()}}
    else:
        _keys(gains, {g: True for g in GAIN_NAMES}, src, "controller.gains")
        for g in GAIN_NAMES:
            key = f"controller.gains.{g}"
            if g.startswith("tau"):
                _positive(gains[g], src, key)
            else:
                parse_schedule(gains[g], src, key)
    theta_hat0 = _initial_estimate(controller.get("theta_hat0", {"fraction": 0.0}), src)

    sim = data.get("simulation") or {}
    _keys(sim, {name: False for name in SimulationOptions.__dataclass_fields__}, src, "simulation")
    values = {k: (_string(v, src, f"simulation.{k}") if k in ("mode", "method", "engine") else _number(v, src, f"simulation.{k}", allow_inf=k in ("max_step", "max_wall_time")))
              for k, v in sim.items()}
    try:
        options = SimulationOptions(**values)
    except FjdscError as e:
        raise ConfigError(str(e), source=src, key="simulation") from e

    name = str(data.get("name") or (source.stem if source else "experiment"))
    return Experiment(
        name=name,
        description=str(data.get("description", "")),
        source=source,
        raw=data,
        robot=robot,
        stiffness=stiffness,
        motor_inertia=motor_inertia,
        initial_state=init,
        reference=reference,
        disturbance=disturbance,
        gains=gains,
        theta_hat0=theta_hat0,
        options=options,
    )


def parse_schedule(value: Any, src: str, key: str) -> Schedule:
    """A gain: a positive number or list, or ``{schedule: sin, amplitude, omega [rad/s], phase [rad], offset}``."""
    if isinstance(value, dict):
        _keys(value, {"schedule": True, "amplitude": True, "omega": False, "phase": False, "offset": False}, src, key)
        if value["schedule"] != "sin":
            raise ConfigError(f"unknown schedule '{value['schedule']}', expected 'sin'", source=src, key=f"{key}.schedule")
        return Sinusoidal(
            amplitude=_positive(value["amplitude"], src, f"{key}.amplitude"),
            omega=float(_number(value.get("omega", 1.0), src, f"{key}.omega")),
            phase=float(_number(value.get("phase", 0.0), src, f"{key}.phase")),
            offset=_vector(value.get("offset", 0.0), src, f"{key}.offset"),
        )
    return Constant(_positive(value, src, key))


def build_gains(gains: dict, n: int, p: int, src: str = "<config>") -> DSCGains:
    """The gains section as ``DSCGains``, scalars broadcast to n joints (p base parameters for Γ1)."""
    out = {}
    for g in GAIN_NAMES:
        size = 1 if g.startswith("eta") else (p if g == "Gamma1" else n)
        key = f"controller.gains.{g}"
        if g.startswith("tau"):
            out[g] = _sized(_positive(gains[g], src, key), size, src, key)
            continue
        s = parse_schedule(gains[g], src, key)
        if isinstance(s, Constant):
            out[g] = Constant(_sized(s.value, size, src, key))
        else:
            out[g] = Sinusoidal(_sized(s.amplitude, size, src, key), s.omega, s.phase, _sized(s.offset, size, src, key))
    return DSCGains(**out)


def vector_for_joints(value: Any, n: int, src: str, key: str) -> np.ndarray:
    """A scalar or list given for each of n joints, as an array of length n."""
    return _sized(_vector(value, src, key), n, src, key)


# -- small checks ----------------------------------------------------------------

def _initial_estimate(value: Any, src: str) -> InitialEstimate:
    key = "controller.theta_hat0"
    if not isinstance(value, dict):
        raise ConfigError("expected a mapping: {fraction: F} or {theta1: [...], theta2: [...], theta3: [...], theta4: [...]}", source=src, key=key)
    _keys(value, {"fraction": False, "theta1": False, "theta2": False, "theta3": False, "theta4": False}, src, key)
    if "fraction" in value:
        if len(value) > 1:
            raise ConfigError("give either 'fraction' or explicit theta1..theta4, not both", source=src, key=key)
        f = float(_number(value["fraction"], src, f"{key}.fraction"))
        if f < 0:
            raise ConfigError(f"fraction of nominal must be >= 0, got {f}", source=src, key=f"{key}.fraction")
        return InitialEstimate(fraction=f)
    missing = [k for k in ("theta1", "theta2", "theta3", "theta4") if k not in value]
    if missing:
        raise ConfigError(f"missing {', '.join(missing)} (or give 'fraction')", source=src, key=key)
    return InitialEstimate(**{k: _vector(v, src, f"{key}.{k}") for k, v in value.items()})


def _keys(d: Any, allowed: dict[str, bool], src: str, where: str) -> None:
    if not isinstance(d, dict):
        raise ConfigError(f"expected a mapping, got {type(d).__name__}", source=src, key=where or None)
    for k in d:
        if k not in allowed:
            raise ConfigError(f"unknown key; expected one of {', '.join(allowed)}", source=src, key=f"{where}.{k}" if where else str(k))
    for k, required in allowed.items():
        if required and k not in d:
            raise ConfigError("missing required key", source=src, key=f"{where}.{k}" if where else k)


def _section(d: dict, name: str, src: str, key: str | None = None) -> dict:
    value = d[name]
    if not isinstance(value, dict):
        raise ConfigError(f"expected a mapping, got {type(value).__name__}", source=src, key=key or name)
    return value


def _type(d: dict, expected: str, src: str, where: str) -> None:
    if d.get("type", expected) != expected:
        raise ConfigError(f"unknown type '{d['type']}', expected '{expected}'", source=src, key=f"{where}.type")


def _string(v: Any, src: str, key: str) -> str:
    if not isinstance(v, str) or not v:
        raise ConfigError(f"expected a non-empty string, got {v!r}", source=src, key=key)
    return v


def _list(v: Any, src: str, key: str) -> list:
    if not isinstance(v, list):
        raise ConfigError(f"expected a list, got {type(v).__name__}", source=src, key=key)
    return v


def _number(v: Any, src: str, key: str, allow_inf: bool = False) -> float:
    if isinstance(v, str):  # YAML 1.1 reads 1e-3 and 2.0e4 (no dot, or no exponent sign) as strings
        try:
            v = float(v)
        except ValueError:
            pass
    if isinstance(v, bool) or not isinstance(v, (int, float)) or np.isnan(v) or (np.isinf(v) and not allow_inf):
        raise ConfigError(f"expected a finite number, got {v!r}", source=src, key=key)
    return float(v)


def _vector(v: Any, src: str, key: str, length: int | None = None) -> np.ndarray:
    """A number (a 0-d array, broadcast later) or a list of numbers (a 1-d array)."""
    if isinstance(v, np.ndarray):
        v = v.tolist()
    if isinstance(v, list):
        arr = np.array([_number(x, src, key) for x in v], dtype=float)
    else:
        arr = np.array(_number(v, src, key))
    if length is not None and (arr.ndim == 0 or len(arr) != length):
        raise ConfigError(f"expected {length} entries, got {arr.size}", source=src, key=key)
    return arr


def _positive(v: Any, src: str, key: str) -> np.ndarray:
    arr = _vector(v, src, key)
    if np.any(arr <= 0):
        raise ConfigError(f"expected positive values, got {arr.tolist()}", source=src, key=key)
    return arr


def _sized(arr: Any, size: int, src: str, key: str) -> np.ndarray:
    arr = np.asarray(arr, dtype=float)
    if arr.ndim == 0:
        return np.full(size, float(arr))
    if arr.size != size:
        raise ConfigError(f"expected a scalar or {size} entries, got {arr.size}", source=src, key=key)
    return arr.copy()
