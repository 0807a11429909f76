"""``fjdsc min-rate CONFIG``: the slowest stable sampled control rate of a loop and its margin.

See ``fjdsc.analysis.min_rate``.
"""

from __future__ import annotations

from fjdsc.cli.arguments import finite_float


def register(subparsers) -> None:
    """Add ``fjdsc min-rate CONFIG [--low HZ --high HZ --tol 0.05 --error-factor 2]``."""
    p = subparsers.add_parser(
        "min-rate",
        help="bisect the slowest sampled control rate at which an experiment's gains stay stable",
        description="Run CONFIG sampled (torque held, compiled engine) at rates bisected geometrically between an "
                    "unstable --low and a stable --high; stable = no divergence and link errors within "
                    "--error-factor times the continuous loop's. The gains are built once and held. "
                    "Prints one line per finding.",
    )
    p.add_argument("config", help="an experiment YAML or bundled config name (paper/baseline)")
    p.add_argument("--low", type=finite_float, default=100.0,
                   help="a rate [Hz] the loop is unstable at (default 100; at least 10 samples in the run)")
    p.add_argument("--high", type=finite_float, default=100000.0,
                   help="a rate [Hz] the loop is stable at (default 1e5, at most 1e6)")
    p.add_argument("--tol", type=finite_float, default=0.05,
                   help="relative width of the final bracket, 0.001 to 0.5 (default 0.05)")
    p.add_argument("--error-factor", type=finite_float, default=2.0,
                   help="largest ratio of the errors to the continuous loop's for 'stable' (default 2)")
    p.add_argument("--duration", type=finite_float, help="override simulation.duration [s]")
    p.set_defaults(func=_cmd_min_rate)


def _cmd_min_rate(args) -> int:
    from fjdsc.analysis.bisect import check_bracket
    from fjdsc.analysis.min_rate import RateStudy, check_search, slowest_stable_rate
    from fjdsc.config import load_experiment
    from fjdsc.experiment.build import build

    check_bracket(args.low, args.high, args.tol)  # before anything is loaded
    overrides = {"simulation": {"duration": args.duration}} if args.duration is not None else None
    exp = load_experiment(args.config, overrides)
    check_search(args.low, args.high, args.tol, exp.options.duration)  # before anything is built or run
    study = RateStudy(build(exp), args.error_factor)
    for line in slowest_stable_rate(study, args.low, args.high, args.tol).lines():
        print(line, flush=True)
    return 0
