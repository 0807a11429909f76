"""``fjdsc gains``: print suggested adaptive-DSC gains for an arm as YAML (see ``fjdsc.tuning``)."""

from __future__ import annotations

import math

from .arguments import finite_float
from .errors import ConfigError

def register(subparsers) -> None:
    """Add ``fjdsc gains ROBOT ...``: print a ``controller:`` section with suggested gains."""
    p = subparsers.add_parser(
        "gains",
        help="suggest DSC gains for an arm from its D(q), K, J and reference (prints YAML to paste)",
        description="Suggest adaptive-DSC gains by the bandwidth ladder of docs/gain_selection.md.",
    )
    p.add_argument("robot", help="a URDF path, a robot name (ur5, panda, two_link_fj, ...), or an experiment "
                   "YAML whose robot, joints and reference are used")
    p.add_argument("--lock", nargs="*", metavar="JOINT", help="joints to lock (grippers)")
    p.add_argument("--gravity", nargs=3, type=finite_float, metavar=("GX", "GY", "GZ"), help="gravity [m/s^2] (default 0 0 -9.81)")
    p.add_argument("--stiffness", nargs="+", type=finite_float, metavar="K", help="K per joint or one for all [N.m/rad]")
    p.add_argument("--motor-inertia", nargs="+", type=finite_float, metavar="J", help="J per joint or one for all [kg.m^2]")
    p.add_argument("--amplitude", nargs="+", type=finite_float, default=[0.3], help="reference amplitude [rad] (default 0.3)")
    p.add_argument("--frequency", nargs="+", type=finite_float, default=[0.5], help="reference frequency [Hz] (default 0.5)")
    p.add_argument("--phase", nargs="+", type=finite_float, default=[-math.pi / 2], help="reference phase [rad] (default -pi/2: starts at rest)")
    p.add_argument("--offset", nargs="+", type=finite_float, default=[0.0], help="posture the reference moves about [rad]")
    # The procedure's options: a config's own `suggest` options are used unless given here.
    p.add_argument("--bandwidth", type=finite_float, help="smallest link bandwidth omega [rad/s] (default 10)")
    p.add_argument("--ratio", type=finite_float, help="spacing rho of the nested loops (default 3)")
    p.add_argument("--error-budget", type=finite_float, help="filter-lag error / amplitude (default 0.005)")
    p.add_argument("--adaptation-time", type=finite_float, help="time constant of the fastest adaptation mode [s] (default 1)")
    p.add_argument("--leakage-bias", type=finite_float, help="largest relative bias of the leakage (default 0.01)")
    p.add_argument("--drift-fraction", type=finite_float,
                   help="largest move of an estimate within one adaptation time, as a fraction of its size (default 1)")
    p.add_argument("--sample-rate", type=finite_float, help="rate [Hz] of a loop calling Controller.step (caps 1/tau)")
    p.set_defaults(func=_cmd_gains)


def _cmd_gains(args) -> int:
    from .config import SUGGEST_OPTIONS, load_experiment  # the procedure's options, each also a flag here
    from .config.schema import SuggestedGains
    from .experiment import DEFAULT_BANDWIDTH, build
    from .model.rigid import RobotSpec, load_robot
    from .reference import SinusoidReference
    from .tuning import suggest_gains

    target = args.robot
    base = None
    options: dict = {}
    sample_rate = args.sample_rate
    if target.endswith((".yaml", ".yml")):
        exp = load_experiment(target)
        setup = build(exp)  # the arm, K, J and reference exactly as a run builds them
        rigid, base, reference = setup.rigid, setup.base, setup.reference
        K, J = setup.plant.stiffness, setup.plant.motor_inertia
        if isinstance(exp.config.controller.gains, SuggestedGains):  # what `run` used, unless a flag says otherwise
            options = exp.config.controller.gains.options()
        if sample_rate is None and exp.options.mode == "sampled":
            sample_rate = exp.options.sample_rate
    else:
        rigid = load_robot(RobotSpec.from_argument(target, args.lock, args.gravity))
        n = rigid.n
        if args.stiffness is None or args.motor_inertia is None:
            raise ConfigError("give --stiffness K and --motor-inertia J (one value, or one per joint), "
                             "or an experiment YAML that has them")
        K, J = (_cli_vector(name, v, n) for name, v in (("--stiffness", args.stiffness), ("--motor-inertia", args.motor_inertia)))
        reference = SinusoidReference(*(_cli_vector(f"--{k}", getattr(args, k), n) for k in ("amplitude", "frequency", "phase", "offset")))
    options.update({k: getattr(args, k) for k in SUGGEST_OPTIONS if getattr(args, k) is not None})
    bandwidth = options.pop("bandwidth", DEFAULT_BANDWIDTH)
    suggestion = suggest_gains(rigid, K, J, reference, bandwidth, sample_rate=sample_rate, base=base, **options)
    print(suggestion.to_yaml(rigid.joint_names), end="")
    return 0


def _cli_vector(name: str, values: list[float], n: int):
    import numpy as np

    if len(values) == 1:
        return np.full(n, float(values[0]))
    if len(values) != n:
        raise ConfigError(f"takes one value or {n} (one per joint), got {len(values)}", key=name)
    return np.asarray(values, dtype=float)
