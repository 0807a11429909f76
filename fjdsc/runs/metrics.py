"""A run's metrics: the typed object written to ``metrics.json`` and read back from it.

``Metrics`` is the one place that says which figures a run has, with their
units; ``compute_metrics`` derives them from a ``Result``; ``Metrics.to_json``
and ``Metrics.from_json`` turn them into the file's JSON object and back. The
file's keys are the field names, in field order, and its values plain JSON
(lists per joint, no NaN: a non-finite number is written as null).
"""

from __future__ import annotations

import json
import math
import types
import typing
from dataclasses import dataclass, field, fields, is_dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from fjdsc.errors import RunFolderError, quoted
from fjdsc.files.paths import shown

if TYPE_CHECKING:
    from fjdsc.simulation.result import Result


#: The metadata of a field holding one value per joint (its length is checked against ``joint_names`` on
#: reading). Given to ``field`` itself, not through a helper, so that a type checker sees a field without a default.
PER_JOINT: dict[str, Any] = {"per_joint": True}

#: The metadata of a field that measures the machine rather than the run (left out of the metrics digest).
MACHINE_DEPENDENT: dict[str, Any] = {"machine": True}


def optional() -> Any:
    """A field that only some runs have: None when they do not, then left out of the file (and read as None)."""
    return field(default=None, metadata={"optional": True})


@dataclass
class SolverMetrics:
    """The integrator's statistics as ``metrics.json`` holds them (key ``solver``).

    Attributes:
        method: the integrator (``BDF``, ``Radau``, ``LSODA``, ``CVODES ...`` or ``sampled-rk4``).
        steps: accepted steps (sampled mode: control samples).
        nfev: right-hand-side evaluations.
        njev: Jacobian evaluations.
        nlu: LU decompositions.
        message: the integrator's last message.
    """

    method: str
    steps: int
    nfev: int
    njev: int
    nlu: int
    message: str


@dataclass
class EstimateErrors:
    """Final relative error ‖θ̂_i(T) − θ_i‖ / ‖θ_i‖ of each estimate group of the adaptive DSC [-].

    Attributes:
        theta1: the base inertial parameters β.
        theta2: K⁻¹.
        theta3: K.
        theta4: J.
    """

    theta1: float
    theta2: float
    theta3: float
    theta4: float


@dataclass
class LoopMetrics:
    """The figures of a run's loop effects (``fjdsc.loop_effects``; key ``loop``, present only when an effect is on).

    Attributes:
        torque_limit: the motor torque limit per joint [N.m], with ``actuator``.
        saturated_fraction: fraction of recorded samples at the limit, per joint [-], with ``actuator``.
        estimate_error: against the true plant, for a controller that estimates θ1..θ4.
        estimate_error_nominal: against the nominal plant the controller was sized from, with ``mismatch``.
        true_theta: the true θ1..θ4 stacked, with ``mismatch``.
    """

    torque_limit: list[float] | None = optional()
    saturated_fraction: list[float] | None = optional()
    estimate_error: EstimateErrors | None = optional()
    estimate_error_nominal: EstimateErrors | None = optional()
    true_theta: list[float] | None = optional()

    @classmethod
    def from_values(cls, values: dict) -> LoopMetrics | None:
        """The figures that ``fjdsc.runs.loop_metrics.loop_metrics`` computed (None when it gave none)."""
        return _decode(values, cls, "loop metrics", "", None) if values else None


