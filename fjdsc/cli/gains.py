"""``fjdsc gains``: print suggested adaptive-DSC gains for an arm as YAML.

See ``fjdsc.controllers.dsc.tuning.suggest``.
"""

from __future__ import annotations

import argparse
import dataclasses
import math
from collections.abc import Iterable
from pathlib import Path

from fjdsc.cli.arguments import above_one, finite_float, fraction, positive_float
from fjdsc.errors import ConfigError

#: The flags of ``gains`` and ``params`` that, given with an experiment config, are laid over it:
#: flag attribute -> (flag, dotted config key).
CONFIG_FLAGS: dict[str, tuple[str, str]] = {
    "lock": ("--lock", "robot.locked_joints"),
    "gravity": ("--gravity", "robot.gravity"),
    "stiffness": ("--stiffness", "joints.stiffness"),
    "motor_inertia": ("--motor-inertia", "joints.motor_inertia"),
    "amplitude": ("--amplitude", "reference.amplitude"),
    "frequency": ("--frequency", "reference.frequency"),
    "phase": ("--phase", "reference.phase"),
    "offset": ("--offset", "reference.offset"),
}
#: The reference of ``gains ROBOT`` when no config gives one: 0.3 rad at 0.5 Hz, starting at rest.
REFERENCE_DEFAULTS: dict[str, float] = {"amplitude": 0.3, "frequency": 0.5, "phase": -math.pi / 2, "offset": 0.0}


def add_robot_flags(p) -> None:
    """``ROBOT`` (a URDF, a robot name or an experiment config), ``--lock`` and ``--gravity``."""
    p.add_argument("robot", help="a URDF path, a robot name (two_link_fj, ur5, panda, ...), or an experiment config "
                   "(a YAML file or a bundled name such as paper/baseline); flags given are laid over the config")
    p.add_argument("--lock", nargs="*", metavar="JOINT", help="joints to lock (grippers)")
    p.add_argument("--gravity", nargs=3, type=finite_float, metavar=("GX", "GY", "GZ"),
                   help="gravity [m/s^2] (default: the config's; for a robot, 0 0 -9.81, "
                        "but the paper's arm two_link_fj 0 -9.8 0 as in its experiments)")


def register(subparsers) -> None:
    """Add ``fjdsc gains ROBOT ...``: print a ``controller:`` section with suggested gains."""
    from fjdsc.controllers.dsc.tuning.defaults import SUGGEST_DEFAULTS as D

    p = subparsers.add_parser(
        "gains",
        help="suggest DSC gains for an arm from its D(q), K, J and reference (prints YAML to paste)",
        description="Suggest adaptive-DSC gains by the bandwidth ladder of docs/gain_selection.md.",
    )
    add_robot_flags(p)
    p.add_argument(
        "--stiffness", nargs="+", type=positive_float, metavar="K", help="K per joint or one for all [N.m/rad]"
    )
    p.add_argument(
        "--motor-inertia", nargs="+", type=positive_float, metavar="J", help="J per joint or one for all [kg.m^2]"
    )
    r = REFERENCE_DEFAULTS
    p.add_argument(
        "--amplitude", nargs="+", type=finite_float, help=f"reference amplitude [rad] (default {r['amplitude']:g})"
    )
    p.add_argument(
        "--frequency", nargs="+", type=positive_float, help=f"reference frequency [Hz] (default {r['frequency']:g})"
    )
    p.add_argument(
        "--phase", nargs="+", type=finite_float, help="reference phase [rad] (default -pi/2: starts at rest)"
    )
    p.add_argument("--offset", nargs="+", type=finite_float, help="posture the reference moves about [rad] (default 0)")
    # The procedure's options: a config's own `suggest` options are used unless given here.
    p.add_argument("--bandwidth", type=positive_float,
                   help=f"smallest link bandwidth omega [rad/s] (default {D['bandwidth']:g})")
    p.add_argument("--ratio", type=above_one, help=f"spacing rho of the nested loops (default {D['ratio']:g})")
    p.add_argument("--error-budget", type=positive_float,
                   help=f"filter-lag error / amplitude (default {D['error_budget']:g})")
    p.add_argument("--adaptation-time", type=positive_float,
                   help=f"time constant of the fastest adaptation mode [s] (default {D['adaptation_time']:g})")
    p.add_argument("--leakage-bias", type=positive_float,
                   help=f"largest relative bias of the leakage (default {D['leakage_bias']:g})")
    p.add_argument("--drift-fraction", type=fraction,
                   help="largest move of an estimate within one adaptation time, as a fraction of its size "
                        f"(default {D['drift_fraction']:g})")
    p.add_argument(
        "--sample-rate", type=positive_float, help="rate [Hz] of a loop calling Controller.step (caps 1/tau)"
    )
    p.set_defaults(func=_cmd_gains)


