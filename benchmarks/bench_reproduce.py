"""How long ``fjdsc reproduce`` takes, its work in worker processes against one after the other, on this machine.

Each timed run is the command a user types, in a subprocess of this one, all sharing one fresh cache of
compiled loops (``FJDSC_CACHE``):

1. ``first``: ``fjdsc reproduce`` on the empty cache (every loop compiled): the first run after an install;
2. ``serial``: ``fjdsc reproduce --jobs 1``, warm: every run, check and figure one after the other here;
3. ``parallel``: ``fjdsc reproduce --jobs N`` (default every core), warm;
4. with ``--before REF``, ``before``: ``fjdsc reproduce`` of the package as it was at git commit REF (exported
   from this checkout), warm: the same command before its work ran in parallel.

For each: wall time, CPU time (of the command and its worker processes, ``RUSAGE_CHILDREN``), the 1-minute load
average before and after (``os.getloadavg``), the exit code, and the claims' verdicts, which must agree.

    python benchmarks/bench_reproduce.py [--jobs N] [--before REF] [--save]   # measure (and save)

``--save`` writes ``benchmarks/results/bench_reproduce.json``, which ``python tools/docs.py --write`` renders
into the README's time of ``fjdsc reproduce``.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import resource
import shutil
import subprocess
import sys
import tarfile
import tempfile
import time
from datetime import date
from pathlib import Path

from saved_data import RESULTS, save

ROOT = Path(__file__).resolve().parent.parent


#: The ``fjdsc`` command of ``source``: its entry point is ``fjdsc.cli.main:main``, ``fjdsc.cli:main`` in a tree
#: from before the command line was a package (the ``--before`` commit).
COMMAND = """import sys
try:
    from fjdsc.cli.main import main
except ImportError:
    from fjdsc.cli import main
sys.exit(main(sys.argv[1:]))
"""


def _children_cpu() -> float:
    """CPU time [s] of the finished subprocesses of this process and theirs (user + system)."""
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def timed(label: str, argv: list[str], env: dict, out: Path, source: Path) -> dict:
    """Run ``fjdsc reproduce --out out`` + ``argv`` from ``source`` in a subprocess; its wall and CPU time, load,
    exit code and verdicts."""
    before_load, cpu, start = os.getloadavg()[0], _children_cpu(), time.perf_counter()
    proc = subprocess.run([sys.executable, "-c", COMMAND, "reproduce", "--out", str(out), *argv],
                          env={**env, "PYTHONPATH": str(source)}, cwd=source, capture_output=True, text=True)
    wall, cpu = time.perf_counter() - start, _children_cpu() - cpu
    claims = out / "claims.json"
    verdicts = {c["key"]: c["verdict"] for c in json.loads(claims.read_text())} if claims.is_file() else {}
    row = {"label": label, "command": " ".join(["fjdsc", "reproduce", *argv]), "wall_s": wall, "cpu_s": cpu,
           "load_before": before_load, "load_after": os.getloadavg()[0], "exit_code": proc.returncode,
           "verdicts": verdicts}
    print(f"{label:>9}: wall {wall:6.1f} s, CPU {cpu:6.1f} s, load {before_load:.2f} -> {row['load_after']:.2f}, "
          f"exit {proc.returncode}", flush=True)
    if proc.returncode not in (0, 3):
        print(proc.stderr[-2000:], file=sys.stderr)
    return row


def export(ref: str, into: Path) -> Path:
    """The checkout's files at git commit ``ref``, extracted into ``into``."""
    archive = subprocess.run(["git", "-C", str(ROOT), "archive", "--format=tar", ref], capture_output=True, check=True)
    tar = into / "src.tar"
    tar.write_bytes(archive.stdout)
    with tarfile.open(tar) as t:
        t.extractall(into / "src", filter="data")
    return into / "src"


def measure(jobs: int, before: str | None) -> dict:
    """The timed runs (see the module's text) in a temporary folder, with one fresh cache of compiled loops."""
    with tempfile.TemporaryDirectory(prefix="bench_reproduce_") as tmp:
        tmp = Path(tmp)
        env = {**os.environ, "FJDSC_CACHE": str(tmp / "cache")}
        rows = [timed("first", [], env, tmp / "first", ROOT),
                timed("serial", ["--jobs", "1"], env, tmp / "serial", ROOT),
                timed("parallel", ["--jobs", str(jobs)], env, tmp / "parallel", ROOT)]
        if before is not None:
            commit = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "--short", before], capture_output=True,
                                    text=True, check=True).stdout.strip()
            source = export(commit, tmp)
            timed("before-cold", [], env, tmp / "before_cold", source)  # its own loops compiled: then it is warm
            row = timed("before", [], env, tmp / "before", source)
            row["commit"] = commit
            rows.append(row)
        shutil.rmtree(tmp / "cache", ignore_errors=True)
    by = {r["label"]: r for r in rows}
    # the current code's runs must agree; the older commit judges with its own (older) criteria
    agree = all(r["verdicts"] == by["parallel"]["verdicts"] and r["exit_code"] == by["parallel"]["exit_code"]
                for r in rows if r["label"] != "before")
    return {"machine": {"date": date.today().isoformat(), "cores": os.cpu_count(), "python": platform.python_version(),
                        "system": f"{platform.system()} {platform.machine()}"},
            "jobs": jobs, "runs": rows, "verdicts_agree": agree,
            "serial_over_parallel": by["serial"]["wall_s"] / by["parallel"]["wall_s"],
            "before_over_parallel": by["before"]["wall_s"] / by["parallel"]["wall_s"] if "before" in by else None}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 1, help="processes of the parallel run")
    parser.add_argument("--before", metavar="REF", help="also time the package at this git commit (warm)")
    parser.add_argument("--save", action="store_true",
                        help=f"write {(RESULTS / 'bench_reproduce.json').relative_to(ROOT)}")
    args = parser.parse_args()
    if args.jobs < 1:
        parser.error(f"--jobs must be >= 1, got {args.jobs}")
    data = measure(args.jobs, args.before)
    if args.save:
        save(data, "bench_reproduce.json")
    return 0


if __name__ == "__main__":
    sys.exit(main())
