"""From a YAML file (with ``extends`` and ``--set`` overrides) to a checked ``Experiment``.

Order of layers, later over earlier: the file named by ``extends`` (itself
possibly extending another), the file, then the command line's ``--set``
values. A mapping merges into a mapping; any other value replaces. Each
error names the layer the faulty value came from: the file, or ``--set``.
"""

from __future__ import annotations

import copy
import warnings
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

from pydantic import ValidationError

from fjdsc._resources import arm_gravity
from fjdsc.config.names import check_file_kind, resolve_config_path
from fjdsc.config.schema import UNION_TAG_MARK, ThetaHat0, experiment_config, gain_named_by
from fjdsc.controllers.plugin import default_type
from fjdsc.errors import ConfigError, FjdscError, FjdscWarning, GainError, quoted
from fjdsc.files.paths import check_run_name
from fjdsc.files.yaml_file import parse_yaml, read_yaml
from fjdsc.model.rigid import RobotSpec
from fjdsc.reference.plugin import DISTURBANCE_MODULES, REFERENCE_MODULES, types_of
from fjdsc.simulation import SimulationOptions

if TYPE_CHECKING:
    from fjdsc.config.schema import ExperimentConfig

#: Longest chain of ``extends``.
MAX_EXTENDS = 8
#: Where a ``--set`` value is said to come from in messages.
SET_SOURCE = "--set"


@dataclass(frozen=True)
class Experiment:
    """A checked experiment; sizes that depend on the arm are checked by ``experiment.build``.

    Attributes:
        name: short name (the file stem unless given); a plain folder name.
        description: free text.
        source: the file it came from, or None.
        config: the typed sections.
        raw: the merged YAML as a dict (no ``extends``), file paths (``FILE_KEYS``) made absolute.
        robot: which arm.
        options: simulation options.
        origins: where each dotted key's value came from (a file, or ``--set``), for messages.
    """

    name: str
    description: str
    source: Path | None
    config: ExperimentConfig
    raw: dict
    robot: RobotSpec
    options: SimulationOptions
    origins: dict[str, str] = field(default_factory=dict)

    @property
    def theta_hat0(self) -> ThetaHat0 | None:
        """θ̂(0) as the file gives it (``fraction`` or theta1..theta4); None for a controller without one."""
        return getattr(self.config.controller, "theta_hat0", None)

    def source_of(self, key: str) -> str:
        """Where the value at dotted ``key`` came from: ``--set`` or the file."""
        return source_of(key, self.origins, str(self.source) if self.source else "<config>")


def load_experiment(path: str | Path, overrides: dict | None = None, overrides_source: str = SET_SOURCE) -> Experiment:
    """Read and check an experiment file.

    Args:
        path: a YAML file, or a bundled config name such as ``paper/baseline``.
        overrides: values laid over the file, e.g. ``{"simulation": {"duration": 0.5}}``
            (what ``--set`` and ``--duration`` give); errors in them name ``overrides_source``.
        overrides_source: where the overrides came from, for messages (``--set``, or the flags that gave them).

    Raises:
        ConfigError: naming the file (or ``--set``), the key and what was expected.
    """
    path = resolve_config_path(path)
    overrides = overrides or {}
    if "extends" in overrides:
        raise ConfigError("is read from config files only; write it in a file", source=overrides_source, key="extends")
    origins: dict[str, str] = {}
    try:
        data = _load_layers(path, (), origins)
    except ConfigError as e:  # a file it extends cannot be read: said from the file the user named
        if e.source in (None, str(path)):
            raise
        raise ConfigError(f"a file it extends cannot be used: {e}", source=str(path), key="extends") from e
    replaced = replaced_sections(data, overrides)
    overrides_copy = copy.deepcopy(overrides)
    absolute_files(overrides_copy, Path.cwd())  # a --set file: relative to the working folder
    merge_overrides(data, overrides_copy)
    _record(origins, overrides, overrides_source, replaced)
    origins.update(getattr(overrides, "flags", {}))  # e.g. simulation.duration from --duration
    return parse_experiment(data, source=path, origins=origins)