def config_argument(target: str) -> Path | None:
    """The experiment config a ``gains``/``params`` argument names (a YAML file or a bundled name), or None
    for a robot (a URDF path or a robot name).

    Raises:
        ConfigError: a ``.yaml`` argument that names no file nor bundled config, or a name with a ``/``
            that names no file but is near a bundled config's (``paper/basline``).
    """
    from fjdsc.config.names import find_config, nearest_config_names, resolve_config_path

    if target.endswith((".yaml", ".yml")):
        return resolve_config_path(target)
    found = find_config(target)
    if found is not None and found.suffix in (".yaml", ".yml"):
        return found
    if "/" in target and not target.endswith(".urdf") and not Path(target).exists() and nearest_config_names(target):
        return resolve_config_path(target)  # a mistyped config name (paper/basline): the nearest names, one line
    return None


def flag_layer(args: argparse.Namespace, names: Iterable[str]) -> tuple[dict, dict[str, str]]:
    """The flags of ``names`` that were given, as a config layer, and the flag that gave each dotted key.

    A single value of a per-joint flag is one value for all joints; ``--lock`` also resets the locked
    positions (to 0).
    """
    layer: dict = {}
    given: dict[str, str] = {}
    for name in names:
        value = getattr(args, name, None)
        if value is None:
            continue
        flag, key = CONFIG_FLAGS[name]
        given[key] = flag
        if name not in ("lock", "gravity") and len(value) == 1:
            value = value[0]
        section, leaf = key.split(".")
        layer.setdefault(section, {})[leaf] = list(value) if isinstance(value, (list, tuple)) else value
        if name == "lock":
            layer["robot"]["locked_positions"] = None
            given["robot.locked_positions"] = flag
    return layer, given


def load_with_flags(path: Path, args: argparse.Namespace, names: Iterable[str]):
    """``load_experiment(path)`` with the flags of ``names`` that were given laid over it; a message about
    a value a flag gave names that flag."""
    from fjdsc.config import load_experiment

    layer, given = flag_layer(args, names)
    exp = load_experiment(path, layer, overrides_source=" ".join(sorted(set(given.values()))) or "--set")
    return dataclasses.replace(exp, origins={**exp.origins, **given})


def robot_spec(args: argparse.Namespace):
    """The ``RobotSpec`` of a robot argument and its ``--lock``/``--gravity``, and where its gravity came from.

    Without ``--gravity`` the arm's own is used where fjdsc knows it (``fjdsc._resources.arm_gravity``:
    the paper's arm falls along -y), else 0 0 -9.81.
    """
    from fjdsc._resources import arm_gravity
    from fjdsc.model.rigid import RobotSpec

    spec = RobotSpec.from_argument(args.robot, args.lock, args.gravity)
    if args.gravity:
        return spec, "from --gravity"
    gravity, source = arm_gravity(spec.name, spec.urdf)
    return dataclasses.replace(spec, gravity=gravity), f"{source}; --gravity to change"


