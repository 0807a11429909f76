"""``fjdsc compare CONFIG``: every controller on the same experiment, side by side (see ``fjdsc.compare.run``)."""

from __future__ import annotations

from fjdsc.cli.arguments import add_config_overrides
from fjdsc.errors import quoted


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
    from fjdsc.compare.run import compare, describe
    from fjdsc.config import command_overrides, load_experiment

    kinds = None if args.controllers is None else controller_list(args.controllers)  # before any file is read
    exp = load_experiment(args.config, command_overrides(args.set, args.duration))
    say = None if getattr(args, "quiet", False) else (lambda m: print(m, flush=True))
    outcome = compare(exp, kinds, args.out, plots=not args.no_plots, say=say)
    print(describe(outcome))
    return 0


def controller_list(text: str) -> list[str]:
    """The types ``--controllers a,b`` names, each known and named once.

    Raises:
        ConfigError: no type, an unknown type (with the nearest known ones) or a type named twice, keyed
            ``--controllers``.
    """
    import difflib

    from fjdsc.controllers.plugin import controller_types
    from fjdsc.errors import ConfigError

    known = list(controller_types())
    kinds = [k.strip() for k in text.split(",") if k.strip()]
    if not kinds:
        raise ConfigError("names no controller type; expected a comma-separated list of "
                          f"{', '.join(known)}", key="--controllers")
    for kind in kinds:
        if kind not in known:
            near = difflib.get_close_matches(kind, known, n=1)
            hint = f"did you mean {near[0]}? " if near else ""
            raise ConfigError(f"unknown controller type {quoted(kind)}; {hint}known types: "
                              f"{', '.join(known)}", key="--controllers")
    repeated = sorted({k for k in kinds if kinds.count(k) > 1})
    if repeated:
        raise ConfigError(f"names {', '.join(repeated)} twice: expected each controller type once", key="--controllers")
    return kinds