def _load_layers(path: Path, chain: tuple[Path, ...], origins: dict[str, str]) -> dict:
    """The file at ``path`` merged over what it ``extends``, URDF paths made absolute per file; ``origins``
    gets the file each dotted key's value came from."""
    src = str(path)
    resolved = path.resolve()
    if resolved in chain:
        raise ConfigError(
            f"extends itself through {' -> '.join(p.name for p in chain + (resolved,))}", source=src, key="extends"
        )
    if len(chain) >= MAX_EXTENDS:
        raise ConfigError(f"more than {MAX_EXTENDS} files chained by 'extends'", source=src, key="extends")
    data = read_yaml(path, src)
    if not isinstance(data, dict):  # its type only: a file extended by mistake (/etc/passwd) is not echoed
        raise ConfigError(f"expected a mapping of sections at the top level, got {_kind(data)}", source=src)
    check_file_kind(data, "experiment", src)
    absolute_files(data, path.parent)
    parent = data.pop("extends", None)
    if parent is None:
        _record(origins, data, src)
        return data
    parent_path = _parent_file(parent, path, src)
    base = _load_layers(parent_path, chain + (resolved,), origins)
    base.pop("name", None)  # a name belongs to its own file
    origins.pop("name", None)
    replaced = replaced_sections(base, data)
    merge_overrides(base, data)
    _record(origins, data, src, replaced)
    return base


def _kind(data: Any) -> str:
    """What a parsed YAML document is, in words, without its content."""
    if data is None:
        return "an empty file"
    kinds: dict[type, str] = {list: "a list", str: "a string"}
    return kinds.get(type(data), f"a single {type(data).__name__}")


def _parent_file(parent: Any, path: Path, src: str) -> Path:
    """The file ``extends: parent`` names: a YAML file relative to ``path``, else a bundled config name.

    Raises:
        ConfigError: ``parent`` is not a non-empty string, is a URL, names no YAML file, or a folder.
    """
    if not isinstance(parent, str) or not parent or len(parent) > 4096 or not parent.isprintable():
        raise ConfigError(f"expected a config file (relative to this one) or a bundled name, got {quoted(parent)}",
                          source=src, key="extends")
    if "://" in parent:
        raise ConfigError(f"{quoted(parent)}: expected a local YAML file or a bundled name, not a URL (nothing is "
                          "fetched)", source=src, key="extends")
    candidate = path.parent / parent
    try:
        is_file, is_dir = candidate.is_file(), candidate.is_dir()
    except (OSError, ValueError):  # a name too long for the file system
        is_file = is_dir = False
    if is_file and candidate.suffix not in (".yaml", ".yml"):
        raise ConfigError(f"{parent}: expected a .yaml config file, got a {candidate.suffix or 'suffix-less'} file",
                          source=src, key="extends")
    if is_file:
        return candidate
    if is_dir:
        raise ConfigError(f"{parent}: is a folder, expected a YAML file", source=src, key="extends")
    try:
        return resolve_config_path(parent)
    except ConfigError as e:
        raise ConfigError(f"{parent[:200]}: no such file next to this one, nor a bundled config", source=src,
                          key="extends") from e


#: The (section, key) pairs whose value names a file, relative to the config file that gives it: made absolute as
#: each file is read, so a run folder's config.yaml names the files wherever it is read from.
FILE_KEYS = (("robot", "urdf"), ("reference", "path"), ("disturbance", "path"))


def absolute_files(data: dict, folder: Path) -> None:
    """Make each relative file of ``FILE_KEYS`` in ``data`` absolute, from ``folder`` (in place); a value that is
    no printable string is left for the schema to refuse."""
    for section, key in FILE_KEYS:
        block = data.get(section)
        value = block.get(key) if isinstance(block, dict) else None
        if isinstance(value, str) and value and value.isprintable() and len(value) <= 4096:
            file = Path(value).expanduser()
            block[key] = str(file if file.is_absolute() else (folder / file).resolve())  # type: ignore[index]


def merge_overrides(data: dict, overrides: dict, gather: bool = False) -> None:
    """Lay ``overrides`` over ``data`` in place, mapping into mapping, any other value replacing.

    A ``controller``, ``reference`` or ``disturbance`` section that names another ``type`` than the one
    below replaces that section whole: one type's keys mean nothing to another. ``gather``: ``data`` is a
    layer being gathered (``--set`` after ``--set``), whose sections are partial: nothing is replaced.
    """
    for section in () if gather else replaced_sections(data, overrides):
        data[section] = {}
    for key, value in overrides.items():
        if isinstance(value, dict) and isinstance(data.get(key), dict):
            merge_overrides(data[key], value, gather)
        else:
            data[key] = value


