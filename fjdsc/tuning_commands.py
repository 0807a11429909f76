"""``fjdsc gains``: print suggested adaptive-DSC gains for an arm as YAML (see ``fjdsc.tuning``)."""

from __future__ import annotations

import numpy as np

from .errors import FjdscError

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
    p.add_argument("--gravity", nargs=3, type=float, metavar=("GX", "GY", "GZ"), help="gravity [m/s^2] (default 0 0 -9.81)")
    p.add_argument("--stiffness", nargs="+", type=float, metavar="K", help="K per joint or one for all [N.m/rad]")
    p.add_argument("--motor-inertia", nargs="+", type=float, metavar="J", help="J per joint or one for all [kg.m^2]")
    p.add_argument("--amplitude", nargs="+", type=float, default=[0.3], help="reference amplitude [rad] (default 0.3)")
    p.add_argument("--frequency", nargs="+", type=float, default=[0.5], help="reference frequency [Hz] (default 0.5)")
    p.add_argument("--phase", nargs="+", type=float, default=[-np.pi / 2], help="reference phase [rad] (default -pi/2: starts at rest)")
    p.add_argument("--offset", nargs="+", type=float, default=[0.0], help="posture the reference moves about [rad]")
    p.add_argument("--bandwidth", type=float, default=10.0, help="smallest link bandwidth omega [rad/s] (default 10)")
    p.add_argument("--ratio", type=float, default=3.0, help="spacing rho of the nested loops (default 3)")
    p.add_argument("--error-budget", type=float, default=0.005, help="filter-lag error / amplitude (default 0.005)")
    p.add_argument("--adaptation-time", type=float, default=1.0, help="time constant of the fastest adaptation mode [s]")
    p.add_argument("--leakage-bias", type=float, default=0.01, help="largest relative bias of the leakage (default 0.01)")
    p.add_argument("--drift-fraction", type=float, default=1.0,
                   help="largest move of an estimate within one adaptation time, as a fraction of its size (default 1)")
    p.add_argument("--sample-rate", type=float, help="rate [Hz] of a loop calling Controller.step (caps 1/tau)")
    p.set_defaults(func=_cmd_gains)


def _cmd_gains(args) -> int:
    from .config import load_experiment
    from .experiment import build
    from .model.rigid import RobotSpec, load_robot
    from .reference import SinusoidReference
    from .tuning import suggest_gains

    target = args.robot
    base = None
    if target.endswith((".yaml", ".yml")):
        setup = build(load_experiment(target))  # the arm, K, J and reference exactly as a run builds them
        rigid, base, reference = setup.rigid, setup.base, setup.reference
        K, J = setup.plant.stiffness, setup.plant.motor_inertia
    else:
        rigid = load_robot(RobotSpec.from_argument(target, args.lock, args.gravity))
        n = rigid.n
        if args.stiffness is None or args.motor_inertia is None:
            raise FjdscError("give --stiffness K and --motor-inertia J (one value, or one per joint), "
                             "or an experiment YAML that has them")
        K, J = (_cli_vector(name, v, n) for name, v in (("--stiffness", args.stiffness), ("--motor-inertia", args.motor_inertia)))
        reference = SinusoidReference(*(_cli_vector(f"--{k}", getattr(args, k), n) for k in ("amplitude", "frequency", "phase", "offset")))
    suggestion = suggest_gains(
        rigid, K, J, reference, args.bandwidth, ratio=args.ratio, error_budget=args.error_budget,
        adaptation_time=args.adaptation_time, leakage_bias=args.leakage_bias, drift_fraction=args.drift_fraction,
        sample_rate=args.sample_rate, base=base,
    )
    print(suggestion.to_yaml(rigid.joint_names), end="")
    return 0


def _cli_vector(name: str, values: list[float], n: int) -> np.ndarray:
    if len(values) == 1:
        return np.full(n, float(values[0]))
    if len(values) != n:
        raise FjdscError(f"{name} takes one value or {n} (one per joint), got {len(values)}")
    return np.asarray(values, dtype=float)
