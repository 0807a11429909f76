"""The ``fjdsc`` command: a thin layer over the Python API.

Exit codes: 0 done; 1 ``fjdsc check --strict`` found a reference beyond a URDF
limit; 2 a user error (a bad config, a missing URDF, a folder in the way, a
wrong argument), printed as one line on stderr, with the traceback only under
``-v``; 3 a run that diverged (its files kept, marked diverged); 130
interrupted (SIGINT or SIGTERM). Warnings print as one line each, and ``-q``
leaves only errors. Nothing heavy is imported before a command runs,
so ``fjdsc --help`` and ``fjdsc --version`` answer at once.
"""

from __future__ import annotations

import argparse
import dataclasses
import importlib
import os
import signal
import sys
import threading
import traceback
import warnings
from pathlib import Path

from fjdsc.cli.arguments import add_config_overrides
from fjdsc.errors import EXIT_DIVERGED, EXIT_USER_ERROR  # noqa: F401 (re-exported)

EXIT_INTERRUPTED = 130
EXIT_BROKEN_PIPE = 141

#: Modules that add subcommands: each has ``register(subparsers)``.
COMMAND_MODULES: tuple[str, ...] = ("fjdsc.cli.view", "fjdsc.cli.reproduce", "fjdsc.cli.gains",
                                    "fjdsc.cli.compare", "fjdsc.cli.min_rate", "fjdsc.cli.study",
                                    "fjdsc.cli.check")


class UsageError(Exception):
    """A command line argparse refused (printed as one line, exit 2)."""


class _Parser(argparse.ArgumentParser):
    """argparse, with its errors raised (one line in ``main``) instead of usage plus error and exit."""

    def error(self, message: str):
        raise UsageError(f"{self.prog}: error: {message} (see '{self.prog} --help')")


def _say(args: argparse.Namespace, message: str) -> None:
    """An informational line on stderr, unless ``-q``."""
    if not getattr(args, "quiet", False):
        print(message, file=sys.stderr, flush=True)


def cmd_run(args: argparse.Namespace) -> int:
    from contextlib import ExitStack

    from fjdsc.cli.progress import run_description, terminal_progress
    from fjdsc.cli.summary import summary_line
    from fjdsc.config import command_overrides, load_experiment
    from fjdsc.errors import ConfigError
    from fjdsc.experiment.build import build, run
    from fjdsc.files.folder import check_folder, prepare_output
    from fjdsc.files.paths import run_folder_name
    from fjdsc.runs.files import write_run

    overrides = command_overrides(args.set, args.duration)
    # Check every config before running any, so a typo in the last one costs nothing.
    experiments = [load_experiment(config, overrides) for config in args.config]
    # Each run's folder (and the label of its lines) is its file's name: runs/<file stem> by default.
    names = [run_folder_name(exp.name, exp.source) for exp in experiments]
    if len(set(names)) != len(names):
        repeated = sorted({n for n in names if names.count(n) > 1})
        files = [str(exp.source) for exp, n in zip(experiments, names) if n in repeated]
        raise ConfigError(f"two configs of one file name cannot share an output folder ({', '.join(repeated)}: "
                          f"{', '.join(files)}); run them with an --out each", key="--out")
    experiments = [dataclasses.replace(exp, name=name) for exp, name in zip(experiments, names)]
    if args.out is not None and len(experiments) > 1:
        check_folder(Path(args.out))  # the folder that holds the run folders: never ., ~ or /
    status = 0
    with ExitStack() as folders_held:
        # Every output folder checked and locked before any building or simulating (fjdsc.files.folder).
        folders = [folders_held.enter_context(prepare_output(_run_folder(args.out, name, len(experiments))))
                   for name in names]
        setups = [build(exp) for exp in experiments]
        for setup, folder, name in zip(setups, folders, names):
            opts = setup.experiment.options
            _say(args, f"{name}: simulating {opts.duration:g} s ({run_description(opts)}) ...")
            result, metrics = run(setup, None if args.quiet else terminal_progress(name))
            out = write_run(folder, setup, result, metrics, plots=not args.no_plots)
            if folder.existed:  # said with the results: an earlier run is gone
                print(f"{name}: replaced the earlier run in {out}")
            print(summary_line(name, metrics, setup.rigid.joint_units(), out))
            if args.html:
                from fjdsc.viewer.html import export_html

                print(f"animation: {export_html(out)}")
            if result.diverged:
                print(f"fjdsc: {name} diverged: {result.message}; partial results kept in {out}", file=sys.stderr)
                status = EXIT_DIVERGED
    for folder in folders if args.view else ():
        from fjdsc.viewer.live import view_run

        view_run(folder.target)
    return status


