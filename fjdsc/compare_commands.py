"""``fjdsc compare CONFIG``: every controller on the same experiment, side by side (see ``fjdsc.compare``)."""

from __future__ import annotations

from .arguments import add_config_overrides


def register(subparsers) -> None:
    """Add ``fjdsc compare CONFIG [--controllers a,b,...] [--out DIR]``."""
    p = subparsers.add_parser(
        "compare",
        help="run an experiment with several controllers and tabulate error, torque and cost",
        description="Run CONFIG with each controller (same arm, reference, disturbance, initial state); write one "
                    "run folder per controller, compare.md, compare.json and figures.",
    )
    p.add_argument("config", help="an experiment YAML or bundled config name (paper/baseline)")
    p.add_argument("--controllers", help="comma-separated controller types (default: all)")
    p.add_argument("--out", help="output folder (default runs/compare_<name>)")
    add_config_overrides(p)
    p.add_argument("--no-plots", action="store_true", help="skip the figures")
    p.set_defaults(func=_cmd_compare)


def _cmd_compare(args) -> int:
    from .compare import compare, describe
    from .config import command_overrides, load_experiment
    from .errors import ConfigError

    exp = load_experiment(args.config, command_overrides(args.set, args.duration))
    kinds = None
    if args.controllers is not None:
        kinds = [k.strip() for k in args.controllers.split(",") if k.strip()]
        if not kinds:
            raise ConfigError("--controllers names no controller type", key="--controllers")
    say = None if getattr(args, "quiet", False) else (lambda m: print(m, flush=True))
    outcome = compare(exp, kinds, args.out, plots=not args.no_plots, say=say)
    print(describe(outcome))
    return 0