@dataclass
class Metrics:
    """Per-joint tracking and effort figures of one run, its cost and what it was run with.

    Per-joint lists are in the order of ``joint_names``. Errors are e = q − q_d.
    Units are those of the joints: [rad] and [N.m] for revolute joints, [m] and
    [N] for prismatic ones.

    Adding a figure: declare it here as a field (with ``field(metadata=PER_JOINT)`` when it has
    one value per joint, ``field(metadata=MACHINE_DEPENDENT)`` when it measures the machine),
    document it below with its unit, and compute it in ``compute_metrics``.
    ``to_json``, ``from_json``, the digest of ``fjdsc.report.provenance`` and the
    test of the file's keys all follow the field list. A field is required when
    reading: a file written before the field existed is refused, naming it.

    Attributes:
        joint_names: the joints, in coordinate order.
        max_abs_error: max |e| over the run, per joint [rad].
        steady_max_abs_error: max |e| over the final ``steady_window_s``, per joint [rad].
        rms_error: root mean square of e over the run, per joint [rad].
        reference_amplitude: the reference's amplitude A per joint [rad].
        max_abs_error_ratio: max |e| / A per joint [-]; None for a joint whose amplitude is 0.
        steady_max_abs_error_ratio: steady max |e| / A per joint [-]; None where A is 0.
        steady_window_s: length of the final window of the ``steady_*`` figures [s].
        max_abs_torque: peak motor torque |u| over the output grid and every solver step, per joint [N.m].
        steady_max_abs_torque: max |u| over the final window on the output grid, per joint [N.m].
        max_abs_deflection: max spring deflection |q_m − q|, per joint [rad].
        final_theta_hat: the controller's estimates at the end of the run (its estimate blocks stacked).
        sim_time_s: simulated time reached [s].
        wall_time_s: wall-clock time of the integration [s] (depends on the machine and its load).
        cpu_time_s: CPU time of the integration [s].
        solver: the integrator's statistics.
        diverged: whether the run stopped early because it left its bounds.
        message: why it stopped early, when it did ("" otherwise).
        experiment: the experiment's name.
        base_parameter_count: number of base (identifiable) parameters of the rigid model.
        nominal_theta: the true parameters θ in the controller's estimate layout.
        initial_theta_hat: the controller's estimates at t = 0.
        effort_limit: the URDF's effort limit per joint [N.m]; None where the URDF states none.
        max_abs_torque_to_limit: ``max_abs_torque`` / ``effort_limit`` per joint [-]; None where there is no limit.
        loop: the loop effects' figures (``LoopMetrics``); only with an effect on (``optional()``: absent from
            the file otherwise, so ideal runs keep their keys).
    """

    joint_names: list[str]
    max_abs_error: list[float] = field(metadata=PER_JOINT)
    steady_max_abs_error: list[float] = field(metadata=PER_JOINT)
    rms_error: list[float] = field(metadata=PER_JOINT)
    reference_amplitude: list[float] = field(metadata=PER_JOINT)
    max_abs_error_ratio: list[float | None] = field(metadata=PER_JOINT)
    steady_max_abs_error_ratio: list[float | None] = field(metadata=PER_JOINT)
    steady_window_s: float = field()
    max_abs_torque: list[float] = field(metadata=PER_JOINT)
    steady_max_abs_torque: list[float] = field(metadata=PER_JOINT)
    max_abs_deflection: list[float] = field(metadata=PER_JOINT)
    final_theta_hat: list[float] = field()
    sim_time_s: float = field()
    wall_time_s: float = field(metadata=MACHINE_DEPENDENT)
    cpu_time_s: float = field(metadata=MACHINE_DEPENDENT)
    solver: SolverMetrics = field()
    diverged: bool = field()
    message: str = field()
    experiment: str = field()
    base_parameter_count: int = field()
    nominal_theta: list[float] = field()
    initial_theta_hat: list[float] = field()
    effort_limit: list[float | None] = field(metadata=PER_JOINT)
    max_abs_torque_to_limit: list[float | None] = field(metadata=PER_JOINT)
    loop: LoopMetrics | None = optional()

    @classmethod
    def keys(cls) -> tuple[str, ...]:
        """The keys every ``metrics.json`` has, in order (the field names, ``optional()`` ones left out)."""
        return tuple(f.name for f in fields(cls) if not f.metadata.get("optional"))

    @classmethod
    def machine_dependent_keys(cls) -> tuple[str, ...]:
        """The keys whose values depend on the machine (wall and CPU times)."""
        return tuple(f.name for f in fields(cls) if f.metadata.get("machine"))

    def to_json(self) -> dict[str, Any]:
        """The metrics as a strict-JSON object: the field names as keys, NaN and infinities as None."""
        return _encode(self)

    @classmethod
    def from_json(cls, data: Any, file: str | Path | None = None) -> Metrics:
        """Metrics read back from a ``metrics.json``: its path, or its parsed JSON object (None in a number
        list reads as NaN).

        Args:
            data: the parsed JSON (a dict), or the path (str or Path) of a ``metrics.json`` or of the run
                folder that holds one.
            file: the file the parsed JSON came from, for messages (a path given as ``data`` names itself).

        Keys the class does not have are ignored (a file of a later fjdsc version reads).

        Raises:
            RunFolderError: the file is missing or not JSON; ``data`` is not an object, lacks a key, holds a
                value of the wrong type, or a per-joint list whose length is not the number of joints (naming
                the file and the key).
        """
        if isinstance(data, (str, Path)):
            path_given = Path(data)
            if path_given.is_dir():
                path_given = path_given / "metrics.json"
            if not path_given.is_file():
                raise RunFolderError(f"{shown(path_given)}: no such metrics file (expected a metrics.json written "
                                     "by 'fjdsc run', or its run folder)", path=str(path_given))
            data, file = read_json_object(path_given), path_given
        where, path = ("metrics", None) if file is None else (shown(file), str(file))
        metrics = _decode(data, cls, where, "", path)
        n = len(metrics.joint_names)
        if n == 0:
            raise RunFolderError(f"{where}: key joint_names: expected a list of joint names, got []", path=path)
        for f in fields(cls):
            size = len(getattr(metrics, f.name)) if f.metadata.get("per_joint") else n
            if size != n:
                raise RunFolderError(f"{where}: key {f.name}: expected {n} values (one per joint of joint_names), "
                                     f"got {size}", path=path)
        return metrics


