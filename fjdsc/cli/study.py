"""``fjdsc study STUDY.yaml [--out DIR] [--workers N | --scheduler ADDRESS] [--repeat N] [--resume] [--keep-runs]``."""

from __future__ import annotations

from fjdsc.cli.arguments import positive_int


def register(subparsers) -> None:
    """Add the ``study`` subcommand."""
    p = subparsers.add_parser(
        "study",
        help="run a study (grid, random draws, repeats of one base config) into one table",
        description="Run every run of STUDY on local worker processes (default: one per core) or a Dask cluster; "
                    "write table.parquet, table.csv (one row per run), study.md and figures.",
    )
    p.add_argument("study", help="a study YAML, or a bundled study such as studies/paper_monte_carlo")
    p.add_argument("-o", "--out", help="output folder (default: runs/<study name>)")
    where = p.add_mutually_exclusive_group()
    where.add_argument("--workers", type=positive_int, metavar="N", help="local worker processes (default: all cores)")
    where.add_argument("--scheduler", metavar="ADDRESS",
                       help="a Dask scheduler (tcp://HOST:PORT), or local:N to start a Dask LocalCluster of N workers")
    p.add_argument("--repeat", type=positive_int, metavar="N", help="runs per grid point (the study file's repeat)")
    p.add_argument(
        "--resume", action="store_true", help="finish an interrupted study in --out, keeping its finished runs"
    )
    p.add_argument("--keep-runs", action="store_true", help="also write each run's folder under OUT/runs/")
    p.set_defaults(func=_cmd_study)


def _cmd_study(args) -> int:
    from pathlib import Path

    from fjdsc.study.runner import parse_scheduler, run_study
    from fjdsc.study.spec import load_study

    if args.scheduler is not None:
        parse_scheduler(args.scheduler)
    spec = load_study(args.study, repeat=args.repeat)
    folder = Path(args.out) if args.out else Path("runs") / spec.name
    if not getattr(args, "quiet", False):
        where = args.scheduler or (f"{args.workers} local processes" if args.workers else "local processes")
        print(f"{spec.name}: {spec.run_count} runs of {spec.base_argument} on {where} ...", flush=True)
    outcome = run_study(spec, folder, workers=args.workers, scheduler=args.scheduler, resume=args.resume,
                        keep_runs=args.keep_runs, summary=True)
    summary = outcome.summary
    counts = {s: sum(r["status"] == s for r in outcome.rows) for s in ("ok", "diverged", "error")}
    skipped = f", {outcome.skipped} kept from before" if outcome.skipped else ""
    print(f"{spec.name}: {len(outcome.rows)} runs ({counts['ok']} ok, {counts['diverged']} diverged, "
          f"{counts['error']} error{skipped}); {outcome.ran} ran in {outcome.wall_s:.3g} s on {outcome.executor} "
          f"-> {summary}")
    return 0