class CommandLayer(dict):
    """A layer of command-line values (a mapping like any layer) that knows the flag of each dotted key it
    does not owe to ``--set`` (``{"simulation.duration": "--duration"}``), so a message names that flag."""

    def __init__(self, *args, flags: dict[str, str] | None = None, **kwargs):
        super().__init__(*args, **kwargs)
        self.flags: dict[str, str] = dict(flags or {})


def command_overrides(assignments: list[str] | None, duration: float | None = None) -> CommandLayer:
    """The last layer a command gives: its ``--set KEY=VALUE`` assignments and ``--duration``, as one mapping
    (``--duration`` over a ``--set simulation.duration``, and named as the source of that key)."""
    overrides = CommandLayer()
    for assignment in assignments or ():
        merge_overrides(overrides, parse_assignment(assignment), gather=True)
    if duration is not None:
        merge_overrides(overrides, {"simulation": {"duration": duration}})
        overrides.flags["simulation.duration"] = "--duration"
    return overrides


def replaced_sections(data: dict, layer: dict) -> tuple[str, ...]:
    """The sections of ``controller``, ``reference`` and ``disturbance`` for which ``layer`` names a ``type``
    other than the one ``data`` has (defaults ``adaptive_dsc``, and the first reference and disturbance type)."""
    defaults = {"controller": default_type(), "reference": types_of(REFERENCE_MODULES)[0][0],
                "disturbance": types_of(DISTURBANCE_MODULES)[0][0]}
    replaced = []
    for section, default in defaults.items():
        below, above = data.get(section), layer.get(section)
        if isinstance(below, dict) and isinstance(above, dict) and "type" in above:
            if above["type"] != below.get("type", default):
                replaced.append(section)
    return tuple(replaced)


def _record(origins: dict[str, str], layer: dict, source: str, replaced: tuple[str, ...] = ()) -> None:
    """Note that ``source`` wrote every value of ``layer`` (what it replaces below a key is forgotten;
    ``replaced``: the sections the layer replaced whole)."""
    for section in replaced:
        for below in [k for k in origins if k == section or k.startswith(section + ".")]:
            del origins[below]
    for key in _dotted_keys(layer):
        for below in [k for k in origins if k.startswith(key + ".")]:
            del origins[below]
        origins[key] = source


def _dotted_keys(tree: dict, prefix: str = ""):
    for key, value in tree.items():
        dotted = f"{prefix}{key}"
        if isinstance(value, dict) and value:
            yield from _dotted_keys(value, dotted + ".")
        else:
            yield dotted


def parse_assignment(text: str) -> dict:
    """``"controller.theta_hat0.fraction=0"`` as ``{"controller": {"theta_hat0": {"fraction": 0}}}``.

    The value is read as YAML (safe_load, bounded as a config is): ``0.5``, ``[1, 2]``,
    ``{schedule: sin, amplitude: 1}``.

    Raises:
        ConfigError: no ``=``, an empty key, or a value that is not YAML.
    """
    key, sep, value = text.partition("=")
    parts = key.strip().split(".")
    if not sep or not all(parts) or len(key) > 256:
        raise ConfigError(f"expected KEY=VALUE with a dotted KEY such as simulation.duration=2, got {quoted(text)}",
                          source=SET_SOURCE)
    parsed = parse_yaml(value, f"{SET_SOURCE} {key.strip()}")
    out: dict = {parts[-1]: parsed}
    for part in reversed(parts[:-1]):
        out = {part: out}
    return out