def _run_folder(out: str | None, name: str, count: int) -> Path:
    """Where a run goes: --out itself for one config, --out/<name> for several, runs/<name> by default
    (``name``: the config file's stem, ``fjdsc.files.paths.run_folder_name``)."""
    if out is None:
        return Path("runs") / name
    return Path(out) if count == 1 else Path(out) / name


def cmd_params(args: argparse.Namespace) -> int:
    from fjdsc.cli.gains import config_argument, load_arm, load_with_flags, robot_spec
    from fjdsc.model.base_parameters import compute_base_parameters

    config = config_argument(args.robot)
    exp = None
    if config is not None:  # an experiment: its robot section, with --lock and --gravity laid over it
        exp = load_with_flags(config, args, ("lock", "gravity"))
        spec = exp.robot
        gravity_source = f"from {exp.source_of('robot.gravity')}"
    else:
        spec, gravity_source = robot_spec(args)
    if args.balance_inertia:
        from dataclasses import replace

        spec = replace(spec, balance_inertia=True)
    rigid = load_arm(spec, args, exp)
    base = compute_base_parameters(rigid)
    print(f"{spec.urdf_path()}: {rigid.n} joint{'s' if rigid.n != 1 else ''} ({', '.join(rigid.joint_names)}), "
          f"{rigid.n_standard_parameters} standard parameters, {base.count} base parameters "
          f"(gravity {list(spec.gravity)} m/s^2, {gravity_source})")
    width = max(len(e) for e in base.expressions())
    for i, (expr, value) in enumerate(zip(base.expressions(), base.nominal), start=1):
        print(f"  beta{i:<3d} = {expr:<{width}}  = {value: .6g}")
    return 0


def build_parser() -> argparse.ArgumentParser:
    from fjdsc import __version__

    parser = _Parser(prog="fjdsc", description="Adaptive dynamic surface control of flexible-joint arms.")
    parser.add_argument("--version", action="version", version=f"fjdsc {__version__}")
    _verbosity(parser, suppress=False)
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    p = sub.add_parser("run", help="run experiment configs and write metrics, time series and plots")
    p.add_argument("config", nargs="+", help="YAML files, or bundled config names such as paper/baseline")
    p.add_argument("-o", "--out", help="output folder (default: runs/<experiment name>); with several configs, "
                   "the folder that holds one folder per experiment")
    add_config_overrides(p)
    p.add_argument("--no-plots", action="store_true", help="skip the PNG plots")
    p.add_argument("--html", action="store_true", help="also write an offline HTML animation of the run")
    p.add_argument("--view", action="store_true", help="then play the run in a meshcat viewer")
    p.set_defaults(func=cmd_run)

    p = sub.add_parser("params", help="print an arm's base (minimal) inertial parameters")
    from fjdsc.cli.gains import add_robot_flags

    add_robot_flags(p)
    p.add_argument("--balance-inertia", action="store_true", help="set the principal moments of an inertia that "
                   "breaks the triangle inequality to their mean, as MuJoCo's balanceinertia (robot.balance_inertia)")
    p.set_defaults(func=cmd_params)

    for module in COMMAND_MODULES:
        importlib.import_module(module).register(sub)
    for command in sub.choices.values():  # -q / -v after the command name too
        _verbosity(command, suppress=True)
    return parser