#: Largest metrics.json or config.yaml read back [bytes]: fjdsc writes a few kB (an RBF run's weights some 100 kB).
MAX_MAPPING_BYTES = 16 << 20


def read_text(file: Path, max_bytes: int | None = None) -> str:
    """A run file's UTF-8 text (at most ``max_bytes``), or a RunFolderError naming the file."""
    try:
        size = file.stat().st_size
        if max_bytes is not None and size > max_bytes:
            raise RunFolderError(f"{shown(file)}: {size} bytes, expected at most {max_bytes} for a file fjdsc writes",
                                 path=str(file))
        return file.read_text(encoding="utf-8")
    except UnicodeDecodeError as e:
        raise RunFolderError(f"{shown(file)}: not UTF-8 text (byte {e.start}); not a file fjdsc wrote",
                             path=str(file)) from e
    except OSError as e:
        raise RunFolderError(f"{shown(file)}: cannot be read: {e.strerror or e}", path=str(file)) from e


def read_json_object(file: Path) -> dict:
    """A metrics.json as a JSON object, or a RunFolderError naming the file (bounded in size; too deep or with a
    huge integer is refused, not raised as Python's own error)."""
    try:
        data = json.loads(read_text(file, MAX_MAPPING_BYTES))
    except json.JSONDecodeError as e:
        raise RunFolderError(f"{shown(file)}: not JSON ({e.msg} at line {e.lineno})", path=str(file)) from e
    except (RecursionError, ValueError) as e:  # nested too deeply, or an integer of more than 4300 digits
        raise RunFolderError(f"{shown(file)}: not JSON fjdsc wrote ({type(e).__name__}: {str(e)[:80]})",
                             path=str(file)) from None
    if not isinstance(data, dict):
        raise RunFolderError(f"{shown(file)}: expected a JSON object, got {type(data).__name__}", path=str(file))
    return data


def _encode(value: Any) -> Any:
    """Plain JSON data of a metrics value (dataclasses by field, numpy as Python, non-finite floats as None)."""
    if is_dataclass(value):
        return {f.name: _encode(getattr(value, f.name)) for f in fields(value)
                if not (f.metadata.get("optional") and getattr(value, f.name) is None)}
    if isinstance(value, (list, tuple, np.ndarray)):
        return [_encode(v) for v in value]
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def _decode(value: Any, hint: Any, where: str, key: str, path: str | None) -> Any:
    """``value`` of JSON as the type ``hint``, or a RunFolderError naming ``where`` and ``key``."""

    def refuse(expected: str) -> RunFolderError:
        return RunFolderError(f"{where}: key {key}: expected {expected}, got {quoted(value)}"
                              if key else f"{where}: expected {expected}, got {type(value).__name__}", path=path)

    if isinstance(hint, type) and is_dataclass(hint):
        if not isinstance(value, dict):
            raise refuse("a JSON object")
        hints = typing.get_type_hints(hint)
        out = {}
        for f in fields(hint):
            name = f"{key}.{f.name}" if key else f.name
            if f.name not in value and f.metadata.get("optional"):
                continue
            if f.name not in value:
                raise RunFolderError(f"{where}: key {name} is missing: expected every key of fjdsc's "
                                     f"{hint.__name__} (a file written by another fjdsc version, or edited?)",
                                     path=path)
            out[f.name] = _decode(value[f.name], hints[f.name], where, name, path)
        return hint(**out)
    origin = typing.get_origin(hint)
    if origin is list:
        if not isinstance(value, list):
            raise refuse(f"a list of {_words(typing.get_args(hint)[0])}")
        (item,) = typing.get_args(hint)
        return [_decode(v, item, where, f"{key}[{i}]", path) for i, v in enumerate(value)]
    if origin in (typing.Union, types.UnionType):  # X | None: e.g. a ratio that may be missing
        (inner,) = (a for a in typing.get_args(hint) if a is not type(None))
        return None if value is None else _decode(value, inner, where, key, path)
    if hint is float:
        if value is None:
            return math.nan  # written for a non-finite number
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise refuse("a number")
        return float(value)
    if hint is int and (isinstance(value, bool) or not isinstance(value, int) or value < 0):
        raise refuse("an integer >= 0")  # every integer of the file is a count
    if hint is bool and not isinstance(value, bool):
        raise refuse("true or false")
    if hint is str and not isinstance(value, str):
        raise refuse("a string")
    if hint not in (int, bool, str):
        raise TypeError(f"metrics key {key}: no reader for its type {hint!r} (add one to fjdsc.runs.metrics._decode)")
    return value


