"""The ``fjdsc`` command: a thin layer over the Python API.

A user's mistake (a bad config, a missing URDF) prints one line on stderr
and exits with status 2; a run that diverges keeps its files, marked
diverged, and exits with status 3.
"""

from __future__ import annotations

import argparse
import importlib
import signal
import sys
import threading
from pathlib import Path

from .errors import FjdscError
from .progress import terminal_progress

EXIT_USER_ERROR = 2
EXIT_DIVERGED = 3

#: Modules that add subcommands: each has ``register(subparsers)``.
COMMAND_MODULES: tuple[str, ...] = ("fjdsc.viewer.commands", "fjdsc.report.commands", "fjdsc.tuning_commands")


def cmd_run(args: argparse.Namespace) -> int:
    from contextlib import ExitStack

    from .config import load_experiment, merge_overrides, parse_assignment
    from .experiment import build, run
    from .run_files import write_run
    from .run_folder import check_folder, check_run_name, prepare_output

    overrides: dict = {}
    for assignment in args.set or ():
        merge_overrides(overrides, parse_assignment(assignment))
    if args.duration is not None:
        merge_overrides(overrides, {"simulation": {"duration": args.duration}})
    # Check every config before running any, so a typo in the last one costs nothing.
    experiments = [load_experiment(config, overrides) for config in args.config]
    for config, exp in zip(args.config, experiments):
        check_run_name(exp.name, source=str(config))
    names = [exp.name for exp in experiments]
    if len(set(names)) != len(names):
        raise FjdscError(f"experiment names must differ to share an output folder, got {names}")
    if args.out is not None and len(experiments) > 1:
        check_folder(Path(args.out))  # the folder that holds the run folders: never ., ~ or /
    status = 0
    with ExitStack() as folders_held:
        # Every output folder checked and locked before any building or simulating (fjdsc.run_folder).
        folders = [folders_held.enter_context(prepare_output(_run_folder(args.out, exp.name, len(experiments))))
                   for exp in experiments]
        setups = [build(exp) for exp in experiments]
        for setup, folder in zip(setups, folders):
            exp = setup.experiment
            result, metrics = run(setup, terminal_progress(exp.name))
            out = write_run(folder, setup, result, metrics, plots=not args.no_plots)
            err = ", ".join(f"{v:.4g}" for v in metrics["max_abs_error"])
            steady = ", ".join(f"{v:.4g}" for v in metrics["steady_max_abs_error"])
            if folder.existed:
                print(f"replaced the earlier run in {out}")
            print(f"{exp.name}: max |e| = [{err}] rad, last-second max |e| = [{steady}] rad, "
                  f"wall {metrics['wall_time_s']:.2f} s for {metrics['sim_time_s']:.3g} s simulated -> {out}")
            if args.html:
                from .viewer.html import export_html

                print(f"animation: {export_html(out)}")
            if result.diverged:
                print(f"fjdsc: {exp.name} diverged: {result.message}; partial results kept in {out}", file=sys.stderr)
                status = EXIT_DIVERGED
    for folder in folders if args.view else ():
        from .viewer.live import view_run

        view_run(folder.target)
    return status


def _run_folder(out: str | None, name: str, count: int) -> Path:
    """Where a run goes: --out itself for one config, --out/<name> for several, runs/<name> by default."""
    if out is None:
        return Path("runs") / name
    return Path(out) if count == 1 else Path(out) / name


def cmd_params(args: argparse.Namespace) -> int:
    from .model.base_parameters import compute_base_parameters
    from .model.rigid import RobotSpec, load_robot

    spec = RobotSpec.from_argument(args.robot, args.lock, args.gravity)
    gravity = list(spec.gravity)
    rigid = load_robot(spec)
    base = compute_base_parameters(rigid)
    print(f"{spec.urdf_path()}: {rigid.n} joints ({', '.join(rigid.joint_names)}), "
          f"{rigid.n_standard_parameters} standard parameters, {base.count} base parameters "
          f"(gravity {gravity} m/s^2)")
    width = max(len(e) for e in base.expressions())
    for i, (expr, value) in enumerate(zip(base.expressions(), base.nominal), start=1):
        print(f"  beta{i:<3d} = {expr:<{width}}  = {value: .6g}")
    return 0


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="fjdsc", description="Adaptive dynamic surface control of flexible-joint arms.")
    sub = parser.add_subparsers(dest="command", required=True)

    p = sub.add_parser("run", help="run experiment configs and write metrics, time series and plots")
    p.add_argument("config", nargs="+", help="YAML files, or bundled config names such as paper/baseline")
    p.add_argument("--out", help="output folder (default: runs/<experiment name>); with several configs, "
                   "the folder that holds one folder per experiment")
    p.add_argument("--duration", type=float, help="override simulation.duration [s]")
    p.add_argument("--set", action="append", metavar="KEY=VALUE",
                   help="override one config value, e.g. --set controller.theta_hat0.fraction=0 (repeatable)")
    p.add_argument("--no-plots", action="store_true", help="skip the PNG plots")
    p.add_argument("--html", action="store_true", help="also write an offline HTML animation of the run")
    p.add_argument("--view", action="store_true", help="then play the run in a meshcat viewer")
    p.set_defaults(func=cmd_run)

    p = sub.add_parser("params", help="print an arm's base (minimal) inertial parameters")
    p.add_argument("robot", help="a URDF path or a robot name (two_link_fj, ur5, panda, ...)")
    p.add_argument("--lock", nargs="*", metavar="JOINT", help="joints to lock (grippers)")
    p.add_argument("--gravity", nargs=3, metavar=("GX", "GY", "GZ"), help="gravity [m/s^2] (default 0 0 -9.81)")
    p.set_defaults(func=cmd_params)

    for module in COMMAND_MODULES:
        importlib.import_module(module).register(sub)
    return parser


def _terminate(signum, frame) -> None:
    """SIGTERM is handled as Ctrl-C: the same clean-up runs (run folders stay whole)."""
    raise KeyboardInterrupt


def main(argv: list[str] | None = None) -> int:
    if threading.current_thread() is threading.main_thread():
        signal.signal(signal.SIGTERM, _terminate)
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return args.func(args)
    except FjdscError as e:
        print(f"fjdsc: error: {e}", file=sys.stderr)
        return EXIT_USER_ERROR
    except KeyboardInterrupt:
        print("fjdsc: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