def _verbosity(parser: argparse.ArgumentParser, suppress: bool) -> None:
    """``-q`` and ``-v``; on a subcommand their default is left out, so ``fjdsc -v run`` keeps its -v."""
    default = argparse.SUPPRESS if suppress else False
    group = parser.add_mutually_exclusive_group()
    group.add_argument("-q", "--quiet", action="store_true", default=default,
                       help="print only results and errors (no progress, notes or warnings)")
    group.add_argument("-v", "--verbose", action="store_true", default=default,
                       help="print a traceback with an error")


def _one_line(message: object) -> str:
    return " ".join(str(message).split()) or "(no message)"


def _show_warning(message, category, filename, lineno, file=None, line=None) -> None:
    print(f"fjdsc: warning: {_one_line(message)}", file=sys.stderr, flush=True)


def _terminate(signum, frame) -> None:
    """SIGTERM is handled as Ctrl-C: the same clean-up runs (run folders stay whole)."""
    raise KeyboardInterrupt


def main(argv: list[str] | None = None) -> int:
    """Run the ``fjdsc`` command line; returns the exit code."""
    from fjdsc.errors import FjdscWarning

    verbose = False
    in_main_thread = threading.current_thread() is threading.main_thread()
    previous = signal.signal(signal.SIGTERM, _terminate) if in_main_thread else None  # SIGTERM cleans up as SIGINT
    try:
        parser = build_parser()
        args = parser.parse_args(argv)
        verbose = args.verbose
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # numpy's RuntimeWarnings of a diverging run are noise here
            if not args.quiet:
                warnings.filterwarnings("default", category=FjdscWarning)
                warnings.showwarning = _show_warning
            return args.func(args)
    except UsageError as e:
        print(_one_line(e), file=sys.stderr)
        return EXIT_USER_ERROR
    except KeyboardInterrupt:
        print("fjdsc: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    except BrokenPipeError:  # e.g. `fjdsc params ur5 | head`: the reader left; say nothing more
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return EXIT_BROKEN_PIPE
    except OSError as e:  # the machine said no: a full disk, a closed or unwritable output
        if verbose:
            traceback.print_exc()
        where = f": {e.filename}" if getattr(e, "filename", None) else ""
        print(f"fjdsc: error: cannot read or write{where}: {e.strerror or e}", file=sys.stderr)
        return EXIT_USER_ERROR
    except Exception as e:  # noqa: BLE001 - the one place that turns every failure into one line
        from fjdsc.errors import FjdscError

        if verbose:
            traceback.print_exc()
        if isinstance(e, FjdscError):
            print(f"fjdsc: error: {_one_line(e)}", file=sys.stderr)
        else:
            print(f"fjdsc: error: unexpected {type(e).__name__}: {_one_line(e)[:300]} "
                  "(rerun with -v for the traceback; please report it)", file=sys.stderr)
        return EXIT_USER_ERROR
    finally:
        if in_main_thread:
            signal.signal(signal.SIGTERM, previous)


def run() -> None:
    """The ``fjdsc`` command (its console entry point): ``main``'s exit code as the process's.

    An interrupted command whose process pool still has its manager thread ends at once, its worker processes
    ended first: that thread may wait forever for the rest of a result a worker was writing when it was ended,
    and the interpreter's exit joins it (an interrupted ``fjdsc reproduce --jobs 2`` hung there under load).
    """
    code = main()
    if code == EXIT_INTERRUPTED and _pool_threads_alive():
        import multiprocessing

        for child in multiprocessing.active_children():
            child.terminate()
            child.join(timeout=10)
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(code)
    sys.exit(code)


def _pool_threads_alive() -> bool:
    """Whether a process pool's manager thread is alive (the interpreter's exit would join it)."""
    pools = sys.modules.get("concurrent.futures.process")
    return pools is not None and any(t.is_alive() for t in list(getattr(pools, "_threads_wakeups", {})))


if __name__ == "__main__":  # pragma: no cover
    run()