def _words(hint: Any) -> str:
    """A type hint of a list item in words, for a message."""
    return {str: "strings", float: "numbers", int: "integers"}.get(hint, "numbers or null")


def _ratios(values: np.ndarray, scale: np.ndarray) -> list[float | None]:
    """values / scale per joint, None where the scale is 0 or not finite (no relative figure there)."""
    return [float(v / s) if np.isfinite(s) and s > 0 else None for v, s in zip(values, scale)]


def compute_metrics(result: Result, amplitude: np.ndarray, steady_window: float = 1.0, *, experiment: str = "",
                    base_parameter_count: int = 0, nominal_theta: np.ndarray | None = None,
                    initial_theta_hat: np.ndarray | None = None,
                    effort_limit: np.ndarray | None = None) -> Metrics:
    """The metrics of a run.

    Args:
        result: the run.
        amplitude: reference amplitude per joint [rad], for relative errors.
        steady_window: the final window [s] over which ``steady_*`` figures are taken.
        experiment: the experiment's name.
        base_parameter_count: number of base parameters of the rigid model.
        nominal_theta: the true parameters in the controller's estimate layout (default: none).
        initial_theta_hat: the controller's estimates at t = 0 (default: the run's first row).
        effort_limit: effort limit per joint [N.m], NaN where none is stated (default: none stated).

    Returns:
        Every field of ``Metrics``.
    """
    e = result.error
    steady = result.t >= result.t[-1] - steady_window
    max_abs = np.max(np.abs(e), axis=0)
    steady_max = np.max(np.abs(e[steady]), axis=0)
    amplitude = np.asarray(amplitude, dtype=float)
    limits = np.full(result.n, np.nan) if effort_limit is None else np.asarray(effort_limit, dtype=float)
    s = result.stats
    return Metrics(
        joint_names=list(result.joint_names),
        max_abs_error=max_abs.tolist(),
        steady_max_abs_error=steady_max.tolist(),
        rms_error=np.sqrt(np.mean(e**2, axis=0)).tolist(),
        reference_amplitude=amplitude.tolist(),
        max_abs_error_ratio=_ratios(max_abs, amplitude),
        steady_max_abs_error_ratio=_ratios(steady_max, amplitude),
        steady_window_s=float(steady_window),
        max_abs_torque=result.peak_abs_torque.tolist(),
        steady_max_abs_torque=np.max(np.abs(result.u[steady]), axis=0).tolist(),
        max_abs_deflection=np.max(np.abs(result.q_m - result.q), axis=0).tolist(),
        final_theta_hat=result.theta_hat[-1].tolist(),
        sim_time_s=result.sim_time_s,
        wall_time_s=s.wall_time_s,
        cpu_time_s=s.cpu_time_s,
        solver=SolverMetrics(method=s.method, steps=s.steps, nfev=s.nfev, njev=s.njev, nlu=s.nlu, message=s.message),
        diverged=result.diverged,
        message=result.message,
        experiment=experiment,
        base_parameter_count=int(base_parameter_count),
        nominal_theta=[] if nominal_theta is None else np.asarray(nominal_theta, dtype=float).tolist(),
        initial_theta_hat=(result.theta_hat[0] if initial_theta_hat is None
                           else np.asarray(initial_theta_hat, dtype=float)).tolist(),
        effort_limit=[float(v) if np.isfinite(v) else None for v in limits],
        max_abs_torque_to_limit=_ratios(result.peak_abs_torque, limits),
    )