def parse_experiment(data: dict, source: Path | None = None, origins: dict[str, str] | None = None) -> Experiment:
    """Check an experiment given as a dict (the parsed YAML); see ``load_experiment``.

    Raises:
        ConfigError: the first error found, naming its source, dotted key and what was expected.
    """
    src = str(source) if source else "<config>"
    if not isinstance(data, dict):
        raise ConfigError(f"expected a mapping of sections at the top level, got {quoted(data)}", source=src)
    data = copy.deepcopy(data)
    data.pop("extends", None)
    robot = data.get("robot")
    if isinstance(robot, dict) and "gravity" not in robot:  # the arm's own where fjdsc knows it (the paper arm: -y)
        name, urdf = robot.get("name"), robot.get("urdf")
        if isinstance(name, str) or isinstance(urdf, str):
            robot["gravity"] = list(arm_gravity(name if isinstance(name, str) else None,
                                                urdf if isinstance(urdf, str) and urdf else None)[0])
    try:
        # a model made by create_model: its sections are not known to a type checker
        config: Any = experiment_config().model_validate(data)
    except ValidationError as e:
        raise schema_error(e, src, origins) from None
    robot = config.robot
    try:
        spec = RobotSpec(urdf=robot.urdf, name=robot.name, locked_joints=robot.locked_joints,
                         locked_positions=robot.locked_positions or (0.0,) * len(robot.locked_joints),
                         gravity=robot.gravity, balance_inertia=robot.balance_inertia)
    except FjdscError as e:
        raise ConfigError(str(e), source=src, key="robot") from e
    if spec.urdf is not None and not Path(spec.urdf).is_file():
        key = "robot.urdf"
        raise ConfigError(f"URDF file not found: {spec.urdf}", source=source_of(key, origins, src), key=key)
    options = SimulationOptions(**config.simulation.model_dump())
    ramp = getattr(config.reference, "start_ramp", 0.0)  # the sinusoid's smooth start
    if ramp > options.duration:  # legal (the first part of a longer ramp), but the sinusoid is never reached
        warnings.warn(
            f"{source_of('reference.start_ramp', origins, src)}: reference.start_ramp = {ramp:g} s is longer "
            f"than simulation.duration = {options.duration:g} s: the run ends before q_d reaches the sinusoid",
            FjdscWarning,
            stacklevel=2,
        )
    name = config.name or check_run_name(source.stem if source else "experiment", source=src)
    return Experiment(name=name, description=config.description, source=source, config=config, raw=data,
                      robot=spec, options=options, origins=dict(origins or {}))


def source_of(key: str, origins: dict[str, str] | None, default: str) -> str:
    """Where the value at dotted ``key`` came from: its own origin or its nearest ancestor's; for a section,
    the origins of what it holds (``a.yaml with --set`` when several wrote it); else ``default``."""
    origins = origins or {}
    parts = key.split(".") if key else []
    for i in range(len(parts), 0, -1):
        if ".".join(parts[:i]) in origins:
            return origins[".".join(parts[:i])]
    inside = sorted({v for k, v in origins.items() if not key or k.startswith(key + ".")})
    return " with ".join(inside) if inside else default


def schema_error(error: ValidationError, src: str, origins: dict[str, str] | None = None,
                 prefix: tuple[str, ...] = ()) -> ConfigError:
    """The first of pydantic's errors as one line: ``source: dotted.key: message``.

    Args:
        error: pydantic's error.
        src: the file the data came from.
        origins: where each dotted key's value came from (``Experiment.origins``).
        prefix: the keys above the validated model (``("controller", "gains")`` for a gains section).
    """
    first = error.errors(include_url=False)[0]
    loc = list(prefix) + [str(part) for part in first["loc"] if not str(part).startswith(UNION_TAG_MARK)]
    ctx = first.get("ctx") or {}
    if first["type"] == "unknown_key":
        loc.append(str(ctx.get("key", "?")))
    key = ".".join(loc) or None
    kind = first["type"]
    if kind == "missing":
        message = "missing required key"
    elif kind == "literal_error":
        message = f"unknown value {quoted(first.get('input'))}, expected {ctx.get('expected', '')}"
    elif kind in ("fjdsc", "unknown_key"):
        message = first["msg"]
    else:  # a pydantic check of its own (e.g. tuple length, string length)
        message = f"{first['msg'][:200]}, got {quoted(first.get('input'))}"
    facts = dict(source=source_of(key or "", origins, src), key=key, expected=ctx.get("expected"),
                 got=ctx.get("got"))
    gain = gain_named_by(key)
    return GainError(message, gain=gain, **facts) if gain else ConfigError(message, **facts)
