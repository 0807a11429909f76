"""The ``fjdsc reproduce`` subcommand (registered from ``fjdsc.cli.main.COMMAND_MODULES``)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from fjdsc.cli.arguments import positive_int


def register(subparsers) -> None:
    """Add ``reproduce`` to the ``fjdsc`` command line.

    Args:
        subparsers: the object ``ArgumentParser.add_subparsers`` returned.
    """
    p = subparsers.add_parser(
        "reproduce",
        help="run every experiment of configs/paper/ and write a report (report.md, report.html)",
        description="Run the paper's experiments, remake its figures, check its claims and write "
        "report.md and a self-contained report.html.",
    )
    p.add_argument(
        "-o", "--out", default=None, help="output folder (default: runs/reproduce, fjdsc.paper.reproduce.DEFAULT_OUT)"
    )
    p.add_argument("--duration", type=float, help="override every config's simulation.duration [s] (shortened runs)")
    p.add_argument("--jobs", type=positive_int, metavar="N",
                   help="processes for the runs and figures (default: every core; 1: one after the other, here)")
    p.set_defaults(func=cmd_reproduce)


def cmd_reproduce(args: argparse.Namespace) -> int:
    """Run ``reproduce`` and print one line per run and the report's paths.

    Returns:
        0, or 3 when a run diverged (the report is written either way).
    """
    from fjdsc.cli.progress import terminal_progress
    from fjdsc.cli.summary import summary_line
    from fjdsc.errors import EXIT_DIVERGED
    from fjdsc.paper.reproduce import DEFAULT_OUT, reproduce, verdict_counts

    out = Path(args.out) if args.out is not None else DEFAULT_OUT
    args.out = str(out)

    def progress(index: int, count: int, name: str):
        status(f"[{index + 1}/{count}] {name}: simulating")
        return None if getattr(args, "quiet", False) else terminal_progress(f"[{index + 1}/{count}] {name}")

    def on_run(record) -> None:  # the line `fjdsc run` prints, DIVERGED added where it did
        line = summary_line(record.name, record.metrics, record.setup.rigid.joint_units(), record.run_dir)
        print(line.replace(" -> ", " DIVERGED -> ") if record.result.diverged else line, flush=True)

    def status(message: str) -> None:  # what is being done now, so a 20 s command is never silent
        if not getattr(args, "quiet", False):
            print(f"{message} ...", file=sys.stderr, flush=True)

    outcome = reproduce(out, args.duration, command=_command(args), progress=progress, on_run=on_run, status=status,
                        jobs=args.jobs)
    counts = ", ".join(f"{n} {v}" for v, n in verdict_counts(outcome.claims).items())
    print(f"claims: {counts}")
    print(f"report: {outcome.report_md} and {outcome.report_html} ({outcome.wall_time_s:.1f} s)")
    if outcome.any_diverged:
        print("fjdsc: a run diverged; see the report", file=sys.stderr)
        return EXIT_DIVERGED
    return 0


def _command(args: argparse.Namespace) -> str:
    parts = ["fjdsc", "reproduce", "--out", str(args.out)]
    if args.duration is not None:
        parts += ["--duration", f"{args.duration:g}"]
    return " ".join(parts)