def load_arm(spec, args: argparse.Namespace, exp=None):
    """``load_robot(spec)``; a URDF error about a key (``locked_joints``) names where that key came from: the
    config's file, or the flag (``--lock``) that gave it."""
    from fjdsc.errors import RobotModelError
    from fjdsc.model.rigid import load_robot

    try:
        return load_robot(spec)
    except RobotModelError as e:
        key = getattr(e, "key", None)
        flag = {"locked_joints": "lock", "gravity": "gravity"}.get(key or "")
        if flag is None:
            raise
        dotted = f"robot.{key}"
        source = exp.source_of(dotted) if exp is not None else CONFIG_FLAGS[flag][0] if getattr(args, flag) else None
        raise ConfigError(str(e), source=source, key=dotted) from e


def _cmd_gains(args: argparse.Namespace) -> int:
    try:
        suggestion, joint_names = _suggestion(args)
    except ConfigError as e:  # the gain procedure failed: say which flags fed it
        given = _given_flags(args)
        if not given or e.key not in (None, "controller.gains") or any(f.split()[0] in str(e) for f in given):
            raise
        raise ConfigError(f"{e} (with {', '.join(given)})") from e
    print(suggestion.to_yaml(joint_names), end="")
    return 0


def _given_flags(args: argparse.Namespace) -> list[str]:
    """The numeric flags of ``gains`` that were given, as typed (``--amplitude 1e+90``)."""
    from fjdsc.config import SUGGEST_OPTIONS

    names = [n for n in CONFIG_FLAGS if n != "lock"] + list(SUGGEST_OPTIONS) + ["sample_rate"]
    out = []
    for name in names:
        value = getattr(args, name, None)
        if value is not None:
            values = value if isinstance(value, (list, tuple)) else [value]
            out.append(f"--{name.replace('_', '-')} " + " ".join(f"{v:g}" for v in values))
    return out


def _suggestion(args: argparse.Namespace):
    """The gains ``fjdsc gains`` prints for its arguments, and the arm's joint names."""
    from fjdsc.config import SUGGEST_OPTIONS  # the procedure's options, each also a flag here
    from fjdsc.config.schema import SuggestedGains
    from fjdsc.controllers.dsc.tuning.suggest import suggest_gains
    from fjdsc.experiment.build import build
    from fjdsc.reference import SinusoidReference

    base = None
    options: dict = {}
    sample_rate = args.sample_rate
    config = config_argument(args.robot)
    if config is not None:
        exp = load_with_flags(config, args, CONFIG_FLAGS)
        setup = build(exp)  # the arm, K, J and reference exactly as a run builds them
        rigid, base, reference = setup.rigid, setup.base, setup.reference
        K, J = setup.plant.stiffness, setup.plant.motor_inertia
        if isinstance(exp.config.controller.gains, SuggestedGains):  # what `run` used, unless a flag says otherwise
            options = exp.config.controller.gains.options()
        if sample_rate is None and exp.options.mode == "sampled":
            sample_rate = exp.options.sample_rate
    else:
        spec, _ = robot_spec(args)
        rigid = load_arm(spec, args)
        n = rigid.n
        if args.stiffness is None or args.motor_inertia is None:
            raise ConfigError("give --stiffness K and --motor-inertia J (one value, or one per joint), "
                             "or an experiment YAML that has them")
        K, J = (
            _cli_vector(name, v, n)
            for name, v in (("--stiffness", args.stiffness), ("--motor-inertia", args.motor_inertia))
        )
        reference = SinusoidReference(*(
            _cli_vector(f"--{k}", getattr(args, k) if getattr(args, k) is not None else [default], n)
            for k, default in REFERENCE_DEFAULTS.items()))
    options.update({k: getattr(args, k) for k in SUGGEST_OPTIONS if getattr(args, k) is not None})
    return suggest_gains(rigid, K, J, reference, sample_rate=sample_rate, base=base, **options), rigid.joint_names


def _cli_vector(name: str, values: list[float], n: int):
    import numpy as np

    if len(values) == 1:
        return np.full(n, float(values[0]))
    if len(values) != n:
        raise ConfigError(f"takes one value or {n} (one per joint), got {len(values)}", key=name)
    return np.asarray(values, dtype=float)
